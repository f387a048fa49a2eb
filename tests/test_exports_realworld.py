"""Exports laid out as measurement software writes them, built by hand from the format specifications.

The universal files here are assembled record by record from the dataset layouts (UFF datasets 58,
58b, 151, 164 and geometry datasets), not with the project's writer, so the reader is tested against
the format, not against itself.
"""

import struct

import numpy as np
import pytest

from forkride.errors import InputError
from forkride.exports import readers
from forkride.exports.readers import ChannelChoiceError

FS = 2048.0


def _signal(n=512, f=37.0, amp=3.0):
    t = np.arange(n) / FS
    return amp * np.sin(2 * np.pi * f * t)


def _delim():
    return "    -1"


def _uff151(program="Simcenter Testlab 2306", date="15-Mar-24  10:41:07"):
    # Record 1-7 of dataset 151: model, description, DB program, date created + versions, date
    # saved, program writing the file, date written
    return [_delim(), "   151", "drop rig", "tire drop test", "LMS Test.Lab",
            f"{'14-Mar-24':<10}{'09:00:00':<10}{0:10d}{0:10d}{0:10d}",
            f"{'14-Mar-24':<10}{'09:30:00':<10}", program, date, _delim()]


def _uff164(code=1, desc="SI - mks (Newton)", length=1.0):
    # Record 1: FORMAT(I10,20A1,I10); records 2-3: FORMAT(3D25.17) length, force, temperature; offset
    d = lambda v: f"{v:25.17E}".replace("E", "D")  # noqa: E731
    return [_delim(), "   164", f"{code:10d}{desc:<20}{2:10d}", d(length) + d(1.0) + d(1.0), d(273.15), _delim()]


def _uff15():
    return [_delim(), "    15", f"{1:10d}{0:10d}{0:10d}{11:10d}{0.0:13.5E}{0.0:13.5E}{0.0:13.5E}", _delim()]


def _uff2411():
    return [_delim(), "  2411", f"{1:10d}{1:10d}{1:10d}{11:10d}",
            f"{0.0:25.16E}{0.0:25.16E}{0.0:25.16E}".replace("E", "D"), _delim()]


def _generic(number, lines=("         1         2         3",)):
    return [_delim(), f"{number:6d}", *lines, _delim()]


def _header58(y, fs, *, id1, id2, unit_label, ordinate=12, func_type=1, rsp_node=1, rsp_dir=3, ord_type=2):
    rec6 = f"{func_type:5d}{0:10d}{0:5d}{0:10d} {'NONE':<10}{rsp_node:10d}{rsp_dir:4d} {'NONE':<10}{0:10d}{0:4d}"
    rec7 = f"{ord_type:10d}{len(y):10d}{1:10d}{0.0:13.5E}{1.0 / fs:13.5E}{0.0:13.5E}"
    axis = lambda spec, lab, unit: f"{spec:10d}{0:5d}{0:5d}{0:5d} {lab:<20} {unit:<20}"  # noqa: E731
    return [id1, id2, "15-Mar-24 10:41:07", "", "", rec6, rec7, axis(17, "Time", "s"),
            axis(ordinate, "Acceleration", unit_label), axis(0, "NONE", "NONE"), axis(0, "NONE", "NONE")]


def _uff58(y, fs=FS, *, id1="Point1:+Z", id2="Record 1", unit_label="", **kw):
    """ASCII dataset 58, real single precision (ordinate data type 2): 6E13.5 per line."""
    body = ["".join(f"{v:13.5E}" for v in y[i:i + 6]) for i in range(0, len(y), 6)]
    return [_delim(), "    58", *_header58(y, fs, id1=id1, id2=id2, unit_label=unit_label, **kw), *body, _delim()]


def _uff58b(y, fs=FS, *, id1="Point1:+Z", id2="Record 1", unit_label="", raw=None, **kw):
    """Binary dataset 58b: type line (I6,A1,I6,I6,I12,I12,I6,I6,I12,I12) with byte ordering 1
    (little endian), floating point format 2 (IEEE 754), 11 ASCII lines and the byte count."""
    data = raw if raw is not None else struct.pack(f"<{len(y)}d", *y)
    head = "\n".join(_header58(y, fs, id1=id1, id2=id2, unit_label=unit_label, ord_type=4, **kw))
    type_line = f"{58:6d}b{1:6d}{2:6d}{11:12d}{len(data):12d}{0:6d}{0:6d}{0:12d}{0:12d}"
    return (f"{_delim()}\n{type_line}\n{head}\n").encode() + data + f"\n{_delim()}\n".encode()


