"""Readers: round trips through every format, detection by content, and every refusal."""

import numpy as np
import pytest

from forkride import exports
from forkride.contracts import UNIT_SCALE
from forkride.identify import bounce
from forkride.exports import readers
from forkride.errors import InputError

G = bounce.STANDARD_GRAVITY


@pytest.fixture(scope="module")
def rec():
    # short record at an awkward rate: 1/51200 s is not exact in 6 digits (the pyuff caveat)
    return bounce.synthesise(2.053e6, 2497.0, 58.1, 0.25, fs_hz=51200, duration_s=0.4, noise_rms=2.0)


def _same(got, want, fmt, unit="m/s^2", atol=1e-5):
    assert got.fmt == fmt
    assert got.fs == want.fs
    assert len(got.a) == len(want.a)
    np.testing.assert_allclose(got.t, want.t, atol=1e-9)
    np.testing.assert_allclose(got.a, want.a, rtol=1e-7, atol=atol)
    assert got.unit_in_file == unit
    assert got.scale_to_si == UNIT_SCALE[unit]


@pytest.mark.parametrize("delimiter,decimal,units", [(",", ".", "m/s^2"), (";", ",", "g"),
                                                     ("\t", ".", "mm/s^2"), ("\t", ",", "g")])
def test_delimited_round_trip(tmp_path, rec, delimiter, decimal, units):
    p = tmp_path / "drop.csv"
    exports.write_delimited(p, rec, delimiter=delimiter, decimal=decimal, units=units)
    _same(readers.read(p), rec, "delimited", units)


def test_delimited_without_time_column_rate_in_header(tmp_path, rec):
    p = tmp_path / "drop.txt"
    exports.write_delimited(p, rec, delimiter=";", decimal=",", units="g", time_column=False)
    assert "," in p.read_text().splitlines()[5]  # decimal comma really written
    _same(readers.read(p), rec, "delimited", "g")


def test_delimited_rate_and_units_from_caller(tmp_path, rec):
    p = tmp_path / "bare.csv"
    exports.write_delimited(p, rec, time_column=False, header_lines=[], units="g")
    p.write_text("\n".join(p.read_text().splitlines()[1:]) + "\n")  # no header at all
    with pytest.raises(InputError, match="sample rate"):
        readers.read(p, units="g")
    with pytest.raises(InputError, match="units"):
        readers.read(p, fs_hz=51200)
    _same(readers.read(p, fs_hz=51200, units="g"), rec, "delimited", "g")


def test_multi_line_header(tmp_path, rec):
    p = tmp_path / "long_header.csv"
    head = ["Supplier: ACME Tyres", "Test: drop 3 of 5; tire 7.00-12", "Operator: J. Smith",
            "Date: 2024-05-02", "Units: g", "", "# comment line"]
    exports.write_delimited(p, rec, delimiter=";", decimal=",", units="g", header_lines=head)
    got = readers.read(p)
    _same(got, rec, "delimited", "g")
    assert "ACME" in got.meta["header"]


def test_time_column_in_ms_and_units_from_header_key(tmp_path, rec):
    p = tmp_path / "ms.csv"
    lines = ["Unit: m/s^2", "time [ms],acc"] + [f"{1e3 * t:.9g},{a:.9g}" for t, a in zip(rec.t, rec.a)]
    p.write_text("\n".join(lines) + "\n")
    _same(readers.read(p), rec, "delimited")


@pytest.mark.parametrize("decimal", [".", ","])
def test_pulse_round_trip(tmp_path, rec, decimal):
    p = tmp_path / "drop_pulse.txt"
    exports.write_pulse(p, rec, units="g", decimal=decimal)
    _same(readers.read(p), rec, "pulse", "g")


@pytest.mark.parametrize("binary", [False, True])
def test_uff_round_trip_and_six_digit_increment(tmp_path, rec, binary):
    p = tmp_path / "drop.uff"
    exports.write_uff(p, rec, binary=binary, units="g")
    got = readers.read(p)
    # abscissa_inc is stored as 1.95313e-05 (51199.87 Hz): the reader recovers 51200 Hz
    assert 1.0 / float(got.meta["abscissa_inc"]) != 51200.0
    _same(got, rec, "uff58b" if binary else "uff58", "g", atol=1e-4 if not binary else 1e-9)


