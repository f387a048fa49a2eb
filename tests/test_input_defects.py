"""Inputs as other tools write them that were once read wrongly or refused unclearly.

Each file is laid out here by hand, as the tool that writes it lays it out (not by forkride's own
writers): a UFF 58 ASCII file re-saved by a Windows editor (UTF-8 byte-order mark first), a record
exported across one spreadsheet row, and a manifest naming a file with control characters under
``strict: true``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forkride.errors import InputError
from forkride.exports.readers import read
from forkride.pipeline.manifest import try_load_manifest
from forkride.pipeline.suppliers import discover_suppliers, strict_problems

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "supplier.schema.yaml"
BOM = b"\xef\xbb\xbf"


def _uff58_ascii(values, dt_s, unit="m/s^2", date="12-Mar-24", time="09:14:03") -> bytes:
    """A dataset 151 header and one dataset 58 time record as LMS Test.Lab writes them (fixed
    columns: 151 record 4 2A10,3I10, records 5 and 7 2A10; 58 record 6 2(I5,I10),2(1X,10A1,I10,I4);
    record 7 3I10,3E13.5; records 8-11 I10,3I5,2(1X,20A1); data 6E13.5 per line), CR LF line
    ends as on Windows."""
    stamp = f"{date:<10}{time:<10}"
    lines = ["    -1", "   151",
             "drop rig model", "front tire drop test", "Simcenter Testlab",
             f"{stamp}{0:10d}{0:10d}{0:10d}", stamp, "Simcenter Testlab", stamp,
             "    -1", "    -1", "    58",
             "Point1+Z", "drop 1", f"{date:<20}", "NONE", "NONE",
             f"{1:5d}{0:10d}{1:5d}{0:10d} {'Point1':<10}{1:10d}{3:4d} {'NONE':<10}{0:10d}{0:4d}",
             f"{2:10d}{len(values):10d}{1:10d}{0.0:13.5E}{dt_s:13.5E}{0.0:13.5E}",
             f"{17:10d}{0:5d}{0:5d}{0:5d} {'Time':<20} {'s':<20}",
             f"{12:10d}{1:5d}{0:5d}{0:5d} {'Acceleration':<20} {unit:<20}",
             f"{0:10d}{0:5d}{0:5d}{0:5d} {'NONE':<20} {'NONE':<20}",
             f"{0:10d}{0:5d}{0:5d}{0:5d} {'NONE':<20} {'NONE':<20}"]
    for i in range(0, len(values), 6):
        lines.append("".join(f"{v:13.5E}" for v in values[i:i + 6]))
    lines.append("    -1")
    return ("\r\n".join(lines) + "\r\n").encode("ascii")


def test_uff58_ascii_saved_with_a_utf8_byte_order_mark_is_read(tmp_path):
    values = np.round(3.0 * np.sin(np.arange(600) / 7.0), 4)
    plain = tmp_path / "plain.uff"
    plain.write_bytes(_uff58_ascii(values, 1e-4))
    marked = tmp_path / "drop1.uff"
    marked.write_bytes(BOM + plain.read_bytes())
    rec = read(marked)
    assert rec.fmt == "uff58"
    assert len(rec.channels) == 1
    assert rec.fs == pytest.approx(10000.0)
    assert rec.unit_in_file == "m/s^2"
    np.testing.assert_allclose(rec.a, values, rtol=1e-5, atol=1e-9)
    assert rec.meta.get("uff_date") == "12-Mar-24 09:14:03"
    # the same record as the file without the mark
    np.testing.assert_array_equal(rec.a, read(plain).a)


def _transposed_row(n: int, sep=",", decimal=".") -> bytes:
    """One row of n accelerations, as a spreadsheet writes a record held across a row (Excel
    "CSV UTF-8": a byte-order mark, CR LF)."""
    rng = np.random.default_rng(7)
    cells = [f"{v:.6f}".replace(".", decimal) for v in rng.normal(0.0, 2.0, n)]
    return BOM + (sep.join(cells) + "\r\n").encode("ascii")


@pytest.mark.parametrize("sep, decimal", [(",", "."), (";", ",")])
def test_a_record_across_one_row_is_refused_as_one_row_of_values(tmp_path, sep, decimal):
    path = tmp_path / "front_drop1.csv"
    path.write_bytes(_transposed_row(35839, sep, decimal))
    with pytest.raises(InputError) as err:
        read(path, fs_hz=25600, units="g")
    e = err.value
    assert e.source == str(path) and e.field == "data"
    assert "one row of 35839 values" in e.reason and "no samples in columns" in e.reason
    assert "channel" not in e.reason


def test_a_record_across_labelled_rows_is_refused_as_rows_of_values(tmp_path):
    """Time and acceleration each across a row, the label in the first cell (a transposed sheet)."""
    t = np.arange(2000) / 25600
    a = np.sin(t * 300)
    text = ("time [s];" + ";".join(f"{v:.8f}" for v in t) + "\r\n"
            + "acc [g];" + ";".join(f"{v:.6f}" for v in a) + "\r\n")
    path = tmp_path / "rear_drop1.csv"
    path.write_text(text, encoding="utf-8", newline="")
    with pytest.raises(InputError) as err:
        read(path)
    assert err.value.field == "data"
    assert "2 rows of 2000 values" in err.value.reason and "no samples in columns" in err.value.reason


def test_a_wide_table_of_many_rows_is_still_read_as_columns(tmp_path):
    """Twenty columns down 400 rows are twenty channels, not a transposed export."""
    rng = np.random.default_rng(3)
    data = rng.normal(size=(400, 20))
    header = "Sample rate: 10000 Hz\nUnit: g\n" + ",".join(f"ch{j}" for j in range(20)) + "\n"
    path = tmp_path / "wide.csv"
    path.write_text(header + "\n".join(",".join(f"{v:.5f}" for v in row) for row in data) + "\n")
    rec = read(path, channel="ch4")
    np.testing.assert_allclose(rec.a / 9.80665, data[:, 4], atol=1e-5)


def test_strict_refusal_names_supplier_and_manifest_field_of_a_control_character_name(tmp_path):
    raw = tmp_path / "raw_data"
    folder = raw / "acme"
    folder.mkdir(parents=True)
    (folder / "good.csv").write_text("Sample rate: 10000 Hz\nUnit: g\n" + "0.1\n" * 100)
    # as a hostile or broken tool writes the manifest: a newline and ANSI escapes in a file name
    (folder / "supplier.yaml").write_text(
        'manufacturer: Acme\npositions:\n  front:\n    model: A\n    size: 7.00-12\n'
        '    mass_kg: 58.1\n    drop_height_m: 0.25\n'
        '    files: [good.csv, "x.csv\\n\\e[31mrejected everything.csv", missing.csv]\n', encoding="utf-8")
    ids, refused = discover_suppliers(raw)
    manifests = {s: try_load_manifest(raw / s, SCHEMA) for s in ids}
    lines = strict_problems(refused, manifests)
    assert len(lines) == 2
    for line in lines:
        assert "\n" not in line and "\x1b" not in line
        assert line.startswith(f"{raw.as_posix()}/acme/supplier.yaml: positions.front.files[")
    assert "files[1] ('x.csv\\n\\x1b[31mrejected everything.csv'): file name holds control characters" in lines[0]
    assert lines[1].endswith(f"files[2] ({raw.as_posix()}/acme/missing.csv): file not found")