def _write(path, *parts):
    out = b""
    for p in parts:
        out += p if isinstance(p, bytes) else ("\n".join(p) + "\n").encode()
    path.write_bytes(out)
    return path


# -- UFF as Test.Lab / Simcenter / PULSE write it ------------------------------------------------

def test_uff_151_164_before_ascii_58_units_from_164(tmp_path):
    y = _signal()
    p = _write(tmp_path / "testlab.unv", _uff151(), _uff164(), _uff2411(), _uff58(y, unit_label=""))
    rec = readers.read(p)
    assert rec.fmt == "uff58"
    assert rec.unit_in_file == "m/s^2" and rec.meta["unit_from"] == "dataset 164"
    assert rec.meta["skipped_datasets"] == "151, 164, 2411"
    assert rec.meta["uff_program"] == "Simcenter Testlab 2306"
    assert rec.meta["uff_date"] == "15-Mar-24 10:41:07"
    assert rec.fs == FS and rec.channel == "Record 1"
    np.testing.assert_allclose(rec.a, y, atol=1e-4)


def test_uff_164_millimetre_system_scales(tmp_path):
    y = _signal()
    p = _write(tmp_path / "mm.unv", _uff151(), _uff164(5, "mm (milli newton)", 1000.0), _uff58(y * 1000))
    rec = readers.read(p)
    assert rec.unit_in_file == "mm/s^2"
    np.testing.assert_allclose(rec.a, y, atol=1e-3)


def test_uff_164_unsupported_system_refused_when_label_missing(tmp_path):
    p = _write(tmp_path / "in.unv", _uff164(7, "IN (pound f)", 39.37), _uff58(_signal()))
    with pytest.raises(InputError) as e:
        readers.read(p)
    assert e.value.field == "dataset 164" and "not supported" in e.value.reason


def test_uff_ordinate_label_wins_over_164(tmp_path):
    y = _signal()
    p = _write(tmp_path / "g.unv", _uff164(), _uff58(y, unit_label="g"))
    rec = readers.read(p)
    assert rec.unit_in_file == "g" and "unit_from" not in rec.meta


def test_uff58b_after_header_datasets(tmp_path):
    y = _signal()
    p = _write(tmp_path / "pulse.uff", _uff151("PULSE LabShop 23"), _uff164(), _uff58b(y, unit_label="m/s^2"),
               _generic(82))
    rec = readers.read(p)
    assert rec.fmt == "uff58b" and rec.meta["skipped_datasets"] == "151, 164, 82"
    assert rec.meta["uff_program"] == "PULSE LabShop 23"
    np.testing.assert_array_equal(rec.a, y)


def test_uff58b_data_bytes_that_look_like_a_delimiter(tmp_path):
    y = _signal()
    raw = bytearray(struct.pack(f"<{len(y)}d", *y))
    raw[80:88] = b"\n    -1\n"  # a finite (tiny) double whose bytes form a "-1" line
    p = _write(tmp_path / "tricky.uff", _uff151(), _uff58b(y, unit_label="g", raw=bytes(raw)), _uff15())
    rec = readers.read(p)
    assert len(rec.a) == len(y) and rec.meta["skipped_datasets"] == "151, 15"
    assert np.isfinite(rec.a).all()


def test_uff_datasets_between_and_after(tmp_path):
    y = _signal()
    p = _write(tmp_path / "mixed.unv", _uff15(), _generic(18), _uff58(y, unit_label="g"), _generic(2412),
               _generic(2414), _generic(1234))
    rec = readers.read(p)
    assert rec.meta["skipped_datasets"] == "15, 18, 2412, 2414, 1234"
    assert rec.unit_in_file == "g"


def test_uff_without_time_record_names_what_it_holds(tmp_path):
    p = _write(tmp_path / "geometry.unv", _uff151(), _uff164(), _uff15(), _generic(18), _generic(82),
               _uff2411(), _generic(2412), _generic(2414))
    with pytest.raises(InputError) as e:
        readers.read(p)
    assert e.value.field == "UFF"
    assert "no dataset 58 time response" in e.value.reason
    assert "151, 164, 15, 18, 82, 2411, 2412, 2414" in e.value.reason


