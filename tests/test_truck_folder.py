"""The truck folder (forkride.truck.folder): truck.yaml and its rides, read with the drop readers, every bad
case with its one-line message; and `forkride check` on a truck folder."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from forkride import exports
from forkride.cli import main
from forkride.contracts import AccelerationRecord
from forkride.errors import InputError
from forkride.truck import folder as tf, foldercheck as fc
from forkride.truck.clipping import flat_tops

REPO = Path(__file__).resolve().parents[1]
LOAD_CASES = ["loaded", "unloaded"]
G = 9.80665  # standard gravity, m/s^2 (ISO 80000-3): the unit g
FS = 200.0
T = np.arange(0.0, 6.0, 1.0 / FS)
#: a floor's bar hits (4.5 Hz body bounce, decaying) and the seat's slower 2 Hz motion, m/s^2
BASE = 1.5 * np.exp(-0.8 * T) * np.sin(2 * np.pi * 4.5 * T)
PAD = 0.6 * np.exp(-0.5 * T) * np.sin(2 * np.pi * 2.0 * T)

TRUCK_HEAD = """truck: "TCM 25 counterbalance truck, serial 41-2291"
test_date: 2026-10-20
tires: cushionline
seat_behind_front_axle_m: 0.95
seat: "Mechanical suspension seat, driver 78 kg"
rides:
"""


def _csv(path, t, columns, header=()):
    """A multi-channel delimited export: a time column, then one column per (name, values)."""
    names = ",".join(["Time [s]"] + [n for n, _ in columns])
    rows = "\n".join(",".join(f"{v:.9g}" for v in row) for row in zip(t, *[v for _, v in columns]))
    Path(path).write_text("\n".join([*header, names, rows]) + "\n", encoding="utf-8")


def _uff(path, records, fs=FS):
    """A universal file with one dataset 58 time record per (name, values, unit label), in that order."""
    import pyuff

    sets = [pyuff.prepare_58(binary=0, id1="Ride", id2=name, id3="", id4="", id5="", func_type=1, rsp_node=i + 1,
                             rsp_dir=3, ref_node=0, ref_dir=0, abscissa_spacing=1, abscissa_spec_data_type=17,
                             abscissa_axis_units_lab="s", ordinate_spec_data_type=12, ordinate_axis_units_lab=unit,
                             orddenom_spec_data_type=0, z_axis_spec_data_type=0, data=np.asarray(y, float),
                             x=np.arange(len(y)) / fs)
            for i, (name, y, unit) in enumerate(records)]
    pyuff.UFF(str(path)).write_sets(sets, mode="add")


def _ride(file, load_case="unloaded", speed=0.8, channels=None, **extra):
    text = f"  - file: {file}\n    load_case: {load_case}\n    speed_m_per_s: {speed}\n"
    if channels is not None:
        text += "    channels: {" + ", ".join(f"{k}: {json.dumps(v)}" for k, v in channels.items()) + "}\n"
    return text + "".join(f"    {k}: {json.dumps(v)}\n" for k, v in extra.items())


@pytest.fixture()
def truck(tmp_path):
    """A valid truck folder: four rides in four formats, channels by name and by number, units g and mm/s^2."""
    d = tmp_path / "truck"
    d.mkdir()
    # both channels in one CSV, in g, the unit stated by truck.yaml (the header says none)
    _csv(d / "unloaded_080.csv", T, [("floor Z", BASE / G), ("seat pad Z", PAD / G)], header=["Test-track ride"])
    # both channels in one UFF 58, the pad first, in mm/s^2: chosen by number
    _uff(d / "loaded_080.uff", [("seat pad Z", PAD * 1e3, "mm/s^2"), ("floor Z", BASE * 1e3, "mm/s^2")])
    # the project's writers: one channel per file, the seat base only (no seat pad)
    exports.write_delimited(d / "unloaded_120.csv", AccelerationRecord(t=T, a=BASE, fs=FS, channel="floor Z"))
    exports.write_pulse(d / "loaded_120.txt", AccelerationRecord(t=T, a=BASE, fs=FS, channel="floor Z"), units="g")
    # another recording, not named by truck.yaml: the bad rides below name it
    _csv(d / "spare.csv", T, [("floor Z", 0.9 * BASE / G), ("seat pad Z", 0.9 * PAD / G)])
    (d / "truck.yaml").write_text(
        TRUCK_HEAD
        + _ride("unloaded_080.csv", channels={"seat_base": "floor Z", "seat_pad": "seat pad Z"}, units="g")
        + _ride("loaded_080.uff", "loaded", channels={"seat_base": 2, "seat_pad": 1})
        + _ride("unloaded_120.csv", speed=1.2)
        + _ride("loaded_120.txt", "loaded", 1.2, channels={"seat_base": "floor z"}), encoding="utf-8")
    return d


def test_a_valid_folder_reads_every_ride_in_si(truck):
    t = tf.read_truck_folder(truck, load_cases=LOAD_CASES)
    assert (t.truck, t.tires, t.test_date, t.seat_behind_front_axle_m) == (
        "TCM 25 counterbalance truck, serial 41-2291", "cushionline", "2026-10-20", 0.95)
    assert t.seat == "Mechanical suspension seat, driver 78 kg" and t.problems == ()
    assert [r.file for r in t.rides] == ["unloaded_080.csv", "loaded_080.uff", "unloaded_120.csv", "loaded_120.txt"]
    csv, uff, single, pulse = t.rides
    # g and mm/s^2 converted: the written m/s^2 back (9 digits in the CSV, 6 in the UFF's E13.5 fields)
    np.testing.assert_allclose(csv.seat_base, BASE, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(csv.seat_pad, PAD, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(uff.seat_base, BASE, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(uff.seat_pad, PAD, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(pulse.seat_base, BASE, rtol=1e-8, atol=1e-9)
    assert csv.channels == {"seat_base": "floor Z", "seat_pad": "seat pad Z"}
    assert uff.channels == {"seat_base": "floor Z", "seat_pad": "seat pad Z"}  # by number, other order
    assert pulse.channels == {"seat_base": "floor Z"}  # the name matched without regard to case
    # a ride without a seat pad: allowed, and its file's only channel is the seat base
    assert single.seat_pad is None and set(single.channels) == {"seat_base"} and single.speed_m_per_s == 1.2
    for r in t.rides:
        assert r.fs_hz == FS and len(r.seat_base) == len(T) and r.duration_s == pytest.approx(6.0) and r.flags == ()
    assert {r.load_case for r in t.rides} == {"loaded", "unloaded"}
    assert fc.truck_folder_problems(truck, load_cases=LOAD_CASES, suppliers=["cushionline", "tablone"]) == []
    assert tf.truck_inputs(truck) == [f"{truck.as_posix()}/{n}" for n in
                                      ("truck.yaml", "unloaded_080.csv", "loaded_080.uff", "unloaded_120.csv",
                                       "loaded_120.txt")]


@pytest.mark.parametrize("case, expected", [
    ("missing", "truck/truck.yaml: truck.yaml: not found: a truck folder holds a truck.yaml (docs/truck.md)"),
    ("invalid YAML", "truck/truck.yaml: YAML: expected ',' or ']', but got '<stream end>' at line 2 "
                     "(only plain YAML is accepted)"),
    ("unknown key", "truck/truck.yaml: (top level): Additional properties are not allowed ('driver' was unexpected)"),
    ("unknown ride key", "truck/truck.yaml: rides.0: Additional properties are not allowed ('speed_kmh' was "
                         "unexpected)"),
    ("no rides", "truck/truck.yaml: rides: [] should be non-empty"),
    ("bad date", "truck/truck.yaml: test_date: '20-10-2026' is not an ISO 8601 date (YYYY-MM-DD)"),
    ("nothing readable", "truck/truck.yaml: rides: none of the 1 ride(s) could be read; first: "
                         "truck/gone.csv: file: file not found"),
])
def test_a_bad_truck_yaml_raises_one_line(truck, monkeypatch, case, expected):
    monkeypatch.chdir(truck.parent)
    y = truck / "truck.yaml"
    text = y.read_text()
    edits = {
        "missing": lambda: y.unlink(),
        "invalid YAML": lambda: y.write_text("truck: [unclosed\n"),
        "unknown key": lambda: y.write_text("driver: Jo\n" + text),
        "unknown ride key": lambda: y.write_text(text.replace("    speed_m_per_s: 0.8\n",
                                                              "    speed_m_per_s: 0.8\n    speed_kmh: 2.9\n", 1)),
        "no rides": lambda: y.write_text(TRUCK_HEAD.replace("rides:\n", "rides: []\n")),
        "bad date": lambda: y.write_text(text.replace("2026-10-20", "'20-10-2026'")),
        "nothing readable": lambda: y.write_text(TRUCK_HEAD + _ride("gone.csv")),
    }
    edits[case]()
    with pytest.raises(InputError) as err:
        tf.read_truck_folder("truck", load_cases=LOAD_CASES)
    assert str(err.value) == expected and "\n" not in str(err.value)
    ride_lines = ["truck/gone.csv: file: file not found"] if case == "nothing readable" else []
    assert fc.truck_folder_problems("truck", load_cases=LOAD_CASES, suppliers=["cushionline"]) == ride_lines + [expected]


def _two_records_of_different_length(d):
    _uff(d / "short.uff", [("floor Z", BASE, "m/s^2"), ("seat pad Z", PAD[:-100], "m/s^2")])


@pytest.mark.parametrize("ride, make, expected", [
    (_ride("spare.csv", "heavy", channels={"seat_base": "floor Z"}, units="g"), None,
     "truck/spare.csv: load_case: 'heavy' is not a load case of vehicle.load_cases (known: loaded, unloaded)"),
    (_ride("unloaded_100.csv"), None, "truck/unloaded_100.csv: file: file not found"),
    (_ride("unloaded_080.csv", channels={"seat_base": "floor Z"}, units="g"), None,
     "truck/unloaded_080.csv: file: the same recording as truck/unloaded_080.csv (same content): each ride is a "
     "recording of its own"),
    (_ride("../raw_data/x.csv"), None, "truck/../raw_data/x.csv: file: '..' and empty path parts are not allowed"),
    (_ride("spare.csv", channels={"seat_base": "floor Y"}, units="g"), None,
     "truck/spare.csv: channels.seat_base: no channel 'floor Y' in the file; it holds: 1 'floor Z', "
     "2 'seat pad Z'"),
    (_ride("spare.csv", channels={"seat_base": 1, "seat_pad": 3}, units="g"), None,
     "truck/spare.csv: channels.seat_pad: channel number 3 is out of range: the file holds 2 channel(s): "
     "1 'floor Z', 2 'seat pad Z'"),
    (_ride("spare.csv", units="g"), None,
     "truck/spare.csv: channels.seat_base: 2 acceleration channels and none chosen: 1 'floor Z', "
     "2 'seat pad Z'; name the seat base (and the seat pad) under the ride's channels: in truck.yaml, by name or "
     "number"),
    (_ride("spare.csv", channels={"seat_base": "floor Z", "seat_pad": 1}, units="g"), None,
     "truck/spare.csv: channels: seat_base and seat_pad name the same channel 1 'floor Z'"),
    (_ride("spare.csv", channels={"seat_base": "floor Z"}), None,
     "truck/spare.csv: units: the file does not state the acceleration unit; give it (--units m/s^2, g or "
     "mm/s^2)"),
    (_ride("short.uff", channels={"seat_base": "floor Z", "seat_pad": "seat pad Z"}), _two_records_of_different_length,
     "truck/short.uff: channels: seat_base 'floor Z' has 1200 samples at 200 Hz from 0 s, seat_pad 'seat pad Z' "
     "1100 at 200 Hz from 0 s: both channels of a ride must have the same rate, start and length"),
], ids=["unknown load case", "missing file", "duplicate recording", "outside the folder", "missing channel",
        "channel number out of range", "ambiguous channel", "same channel twice", "no unit", "different lengths"])
def test_a_bad_ride_is_left_out_with_its_line(truck, monkeypatch, ride, make, expected):
    monkeypatch.chdir(truck.parent)
    if make:
        make(truck)
    y = truck / "truck.yaml"
    y.write_text(y.read_text() + ride)
    t = tf.read_truck_folder("truck", load_cases=LOAD_CASES)
    assert len(t.rides) == 4 and t.problems == (expected,)
    assert fc.truck_folder_problems("truck", load_cases=LOAD_CASES, suppliers=["cushionline"]) == [expected]


def test_tires_naming_an_absent_supplier_is_a_problem(truck):
    lines = fc.truck_folder_problems(truck, load_cases=LOAD_CASES, suppliers=["softgrip", "tablone"])
    assert lines == [f"{truck.as_posix()}/truck.yaml: tires: 'cushionline' names no accepted supplier of raw_data "
                     "(raw_data holds softgrip, tablone): the rides' tires are unknown and the calibration is refused"]
    assert fc.check_truck_folder(truck, load_cases=LOAD_CASES, suppliers=[])["status"] == "refused"


def test_no_seat_pad_anywhere_is_a_note_not_a_problem(tmp_path):
    d = tmp_path / "truck"
    d.mkdir()
    exports.write_delimited(d / "ride.csv", AccelerationRecord(t=T, a=BASE, fs=FS))
    (d / "truck.yaml").write_text(TRUCK_HEAD + _ride("ride.csv"))
    report = fc.check_truck_folder(d, load_cases=LOAD_CASES, suppliers=["cushionline"])
    assert report["problems"] == [] and report["status"] == "warning"
    assert report["notes"] == [f"{d.as_posix()}/truck.yaml: channels.seat_pad: no ride has a seat-pad channel: the "
                               "seat cannot be identified; the ranking is at the seat base unless vehicle.seat of "
                               "config.yaml states a seat"]


def test_flat_tops_find_clipping_not_smooth_peaks():
    fs = 1000.0
    t = np.arange(0.0, 4.0, 1.0 / fs)
    hits = 3.0 * np.exp(-0.6 * t) * np.sin(2 * np.pi * 4.5 * t)
    clipped = np.clip(hits, -2.0, 2.0)
    tops = flat_tops(clipped)
    assert tops and {v for _, _, v in tops} == {2.0, -2.0}
    first = int(np.argmax(np.abs(hits) > 2.0))  # where the true record first passes the rail
    assert tops[0][0] == first and np.all(np.abs(clipped[tops[0][0]:tops[0][1]]) == 2.0)
    # the rounded crest of a clean 2 Hz seat motion: 7 samples within 0.1 % of it, yet no rail
    seat = 0.5 * np.sin(2 * np.pi * 2.0 * t)
    assert np.sum(np.abs(seat) >= 0.5 * (1 - 1e-3)) > 3 * 8 and flat_tops(seat) == []
    assert flat_tops(hits) == []
    noisy = hits + np.random.default_rng(1).normal(0.0, 0.02, t.size)
    assert flat_tops(noisy) == []
    assert flat_tops(np.zeros(100)) == []
    # a sharp crest caught by three samples within 0.1 % (an exporter's resampling of a 1 kHz ride at
    # 2 kHz gave this one): entered and left by large steps, but it creeps; the same steps onto a held
    # value are a rail
    crest = np.array([0.0, 1.2, 2.41, 2.6124, 2.6129, 2.6133, 2.43, 1.1, 0.0, -1.0])
    assert flat_tops(crest) == []
    rail = crest.copy()
    rail[3:6] = 2.6133
    assert flat_tops(rail) == [(3, 6, 2.6133)]


def test_a_clipped_channel_is_read_and_flagged(tmp_path):
    d = tmp_path / "truck"
    d.mkdir()
    _csv(d / "ride.csv", T, [("floor Z", np.clip(BASE, -1.0, 1.0)), ("seat pad Z", PAD)],
         header=["Units: m/s^2"])
    (d / "truck.yaml").write_text(TRUCK_HEAD + _ride("ride.csv", channels={"seat_base": "floor Z",
                                                                          "seat_pad": "seat pad Z"}))
    t = tf.read_truck_folder(d, load_cases=LOAD_CASES)
    (ride,) = t.rides
    assert t.problems == () and len(ride.flags) == 1
    assert ride.flags[0].startswith(f"{d.as_posix()}/ride.csv: channels.seat_base: clipping or overload of 'floor Z': ")
    assert "at +1 m/s^2 and -1 m/s^2" in ride.flags[0] and ride.flags[0].endswith("the calibration leaves this ride out")
    assert fc.truck_folder_problems(d, load_cases=LOAD_CASES, suppliers=["cushionline"]) == list(ride.flags)


# -- forkride check <truck folder> ---------------------------------------------------------------

@pytest.fixture()
def study(tmp_path, truck):
    """A study folder: config.yaml (the project's) and a raw_data holding the cushionline supplier."""
    shutil.copy(REPO / "config.yaml", tmp_path / "config.yaml")
    (tmp_path / "raw_data" / "cushionline").mkdir(parents=True)
    shutil.copy(REPO / "raw_data" / "cushionline" / "supplier.yaml", tmp_path / "raw_data" / "cushionline")
    return tmp_path


def test_check_a_truck_folder(study, truck, capsys, monkeypatch):
    monkeypatch.chdir(study)
    assert main(["check", "truck"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == ("truck/truck.yaml: truck folder valid (TCM 25 counterbalance truck, serial 41-2291, tires "
                      "cushionline, 4 of 4 ride(s) read)")
    row = next(ln for ln in out if ln.startswith("loaded_080.uff"))
    assert row.split() == ["loaded_080.uff", "loaded", "0.800", "uff58", "floor", "Z", "seat", "pad", "Z", "200",
                           "6.000", "mm/s^2", "ok"]
    assert out[out.index(row) + 1] == "  channels in the file: 1 'seat pad Z', 2 'floor Z'"
    assert main(["check", "truck", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["schema"] == "forkride.cli.check_truck" and report["problems"] == []
    assert [r["seat_pad"] for r in report["rides"]] == ["seat pad Z", "seat pad Z", "", ""]


def test_check_a_truck_folder_exit_2_with_every_problem_line(study, truck, capsys, monkeypatch):
    monkeypatch.chdir(study)
    y = truck / "truck.yaml"
    y.write_text(y.read_text().replace("tires: cushionline", "tires: nosuch") + _ride("gone.csv"))
    assert main(["check", "truck"]) == 2
    out = capsys.readouterr().out
    assert "problem: truck/gone.csv: file: file not found\n" in out
    assert "problem: truck/truck.yaml: tires: 'nosuch' names no accepted supplier of raw_data (raw_data holds " \
           "cushionline)" in out
    assert "3 of 5 ride(s) read" not in out and "4 of 5 ride(s) read" in out


def test_check_a_truck_folder_flagged_exit_3_bad_yaml_exit_2(study, truck, capsys, monkeypatch):
    monkeypatch.chdir(study)
    _csv(truck / "clipped.csv", T, [("floor Z", np.clip(BASE, -1.0, 1.0))], header=["Units: m/s^2"])
    y = truck / "truck.yaml"
    y.write_text(y.read_text() + _ride("clipped.csv"))
    assert main(["check", "truck"]) == 3
    assert "problem: truck/clipped.csv: channels.seat_base: clipping or overload of 'floor Z'" in capsys.readouterr().out
    y.write_text("truck: x\ntires: cushionline\nrides: [{file: a.csv, load_case: unloaded, speed_m_per_s: -1}]\n")
    assert main(["check", "truck"]) == 2
    err = capsys.readouterr().err
    assert err == "forkride: error: truck/truck.yaml: rides.0.speed_m_per_s: -1 is less than or equal to the " \
                  "minimum of 0\n"