def test_uff58b_rewritten_in_place_is_not_empty(tmp_path, rec):
    p = tmp_path / "again.uff"
    exports.write_uff(p, rec, binary=True)
    exports.write_uff(p, rec, binary=True)
    assert p.stat().st_size > 8 * len(rec.a)
    _same(readers.read(p), rec, "uff58b", atol=1e-9)


def test_format_chosen_by_content_not_extension(tmp_path, rec):
    a, b, c = tmp_path / "really_pulse.csv", tmp_path / "really_csv.uff", tmp_path / "really_uff.txt"
    exports.write_pulse(a, rec)
    exports.write_delimited(b, rec)
    exports.write_uff(c, rec, binary=True)
    assert (readers.read(a).fmt, readers.read(b).fmt, readers.read(c).fmt) == ("pulse", "delimited", "uff58b")


def test_snap_sample_rate():
    assert readers.snap_sample_rate(1 / 1.95313e-05) == 51200.0
    assert readers.snap_sample_rate(12799.99) == 12800.0
    assert readers.snap_sample_rate(1234.5678) == 1234.5678  # a real non-integer rate stays


# ------------------------------------------------------------------------------------------ bad

def _csv(tmp_path, text, name="bad.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _rows(n=100, fs=1000.0, unit="g", f=lambda i: f"{i / 1000.0:.6f},{0.01 * i:.4f}"):
    return f"time [s],acc [{unit}]\n" + "\n".join(f(i) for i in range(n)) + "\n"


def _refused(p, field, **kw):
    with pytest.raises(InputError) as exc:
        readers.read(p, **kw)
    msg = str(exc.value)
    assert str(p) in msg and "\n" not in msg
    assert exc.value.field == field, msg
    return msg


def test_good_small_csv_is_read(tmp_path):
    r = readers.read(_csv(tmp_path, _rows()))
    assert r.fs == 1000.0 and r.a[10] == pytest.approx(0.1 * G)


def test_empty_and_whitespace(tmp_path):
    _refused(_csv(tmp_path, ""), "file")
    _refused(_csv(tmp_path, "\n \n\t\n"), "file")


def test_header_only(tmp_path):
    _refused(_csv(tmp_path, "Sample rate: 1000 Hz\ntime [s],acc [g]\n"), "data")
    _refused(_csv(tmp_path, "Header Size:\t3\nX-Axis size:\t10\nX-Axis delta:\t0.001\nSignalUnit:\tg\n"), "data")


def test_non_numeric_value(tmp_path):
    text = _rows().replace("0.050000,0.5000", "0.050000,abc")
    assert "abc" in text
    _refused(_csv(tmp_path, text), "data")


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf", "NaN"])
def test_nan_and_inf(tmp_path, bad):
    text = _rows().replace("0.050000,0.5000", f"0.050000,{bad}")
    assert "0.5000" not in text
    assert "row 51" in _refused(_csv(tmp_path, text), "acceleration")


def test_non_monotonic_and_duplicated_time(tmp_path):
    dup = _rows().replace("0.051000,", "0.050000,")
    assert "duplicated" in _refused(_csv(tmp_path, dup), "time")
    back = _rows().replace("0.051000,", "0.049000,")
    assert "non-monotonic" in _refused(_csv(tmp_path, back), "time")


def test_non_uniform_sampling(tmp_path):
    gap = _rows(f=lambda i: f"{(i + (i > 50)) / 1000.0:.6f},{0.01 * i:.4f}")  # one sample missing
    assert "non-uniform" in _refused(_csv(tmp_path, gap), "time")


def test_absurd_sample_rate(tmp_path):
    slow = _rows(f=lambda i: f"{i * 0.1:.6f},{0.01 * i:.4f}")  # 10 Hz
    _refused(_csv(tmp_path, slow), "sample rate")
    _refused(_csv(tmp_path, _rows()), "sample rate", fs_hz=5e6)


def test_unknown_and_conflicting_units(tmp_path):
    assert "'V'" in _refused(_csv(tmp_path, _rows(unit="V")), "units")
    _refused(_csv(tmp_path, _rows(unit="g")), "units", units="m/s^2")


def test_pulse_overrun_is_refused(tmp_path, rec):
    p = tmp_path / "overload.txt"
    exports.write_pulse(p, rec, overrun=True)
    assert "overload" in _refused(p, "Overrun")


def test_pulse_unknown_unit_and_size_mismatch(tmp_path, rec):
    p = tmp_path / "volts.txt"
    exports.write_pulse(p, rec)
    text = p.read_text()
    p.write_text(text.replace("SignalUnit:\tm/s^2", "SignalUnit:\tV"))
    _refused(p, "units")
    p.write_text(text.replace(f"X-Axis size:\t{len(rec.a)}", f"X-Axis size:\t{len(rec.a) - 5}"))
    _refused(p, "X-Axis size")


def test_pulse_absurd_size_refused_before_reading(tmp_path, rec):
    p = tmp_path / "huge.txt"
    exports.write_pulse(p, rec)
    p.write_text(p.read_text().replace(f"X-Axis size:\t{len(rec.a)}", "X-Axis size:\t900000000"))
    assert "cannot be in a file" in _refused(p, "X-Axis size")


def test_uff_absurd_num_pts_refused(tmp_path, rec):
    p = tmp_path / "huge.uff"
    exports.write_uff(p, rec)
    lines = p.read_text().splitlines()
    assert lines[8].split()[1] == str(len(rec.a))
    lines[8] = lines[8].replace(f"{len(rec.a):10d}", f"{999999999:10d}", 1)
    p.write_text("\n".join(lines) + "\n")
    _refused(p, "num_pts")


def test_too_large_file_refused_before_reading(tmp_path):
    p = _csv(tmp_path, _rows())
    assert "exceeds" in _refused(p, "file size", max_bytes=100)


def test_not_utf8_and_binary_garbage(tmp_path):
    p = tmp_path / "latin1.csv"
    p.write_bytes(_rows().replace("acc [g]", "Beschleunigung \u00b5 [g]").encode("latin-1"))
    _refused(p, "encoding")
    q = tmp_path / "garbage.csv"
    q.write_bytes(bytes(range(256)) * 10)
    _refused(q, "encoding")
    r = _csv(tmp_path, "lorem ipsum dolor\nsit amet\n" * 20, "words.csv")
    _refused(r, "data")


def test_missing_file(tmp_path):
    _refused(tmp_path / "nope.csv", "file")


def test_too_few_samples(tmp_path):
    _refused(_csv(tmp_path, _rows(n=5)), "acceleration")


def _variant_text(rec, kind):
    g = [f"{v:.9g}" for v in rec.a / G]
    t = [f"{v:.9g}" for v in rec.t]
    comma = [f"{ti};{ai}".replace(".", ",") for ti, ai in zip(t, g)]
    return {
        "crlf_bom_quoted": "\ufeff\"Time [s]\";\"Acc [g]\"\r\n" + "\r\n".join(comma) + "\r\n",
        "whitespace": "time [s]   acc [g]\n" + "\n".join(f"{ti}   {ai}" for ti, ai in zip(t, g)) + "\n",
        "index_column": "Index;Time [s];Acc [g]\n" + "\n".join(f"{i};{r}" for i, r in enumerate(comma)) + "\n",
        "rate_in_khz": "Sample rate: 51.2 kHz\nAcc [g]\n" + "\n".join(g) + "\n",
        "step_in_header": "dt = 1.953125e-5 s\nUnit: g\n" + "\n".join(g) + "\n",
        "trailing_separator": "Time [s];Acc [g];\n" + "\n".join(r + ";" for r in comma) + "\n",
    }[kind]


@pytest.mark.parametrize("kind", ["crlf_bom_quoted", "whitespace", "index_column", "rate_in_khz",
                                  "step_in_header", "trailing_separator"])
def test_delimited_variants(tmp_path, rec, kind):
    p = tmp_path / f"{kind}.txt"
    p.write_bytes(_variant_text(rec, kind).encode("utf-8"))
    _same(readers.read(p), rec, "delimited", "g", atol=1e-5)


# ------------------------------------------------------- data rows: separators, decimals, gaps

#: 20 accelerations (m/s^2) written below in several spellings; the floats they must read as.
_A = [-1.25, 0.5, 0.003, 12.0, -0.0001, 250.0, 7.5, -3.0, 0.0, 1.0e-7,
      2.5, -2.5, 100.0, 0.125, -0.125, 3.75, 1.0, -1.0, 0.25, 42.0]
_A_TEXT = ["-1.25", "+0.5", "3e-3", "12", "-1.0E-04", "2.5e+02", "7.50", "-3.", ".0", "0.0000001",
           "2.5", "-2.5", "1e2", "0.125", "-0.125", "3.75", "1", "-1", ".25", "42"]


def _two_channel(tmp_path, rows, sep=";", name="two.csv"):
    head = f"Time [s]{sep}front [m/s^2]{sep}rear [m/s^2]\n"
    return _csv(tmp_path, head + "\n".join(rows) + "\n", name)


def test_decimal_comma_values_are_exact(tmp_path):
    rows = [f"{i / 1000:.3f};{a};{i}".replace(".", ",") for i, a in enumerate(_A_TEXT)]
    assert rows[1] == "0,001;+0,5;1"
    r = readers.read(_two_channel(tmp_path, rows), channel="front [m/s^2]")
    assert r.fs == 1000.0 and r.unit_in_file == "m/s^2"
    assert r.a.tolist() == _A
    assert readers.read(_two_channel(tmp_path, rows), channel=2).a.tolist() == [float(i) for i in range(20)]


def test_decimal_comma_file_with_a_decimal_point_is_refused(tmp_path):
    rows = [f"{i / 1000:.3f};{a};{i}".replace(".", ",") for i, a in enumerate(_A_TEXT)]
    rows[7] = "0,007;7.5;7"
    msg = _refused(_two_channel(tmp_path, rows), "data", channel=1)
    assert "data row 8, column 2: '7.5' is not a number" in msg


def test_white_space_separated_values_are_exact(tmp_path):
    # runs of spaces, leading and trailing blanks, a blank line, CRLF line ends
    rows = [f"  {i / 1000:.3f}    {a}  {i}  " for i, a in enumerate(_A_TEXT)]
    rows.insert(10, "   ")
    text = "Time [s]  front [m/s^2]  rear [m/s^2]\r\n" + "\r\n".join(rows) + "\r\n"
    p = tmp_path / "ws.txt"
    p.write_bytes(text.encode())
    r = readers.read(p, channel="front [m/s^2]")
    assert r.fs == 1000.0 and r.a.tolist() == _A


def test_trailing_separator_and_a_quoted_number(tmp_path):
    rows = [f"{i / 1000:.3f},{a},{i}," for i, a in enumerate(_A_TEXT)]
    rows[10] = '0.010,"2.5",10,'
    r = readers.read(_csv(tmp_path, "Time [s],Acc [m/s^2],rear [m/s^2],\n" + "\n".join(rows) + "\n"), channel=1)
    assert r.a.tolist() == _A


@pytest.mark.parametrize("sep, dec", [(",", "."), (";", ","), ("\t", ".")])
def test_every_field_quoted_as_spreadsheets_write(tmp_path, sep, dec):
    """A fully quoted export (csv.QUOTE_ALL, as pandas and spreadsheets write it), its header lines and a
    decimal comma inside quotes included: the same values and sample rate as the plain spelling."""
    import csv
    lines = [["Drop test export"], ["Sample rate", "1000 Hz"], ["front [m/s^2]", "rear [m/s^2]"]]
    lines += [[a.replace(".", dec), str(i)] for i, a in enumerate(_A_TEXT)]
    p = tmp_path / "quoted.csv"
    with p.open("w", newline="") as f:
        csv.writer(f, delimiter=sep, quoting=csv.QUOTE_ALL).writerows(lines)
    assert p.read_text().splitlines()[3] == sep.join(['"-1{}25"'.format(dec), '"0"'])
    r = readers.read(p, channel="front [m/s^2]")
    assert r.fs == 1000.0 and r.unit_in_file == "m/s^2"
    assert r.a.tolist() == _A


def test_quoted_export_as_pandas_writes_it_for_a_spreadsheet(tmp_path):
    """pandas' ``to_csv`` with every field quoted, semicolons, decimal comma, CRLF and a BOM (what a German
    spreadsheet opens): the known values."""
    import csv
    import pandas as pd
    p = tmp_path / "pandas.csv"
    pd.DataFrame({"Time [s]": np.arange(len(_A)) / 1000.0, "front [m/s^2]": _A}).to_csv(
        p, index=False, sep=";", decimal=",", quoting=csv.QUOTE_ALL, lineterminator="\r\n", encoding="utf-8-sig")
    assert p.read_bytes().startswith(b'\xef\xbb\xbf"Time [s]";"front [m/s^2]"\r\n"0,0";"-1,25"')
    r = readers.read(p)
    assert r.fs == 1000.0 and r.unit_in_file == "m/s^2"
    assert r.a.tolist() == _A


def test_ragged_row_refuses_the_channel_it_cuts(tmp_path):
    rows = [f"{i / 1000:.3f};{a};{i}" for i, a in enumerate(_A_TEXT)]
    rows[12] = "0.012;100"  # the rear value of row 13 is missing
    p = _two_channel(tmp_path, rows)
    msg = _refused(p, "acceleration", channel="rear [m/s^2]")
    assert "NaN or infinite value at data row 13" in msg
    assert readers.read(p, channel="front [m/s^2]").a.tolist() == _A  # the front column is whole
    rows[12] = "0.012"  # row 13 holds only its time
    msg = _refused(_two_channel(tmp_path, rows), "acceleration", channel=1)
    assert "data row 13" in msg


def test_pulse_row_with_an_extra_field_is_refused(tmp_path, rec):
    p = tmp_path / "pulse.txt"
    exports.write_pulse(p, rec, units="g")
    lines = p.read_text().splitlines()
    first = next(i for i, ln in enumerate(lines) if ln[:1].isdigit())
    lines[first + 4] += "\t1.5"
    p.write_text("\n".join(lines) + "\n")
    msg = _refused(p, "data")
    assert "data row 5 has 4 fields, the first row 3" in msg


def test_non_numeric_cell_is_named(tmp_path):
    rows = [f"{i / 1000:.3f};{a};{i}" for i, a in enumerate(_A_TEXT)]
    rows[4] = "0.004;-0.0001;n.a."
    msg = _refused(_two_channel(tmp_path, rows), "data", channel=1)
    assert "non-numeric or malformed row (data row 5, column 3: 'n.a.' is not a number)" in msg


@pytest.mark.parametrize("text,refused", [("NA", "NaN"), ("", "NaN"), ("null", "NaN"), ("inf", "infinite"),
                                          ("-Infinity", "infinite"), ("1e999", "infinite")])
def test_missing_value_texts_read_as_nan(tmp_path, text, refused):
    rows = [f"{i / 1000:.3f};{a};{i}" for i, a in enumerate(_A_TEXT)]
    rows[6] = f"0.006;7.5;{text}"
    p = _two_channel(tmp_path, rows)
    assert "data row 7" in _refused(p, "acceleration", channel=2)
    assert refused in _refused(p, "acceleration", channel=2)
    assert readers.read(p, channel=1).a.tolist() == _A


@pytest.mark.parametrize("text", ["NAN", "+nan", " NA", "1_000", "0x10", "1.5.3", "\u22124", "1e"])
def test_texts_that_are_not_numbers_refuse_the_file(tmp_path, text):
    rows = [f"{i / 1000:.3f};{a};{i}" for i, a in enumerate(_A_TEXT)]
    rows[6] = f"0.006;7.5;{text}"
    assert "data row 7, column 3" in _refused(_two_channel(tmp_path, rows), "data", channel=1)


def test_read_table_known_values():
    from forkride.exports.readers._common import read_table

    body = "1;-2,5e-3\n\n  3;4,\n5;6;7\n;8"
    got = read_table("t", body, ";", ",", ncol=2)
    want = np.array([[1.0, -0.0025], [3.0, 4.0], [5.0, 6.0], [np.nan, 8.0]])
    np.testing.assert_array_equal(got, want)
    with pytest.raises(InputError, match="data row 2 has 3 fields, the first row 2"):
        read_table("t", "1\t2\n3\t4\t5\n", "\t", ".")
    np.testing.assert_array_equal(read_table("t", "1\t2\n3\n", "\t", "."), [[1.0, 2.0], [3.0, np.nan]])