def test_uff_two_records_reference_then_drop(tmp_path):
    ref, drop = _signal(f=11.0), _signal(f=37.0)
    p = _write(tmp_path / "two.unv", _uff151(), _uff164(),
               _uff58(ref, id1="Reference:+Z", id2="Hammer ref", rsp_node=100),
               _uff58(drop, id1="Wheel:+Z", id2="Wheel hub", rsp_node=1))
    with pytest.raises(ChannelChoiceError) as e:
        readers.read(p)
    assert e.value.field == "channel" and e.value.channels == ["Hammer ref", "Wheel hub"]
    assert "2 acceleration channels and none chosen" in e.value.reason
    assert "1 'Hammer ref', 2 'Wheel hub'" in e.value.reason
    for choice in ("Wheel hub", "2", 2, "Wheel:+Z", "wheel hub"):
        rec = readers.read(p, channel=choice)
        assert rec.channel == "Wheel hub" and rec.channels == ("Hammer ref", "Wheel hub")
        np.testing.assert_allclose(rec.a, drop, atol=1e-4)
    assert readers.read(p, channel=1).meta["skipped_datasets"] == "151, 164, 58"
    with pytest.raises(InputError, match="no channel 'Seat'"):
        readers.read(p, channel="Seat")
    with pytest.raises(InputError, match="out of range"):
        readers.read(p, channel=3)


def test_uff_force_reference_is_not_a_candidate(tmp_path):
    p = _write(tmp_path / "force.unv", _uff58(_signal(), id2="Force", ordinate=13, unit_label="N"),
               _uff58(_signal(), id2="Accel", unit_label="g"))
    assert readers.read(p).channel == "Accel"
    with pytest.raises(InputError, match="not acceleration"):
        readers.read(p, channel="Force")


def test_uff_frequency_response_only_refused(tmp_path):
    p = _write(tmp_path / "frf.unv", _uff151(), _uff58(_signal(), func_type=4, unit_label="g"))
    with pytest.raises(InputError) as e:
        readers.read(p)
    assert e.value.field == "func_type" and "no dataset 58 time" in e.value.reason


def test_uff_truncated_ascii_after_header_sets(tmp_path):
    p = _write(tmp_path / "cut.unv", _uff151(), _uff58(_signal(), unit_label="g"))
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2 + 200])
    with pytest.raises(InputError) as e:
        readers.read(p)
    assert e.value.field == "num_pts"


def test_uff_fs_disagreeing_with_caller(tmp_path):
    p = _write(tmp_path / "rate.unv", _uff58(_signal(), unit_label="g"))
    with pytest.raises(InputError) as e:
        readers.read(p, fs_hz=1000)
    assert e.value.field == "sample rate" and "disagree" in e.value.reason
    assert "2048 Hz" in e.value.reason and "1000 Hz" in e.value.reason
    assert readers.read(p, fs_hz=2048).fs == FS


# -- delimited text ---------------------------------------------------------------------------

def _tri_csv(path, header="time [s],ax [g],ay [g],az [g]"):
    t = np.arange(400) / FS
    rows = [f"{ti:.9g},{0.1 * np.sin(50 * ti):.6g},{0.2:.6g},{1.0 + np.sin(300 * ti):.6g}" for ti in t]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def test_delimited_three_axes_refused_without_choice(tmp_path):
    p = _tri_csv(tmp_path / "tri.csv")
    with pytest.raises(ChannelChoiceError) as e:
        readers.read(p)
    assert e.value.channels == ["ax [g]", "ay [g]", "az [g]"]
    assert "3 acceleration channels and none chosen: 1 'ax [g]', 2 'ay [g]', 3 'az [g]'" in e.value.reason
    rec = readers.read(p, channel="az")
    assert rec.channel == "az [g]" and rec.unit_in_file == "g"
    assert rec.a[0] == pytest.approx(9.80665)
    assert readers.read(p, channel=2).channel == "ay [g]"


def test_delimited_non_acceleration_columns_are_not_candidates(tmp_path):
    t = np.arange(200) / FS
    p = tmp_path / "force.csv"
    p.write_text("Time [s];Force [N];Acc [g]\n" + "\n".join(f"{x:.9g};{5.0};{0.5}" for x in t) + "\n")
    assert readers.read(p).channel == "Acc [g]"


def test_project_time_series_columns(tmp_path):
    t = np.arange(300) / 1000.0
    p = tmp_path / "demo_unloaded_timeseries.csv"
    p.write_text("t_s,road_front_m,body_com_acc_m_s2,seat_acc_m_s2,tire_force_front_n\n"
                 + "\n".join(f"{x:.9g},0,{1.0},{2.0},{100.0}" for x in t) + "\n")
    with pytest.raises(ChannelChoiceError) as e:
        readers.read(p)
    assert e.value.channels == ["body_com_acc_m_s2", "seat_acc_m_s2"]
    rec = readers.read(p, channel="seat_acc_m_s2")
    assert rec.fs == 1000.0 and rec.unit_in_file == "m/s^2" and rec.a[0] == 2.0


@pytest.mark.parametrize("name", ["time_s", "t_s", "Time", "t [s]"])
def test_delimited_time_column_names(tmp_path, name):
    t = np.arange(100) / 500.0
    p = tmp_path / "t.csv"
    p.write_text(f"{name},acc [g]\n" + "\n".join(f"{x:.9g},0.25" for x in t) + "\n")
    assert readers.read(p).fs == 500.0


def test_header_with_two_disagreeing_rates(tmp_path):
    p = tmp_path / "two_rates.txt"
    p.write_text("Sample rate 25600 Hz\nSample interval 40 us\nacc [g]\n" + "0.1\n" * 100)
    with pytest.raises(InputError) as e:
        readers.read(p)
    assert e.value.field == "sample rate" and "disagree" in e.value.reason
    assert "25600 Hz" in e.value.reason and "25000 Hz" in e.value.reason
    q = tmp_path / "agreeing.txt"
    q.write_text("Sample rate 25000 Hz\nSample interval 40 us\nacc [g]\n" + "0.1\n" * 100)
    assert readers.read(q).fs == 25000.0


def test_delimited_fs_disagreeing_with_time_column_and_header(tmp_path):
    p = _tri_csv(tmp_path / "tri.csv")
    with pytest.raises(InputError) as e:
        readers.read(p, channel="az", fs_hz=1000)
    assert e.value.field == "sample rate" and "disagree" in e.value.reason
    assert "2048 Hz" in e.value.reason and "1000 Hz" in e.value.reason
    q = tmp_path / "hdr.txt"
    q.write_text("Sample rate: 2000 Hz\nacc [g]\n" + "0.1\n" * 100)
    with pytest.raises(InputError, match="disagree"):
        readers.read(q, fs_hz=2500)


def test_units_disagreeing_with_header(tmp_path):
    p = _tri_csv(tmp_path / "tri.csv")
    with pytest.raises(InputError) as e:
        readers.read(p, channel=3, units="m/s^2")
    assert e.value.field == "units" and "disagree" in e.value.reason and "'g'" in e.value.reason


# -- PULSE --------------------------------------------------------------------------------------

def _pulse(path, names="Wheel\tFrame", units="g\tg", n=300):
    y1, y2 = _signal(n), _signal(n, f=20.0)
    header = [("Header Size", "11"), ("Title", "Drop"), ("Decimal Symbol", "."), ("Function", "Time(Response)"),
              ("Channel", names), ("X-Axis size", str(n)), ("X-Axis unit", "s"), ("X-Axis first value", "0"),
              ("X-Axis delta", repr(1 / FS)), ("SignalUnit", units), ("Overrun", "False")]
    lines = [f"{k}:\t{v}" for k, v in header]
    lines += [f"{i}\t{i / FS:.9g}\t{a:.9g}\t{b:.9g}" for i, (a, b) in enumerate(zip(y1, y2))]
    path.write_text("\n".join(lines) + "\n")
    return y1, y2


def test_pulse_two_signals(tmp_path):
    p = tmp_path / "two.txt"
    y1, y2 = _pulse(p)
    with pytest.raises(ChannelChoiceError) as e:
        readers.read(p)
    assert e.value.channels == ["Wheel", "Frame"]
    rec = readers.read(p, channel="Frame")
    assert rec.fmt == "pulse" and rec.channel == "Frame"
    np.testing.assert_allclose(rec.a, y2 * 9.80665, rtol=1e-7)
    with pytest.raises(InputError, match="disagree"):
        readers.read(p, channel=1, fs_hz=1000)


def test_pulse_unit_list_must_match_signals(tmp_path):
    p = tmp_path / "bad.txt"
    _pulse(p, units="g\tg\tg")
    with pytest.raises(InputError) as e:
        readers.read(p, channel=1)
    assert e.value.field == "SignalUnit"


# -- files that are not files -------------------------------------------------------------------

def test_directory_fifo_and_unreadable(tmp_path):
    import os

    with pytest.raises(InputError, match="is a directory"):
        readers.read(tmp_path)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="FIFO"):
        readers.read(fifo)
    locked = _write(tmp_path / "locked.unv", _uff58(_signal(), unit_label="g"))
    locked.chmod(0)
    try:
        if os.access(locked, os.R_OK):
            pytest.skip("running with permissions that ignore file modes")
        with pytest.raises(InputError) as e:
            readers.read(locked)
        assert e.value.field == "file" and "Permission denied" in e.value.reason
    finally:
        locked.chmod(0o644)
