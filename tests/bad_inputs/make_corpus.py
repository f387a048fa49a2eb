"""Write the bad-and-hostile supplier corpus of tests/bad_inputs/ (seeded, reproducible).

    python tests/bad_inputs/make_corpus.py            # re-create suppliers/ and expected.yaml
    python tests/bad_inputs/make_corpus.py --install RAW_DATA --bait DIR
                                                      # drop the corpus into a raw_data/ folder

Realistic drop records come from :func:`forkride.identify.bounce.synthesise` and are written by the
:mod:`forkride.exports` writers (the same code paths as the demo suppliers), then corrupted. The
committed result is ``suppliers/<supplier-id>/`` (folders ready to be copied into ``raw_data/``)
and ``expected.yaml``: for every item the status and reason the pipeline must give it, keyed by
the item as it appears in ``results/quality.json``.

Some cases cannot live in git portably and are made by :func:`install` when the corpus is
copied into a ``raw_data/`` folder: symlinks leading outside (to bait files in ``bait``), a sparse
file above the size cap and an oversized manifest. ``expected.yaml`` marks them ``test_time``.
"""

from __future__ import annotations

import argparse
import dataclasses
import shutil
import struct
from pathlib import Path

import numpy as np
import yaml

from forkride import exports
from forkride.identify import bounce
from forkride.textsafe import console_safe

HERE = Path(__file__).resolve().parent
SUPPLIERS = HERE / "suppliers"
EXPECTED = HERE / "expected.yaml"
README = HERE / "README.md"
SEED = 20261213
MAX_CORPUS_BYTES = 3 * 2**20

# Paper Table 1 tires: (k N/m, c N s/m, mass kg)
TIRE = {"front": (2.053e6, 2497.0, 58.1), "rear": (1.570e6, 1661.0, 30.0)}
DROP_HEIGHT_M = 0.25
#: Good records: low sample rate and short, to keep the corpus small (still a clean identification).
GOOD_FS = 6400
GOOD_S = 1.3
#: Records that fail in the reader: shorter and slower still (the reader never gets to the physics).
READER_FS = 2000
READER_S = 0.6
#: Size cap of config.yaml max_file_mb (MiB) that the test-time oversized file exceeds.
MAX_FILE_MB = 64

BAD = "zz-bad-files"
#: A truncated UFF file may be refused by its size check or by counting the values read.
TRUNCATED = ["cannot be in a file", "truncated", "the file has"]


# --------------------------------------------------------------------------------------------- #
# records


def _edited_export(path, record, old: str, new: str, writer=exports.write_delimited) -> None:
    """A good export (delimited unless ``writer`` says otherwise) with one piece of its header replaced."""
    writer(path, record)
    path.write_text(path.read_text(encoding="utf-8").replace(old, new), encoding="utf-8")


def record(pos="front", *, fs=GOOD_FS, duration=GOOD_S, seed=0, k_factor=1.0, c_factor=1.0, mass=None,
           height=DROP_HEIGHT_M, noise=0.5, pre_trigger=0.05):
    k, c, m = TIRE[pos]
    rec = bounce.synthesise(k * k_factor, c * c_factor, m if mass is None else mass, height, fs_hz=fs,
                            duration_s=duration, noise_rms=noise, highpass_hz=0.7, seed=seed,
                            pre_trigger_s=pre_trigger)
    return dataclasses.replace(rec, channel=f"{pos} wheel Z")


def with_a(rec, a):
    return dataclasses.replace(rec, a=np.asarray(a, dtype=float))


def _lines(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8").splitlines()


def _write_lines(path: Path, lines: list[str]) -> None:
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _uff_header_lines(path: Path) -> tuple[list[bytes], int]:
    """The 13 header lines of a one-set UFF 58 file (as bytes) and the offset of the data."""
    raw = path.read_bytes()
    lines, pos = [], 0
    for _ in range(13):
        end = raw.index(b"\n", pos)
        lines.append(raw[pos:end + 1])
        pos = end + 1
    return lines, pos


def _patch_uff_line(path: Path, index: int, old: str, new: str) -> None:
    """Replace ``old`` by ``new`` (same width) in header line ``index`` of a UFF file."""
    assert len(old) == len(new), (old, new)
    lines, pos = _uff_header_lines(path)
    line = lines[index].decode("ascii")
    assert old in line, (path, index, line, old)
    lines[index] = line.replace(old, new, 1).encode("ascii")
    path.write_bytes(b"".join(lines) + path.read_bytes()[pos:])


def _uff_num_pts_field(path: Path) -> str:
    lines, _ = _uff_header_lines(path)
    return lines[8].decode("ascii")[10:20]  # record 7: I10 ord_data_type, I10 num_pts, ...


# --------------------------------------------------------------------------------------------- #
# the cases


@dataclasses.dataclass
class Case:
    supplier: str
    stage: str          # reader | identify | signal | reference | manifest | folder | quality | accepted | flagged
    reason: str | list  # substring the reason must contain (or a list of alternatives)
    fmt: str = ""       # delimited | pulse | uff58 | uff58b | manifest | reference
    file: str = ""      # file name in the supplier folder (export cases)
    position: str = ""  # for exports: the manifest position listing it
    field: str = ""     # InputError.field expected (manifest and reader cases)
    status: str = "rejected"
    what: str = ""
    test_time: bool = False
    unit_only: bool = False  # a variant of another case: unit tests only, not installed for workflow runs
    item: str = ""      # the results/quality.json item (set below)
    id: str = ""        # short name of the case (set below)


CASES: list[Case] = []


def case(**kw) -> Case:
    c = Case(**kw)
    if not c.item:
        if c.stage in ("manifest",):
            c.item = f"raw_data/{c.supplier}/supplier.yaml"
        elif c.stage == "folder":
            c.item = f"raw_data/{c.supplier}"
        elif c.stage == "flagged":
            c.item = f"{c.supplier} {c.position} tire"
        elif c.stage == "reference" and c.field == "path-less":
            c.item = c.file
        else:
            c.item = f"raw_data/{c.supplier}/{c.file}"
    if not c.id:
        c.id = c.supplier if c.stage in ("manifest", "folder") else f"{c.supplier}:{c.file or c.stage}"
    assert all(x.item != c.item and x.id != c.id for x in CASES), c.item
    CASES.append(c)
    return c


def write_bad_files(folder: Path, rng: np.random.Generator) -> dict:
    """The supplier whose manifest lists one good and many bad exports per position."""
    folder.mkdir(parents=True)
    front, rear = [], []

    def add(pos, name, **kw):
        (front if pos == "front" else rear).append(name)
        return case(supplier=BAD, file=name, position=pos, **kw)

    def seed():
        return int(rng.integers(2**31))

    # --- the good files: the supplier still gets its fit from them
    good_front = record("front", seed=seed())
    exports.write_delimited(folder / "front_good.csv", good_front, time_column=False)
    add("front", "front_good.csv", stage="accepted", status="accepted", reason="", fmt="delimited",
        what="good delimited export (rate in the header): must still be fitted")
    good_rear = record("rear", seed=seed())
    exports.write_uff(folder / "rear_good.uff", good_rear, binary=True)
    add("rear", "rear_good.uff", stage="accepted", status="accepted", reason="", fmt="uff58b",
        what="good UFF 58b export: must still be fitted")

    short = record("front", fs=READER_FS, duration=READER_S, seed=seed())
    p = folder

    # --- delimited text
    (p / "empty.csv").write_bytes(b"")
    add("front", "empty.csv", stage="reader", fmt="delimited", field="file", reason="empty file",
        what="zero bytes")
    (p / "blank.csv").write_text("\n  \n\t\n\n", encoding="utf-8")
    add("front", "blank.csv", stage="reader", fmt="delimited", field="file", reason="white space only",
        what="only blank lines")
    exports.write_delimited(p / "header_only.csv", short)
    _write_lines(p / "header_only.csv", _lines(p / "header_only.csv")[:4])
    add("front", "header_only.csv", stage="reader", fmt="delimited", field="data",
        reason="no numeric data rows", what="truncated after the header: no data")
    exports.write_delimited(p / "truncated_row.csv", short)
    text = (p / "truncated_row.csv").read_text(encoding="utf-8")
    cut = text.index("\n", len(text) // 2) + 1
    row = text[cut:text.index("\n", cut)]
    (p / "truncated_row.csv").write_text(text[:cut] + row.split(",")[0] + ",", encoding="utf-8")
    add("front", "truncated_row.csv", stage="reader", fmt="delimited", field="acceleration",
        reason="data row", what="transfer cut off in the middle of a row: last row has no value")
    (p / "garbage.csv").write_bytes(rng.integers(0, 256, 6000, dtype=np.uint8).tobytes())
    add("front", "garbage.csv", stage="reader", fmt="delimited", field="encoding", reason="NUL bytes",
        what="random binary bytes with a .csv name")
    exports.write_delimited(p / "latin1.csv", short, header_lines=["Fallversuch Vorderrad", "Kanal;Z",
                                                                    "Sample rate;2000 Hz"],
                            delimiter=";", decimal=",", units="m/s^2")
    text = (p / "latin1.csv").read_text(encoding="utf-8").replace("Acceleration [m/s^2]",
                                                                   "Beschleunigung [m/s²]")
    (p / "latin1.csv").write_bytes(text.replace("Fallversuch", "Fallprüfung").encode("latin-1"))
    add("front", "latin1.csv", stage="reader", fmt="delimited", field="encoding", reason="not UTF-8",
        what="Windows-1252/Latin-1 text (ü, ²) instead of UTF-8")
    exports.write_delimited(p / "utf16.csv", record("front", fs=READER_FS, duration=0.3, seed=seed()))
    (p / "utf16.csv").write_bytes((p / "utf16.csv").read_text(encoding="utf-8").encode("utf-16"))
    add("front", "utf16.csv", stage="reader", fmt="delimited", field="encoding", reason="NUL bytes",
        what="UTF-16 text export (as some Windows tools save it)")
    a = short.a.copy()
    a[700] = np.nan
    exports.write_delimited(p / "nan.csv", with_a(short, a))
    add("front", "nan.csv", stage="reader", fmt="delimited", field="acceleration", reason="NaN or infinite",
        what="NaN in the acceleration column (logger dropout)")
    a = short.a.copy()
    a[300] = np.inf
    exports.write_delimited(p / "inf.csv", with_a(short, a), delimiter="\t")
    add("front", "inf.csv", stage="reader", fmt="delimited", field="acceleration", reason="NaN or infinite",
        what="'inf' in a tab-separated export")
    exports.write_delimited(p / "non_monotonic.csv", short)
    lines = _lines(p / "non_monotonic.csv")
    lines[400], lines[401] = lines[401], lines[400]
    _write_lines(p / "non_monotonic.csv", lines)
    add("front", "non_monotonic.csv", stage="reader", fmt="delimited", field="time",
        reason="non-monotonic time", what="two rows swapped: time goes backwards")
    t = short.t.copy()
    t[600:] += 0.05
    exports.write_delimited(p / "gap.csv", dataclasses.replace(short, t=t))
    add("front", "gap.csv", stage="reader", fmt="delimited", field="time", reason="non-uniform sampling",
        what="50 ms of samples missing (time column jumps)")
    exports.write_delimited(p / "rate_conflict.csv", short, header_lines=["Drop test export",
                                                                           "Sample rate,2500 Hz"])
    add("front", "rate_conflict.csv", stage="reader", fmt="delimited", field="sample rate",
        reason="the time column", what="header says 2500 Hz, the time column 2000 Hz")
    exports.write_delimited(p / "absurd_rate.csv", short, time_column=False,
                            header_lines=["Drop test export", "Sample rate,2e9 Hz"])
    add("front", "absurd_rate.csv", stage="reader", fmt="delimited", field="sample rate",
        reason="outside 100 Hz", what="header announces a 2 GHz sample rate, no time column")
    _edited_export(p / "unknown_unit.csv", short, "[m/s^2]", "[ft/s^2]")
    add("front", "unknown_unit.csv", stage="reader", fmt="delimited", field="units",
        reason="unknown acceleration unit", what="acceleration in ft/s^2")
    _edited_export(p / "no_unit.csv", short, "Acceleration [m/s^2]", "Acceleration")
    add("front", "no_unit.csv", stage="reader", fmt="delimited", field="units",
        reason="does not state the acceleration unit", what="no unit anywhere, none in the manifest")
    _edited_export(p / "time_in_hours.csv", short, "Time [s]", "Time [h]")
    add("front", "time_in_hours.csv", stage="reader", fmt="delimited", field="time",
        reason="unknown time unit", what="time column in hours")
    exports.write_delimited(p / "interrupted.csv", short)
    lines = _lines(p / "interrupted.csv")
    lines.insert(600, "*** buffer overflow, 312 samples lost ***")
    _write_lines(p / "interrupted.csv", lines)
    add("front", "interrupted.csv", stage="reader", fmt="delimited", field="data",
        reason="non-numeric or malformed row", what="a logger message in the middle of the data")
    (p / "not_an_export.csv").write_text(
        "<!DOCTYPE html>\n<html><head><title>Login</title></head>\n<body>Session expired, please log in"
        "</body></html>\n", encoding="utf-8")
    add("front", "not_an_export.csv", stage="reader", fmt="delimited", field="data",
        reason="no numeric data rows", what="an HTML login page saved instead of the export")
    # physics: the reader accepts them, the identification must not
    full = record("front", seed=seed())
    exports.write_delimited(p / "clipped.csv", with_a(full, np.minimum(full.a, 0.55 * full.a.max())),
                            time_column=False)
    add("front", "clipped.csv", stage="identify", fmt="delimited", field="impacts", reason="clipped",
        what="input range exceeded: impacts flat-topped at 55 % of the true peak")
    exports.write_delimited(p / "units_g_but_si.csv", full, time_column=False)
    text = (p / "units_g_but_si.csv").read_text(encoding="utf-8")
    (p / "units_g_but_si.csv").write_text(text.replace("[m/s^2]", "[g]"), encoding="utf-8")
    add("front", "units_g_but_si.csv", stage="identify", fmt="delimited", field="acceleration scale",
        reason="wrong units", what="header says g, values are m/s^2 (9.81 times too large)")

    # --- B&K PULSE ASCII
    exports.write_pulse(p / "pulse_overrun.txt", short, overrun=True)
    add("front", "pulse_overrun.txt", stage="reader", fmt="pulse", field="Overrun", reason="overloaded",
        what="Overrun: True (overload during the drop)")
    exports.write_pulse(p / "pulse_truncated.txt", short)
    lines = _lines(p / "pulse_truncated.txt")
    _write_lines(p / "pulse_truncated.txt", lines[:len(lines) // 2])
    add("front", "pulse_truncated.txt", stage="reader", fmt="pulse", field="X-Axis size",
        reason="the file has", what="second half of the rows missing")
    _edited_export(p / "pulse_absurd_size.txt", short, f"X-Axis size:\t{len(short.a)}",
                   "X-Axis size:\t900000000000", exports.write_pulse)
    add("front", "pulse_absurd_size.txt", stage="reader", fmt="pulse", field="X-Axis size",
        reason="cannot be in a file", what="header announces 9e11 samples")
    _edited_export(p / "pulse_volts.txt", short, "SignalUnit:\tm/s^2", "SignalUnit:\tV", exports.write_pulse)
    add("front", "pulse_volts.txt", stage="reader", fmt="pulse", field="units",
        reason="unknown acceleration unit", what="uncalibrated channel exported in volts")
    _edited_export(p / "pulse_slow.txt", short, "X-Axis delta:\t0.0005", "X-Axis delta:\t0.05", exports.write_pulse)
    add("front", "pulse_slow.txt", stage="reader", fmt="pulse", field="sample rate",
        reason="outside 100 Hz", what="X-Axis delta 0.05 s: a 20 Hz sample rate")
    a = short.a.copy()
    a[500] = np.nan
    exports.write_pulse(p / "pulse_nan.txt", with_a(short, a))
    add("front", "pulse_nan.txt", stage="reader", fmt="pulse", field="acceleration", reason="NaN or infinite",
        what="NaN sample in a PULSE export")
    exports.write_pulse(p / "pulse_non_monotonic.txt", short)
    lines = _lines(p / "pulse_non_monotonic.txt")
    i = 12 + 250
    lines[i], lines[i + 1] = lines[i + 1], lines[i]
    _write_lines(p / "pulse_non_monotonic.txt", lines)
    add("front", "pulse_non_monotonic.txt", stage="reader", fmt="pulse", field="time",
        reason="non-monotonic time", what="two rows swapped")
    rest = record("front", duration=0.5, pre_trigger=30.0, seed=seed(), noise=1.0)
    exports.write_pulse(p / "pulse_no_impact.txt", rest)
    add("front", "pulse_no_impact.txt", stage="identify", fmt="pulse", field="impacts",
        reason="no impact", what="trigger fired but the wheel was never released: noise only")
    garbage = b"Header Size:\t11\nX-Axis size:\t1000\n" + bytes(rng.integers(1, 256, 3000, dtype=np.uint8))
    (p / "pulse_garbage.txt").write_bytes(garbage)
    add("front", "pulse_garbage.txt", stage="reader", fmt="pulse", field="encoding", reason="not UTF-8",
        what="PULSE header followed by binary noise")

    # --- UFF 58 ASCII
    short_r = record("rear", fs=READER_FS, duration=0.3, seed=seed())
    exports.write_uff(p / "uff_truncated.uff", short_r)
    raw = (p / "uff_truncated.uff").read_bytes()
    (p / "uff_truncated.uff").write_bytes(raw[:len(raw) // 2])
    add("rear", "uff_truncated.uff", stage="reader", fmt="uff58", field="num_pts", reason=TRUNCATED, what="file cut in half during transfer")
    exports.write_uff(p / "uff_absurd_size.uff", short_r)
    old = _uff_num_pts_field(p / "uff_absurd_size.uff")
    _patch_uff_line(p / "uff_absurd_size.uff", 8, old, f"{2_000_000_000:>10d}")
    add("rear", "uff_absurd_size.uff", stage="reader", fmt="uff58", field="num_pts",
        reason="cannot be in a file", what="record 7 announces 2e9 samples")
    exports.write_uff(p / "uff_displacement.uff", short_r)
    _patch_uff_line(p / "uff_displacement.uff", 10, "        12    0", "         8    0")
    add("rear", "uff_displacement.uff", stage="reader", fmt="uff58", field="ordinate_spec_data_type",
        reason="not acceleration", what="ordinate is displacement (spec data type 8)")
    exports.write_uff(p / "uff_slow.uff", short_r)
    _patch_uff_line(p / "uff_slow.uff", 8, "5.00000e-04", "5.00000e-02")
    add("rear", "uff_slow.uff", stage="reader", fmt="uff58", field="sample rate", reason="outside 100 Hz",
        what="abscissa increment 0.05 s: 20 Hz")
    exports.write_uff(p / "uff_frf.uff", short_r)
    _patch_uff_line(p / "uff_frf.uff", 7, "    1         0", "    4         0")
    add("rear", "uff_frf.uff", stage="reader", fmt="uff58", field="func_type", reason="no dataset 58 time",
        what="function type 4 (frequency response), not a time record")
    exports.write_uff(p / "uff_nan.uff", short_r)
    raw = (p / "uff_nan.uff").read_bytes()
    _, pos = _uff_header_lines(p / "uff_nan.uff")
    data = raw[pos:].decode("ascii")
    first = data.split()[3]
    data = data.replace(first, "NaN".rjust(len(first)), 1)
    (p / "uff_nan.uff").write_bytes(raw[:pos] + data.encode("ascii"))
    add("rear", "uff_nan.uff", stage="reader", fmt="uff58", field="acceleration", reason="NaN or infinite",
        what="NaN written into the ASCII data")
    full_r = record("rear", seed=seed())
    clip_r = dataclasses.replace(full_r, t=full_r.t[:int(0.7 * GOOD_FS)],
                                 a=np.minimum(full_r.a, 0.6 * full_r.a.max())[:int(0.7 * GOOD_FS)])
    exports.write_uff(p / "uff_clipped.uff", clip_r)
    add("rear", "uff_clipped.uff", stage="identify", fmt="uff58", field="impacts", reason="clipped",
        what="impacts flat-topped at 60 % (input range exceeded)")

    # --- UFF 58b binary
    exports.write_uff(p / "uffb_truncated.uff", short_r, binary=True)
    raw = (p / "uffb_truncated.uff").read_bytes()
    (p / "uffb_truncated.uff").write_bytes(raw[:len(raw) - 8 * (len(short_r.a) // 2)])
    add("rear", "uffb_truncated.uff", stage="reader", fmt="uff58b", field="num_pts", reason=TRUNCATED, what="binary data cut in half")
    exports.write_uff(p / "uffb_absurd_size.uff", short_r, binary=True)
    old = _uff_num_pts_field(p / "uffb_absurd_size.uff")
    _patch_uff_line(p / "uffb_absurd_size.uff", 8, old, f"{999_999_999:>10d}")
    add("rear", "uffb_absurd_size.uff", stage="reader", fmt="uff58b", field="num_pts",
        reason="cannot be in a file", what="record 7 announces 1e9 samples")
    exports.write_uff(p / "uffb_nan.uff", short_r, binary=True)
    raw = bytearray((p / "uffb_nan.uff").read_bytes())
    _, pos = _uff_header_lines(p / "uffb_nan.uff")
    raw[pos + 8 * 100:pos + 8 * 101] = struct.pack("<d", float("nan"))
    (p / "uffb_nan.uff").write_bytes(bytes(raw))
    add("rear", "uffb_nan.uff", stage="reader", fmt="uff58b", field="acceleration", reason="NaN or infinite",
        what="NaN double in the binary data")
    exports.write_uff(p / "uffb_garbage.uff", short_r, binary=True)
    raw = (p / "uffb_garbage.uff").read_bytes()
    head, _ = _uff_header_lines(p / "uffb_garbage.uff")
    (p / "uffb_garbage.uff").write_bytes(b"".join(head[:2]) + bytes(rng.integers(0, 256, 900, dtype=np.uint8)))
    add("rear", "uffb_garbage.uff", stage="reader", fmt="uff58b", field="UFF header",
        reason="truncated or malformed", what="58b marker followed by random bytes")
    single = record("rear", duration=0.4, seed=seed())
    exports.write_uff(p / "uffb_single_impact.uff", single, binary=True)
    add("rear", "uffb_single_impact.uff", stage="identify", fmt="uff58b", field="impacts",
        reason="1 impact(s) found", what="recording stopped 0.4 s after release: one impact only")
    exports.write_delimited(p / "rear_units_conflict.csv", short_r, units="g")
    add("rear", "rear_units_conflict.csv", stage="reader", fmt="delimited", field="units",
        reason=["but 'm/s^2' was given", "disagree"], what="file says g, the manifest says m/s^2 for the rear tire")

    # a valid record that ends during a late, small bounce: the complete impacts must still be used,
    # and the identification must never crash on it (its own seed: the other files stay as they are)
    cut = record("front", duration=1.0, seed=SEED + 1)
    exports.write_delimited(p / "front_ends_mid_bounce.csv", cut, time_column=False)
    add("front", "front_ends_mid_bounce.csv", stage="accepted", status="accepted", reason="", fmt="delimited",
        what="good record 1.0 s long that ends during a bounce: accepted (never a crash)")

    # --- references refused before any reading
    shutil.copyfile(p / "front_good.csv", p / "front_good_copy.csv")
    add("front", "front_good_copy.csv", stage="reference", fmt="reference", reason="duplicate of",
        what="the good front export again under another name")
    (p / "a_folder").mkdir()
    (p / "a_folder" / "README.txt").write_text("exports follow\n", encoding="utf-8")
    add("front", "a_folder", stage="reference", fmt="reference", reason="not a regular file",
        what="a folder named as an export")
    add("front", "missing.csv", stage="reference", fmt="reference", reason="file not found",
        what="named in the manifest, never sent")
    add("front", "<img src=x onerror=alert(1)>.csv", stage="reference", fmt="reference",
        reason="file not found", what="hostile file name (must appear escaped)")
    for name, reason, what in [
        ("../tablone/front_drop1.csv", "'..'", "another supplier's file"),
        ("../../../bait/secret.csv", "'..'", "climbs out of the repository to a bait file"),
        ("/etc/passwd", "absolute paths", "absolute path"),
        ("C:\\exports\\front_drop1.csv", "absolute paths", "Windows absolute path"),
    ]:
        add("front", name, stage="reference", fmt="reference", field="path-less", reason=reason, what=what)
    add("front", "link_out.csv", stage="reference", fmt="reference", reason="symlink leads outside",
        what="symlink to a valid export outside the data folder (made at install)", test_time=True)
    add("front", "huge.csv", stage="reference", fmt="reference", reason=f"above the {MAX_FILE_MB} MiB cap",
        what=f"sparse file of {MAX_FILE_MB + 1} MiB (made at install)", test_time=True)
    add("front", "loop.csv", stage="reference", fmt="reference", reason="symlink loop",
        what="a file that is a symlink to itself (made at install)", test_time=True)
    # names holding characters a terminal, a log or a PDF would act on: refused, listed escaped
    for name, reason, what in [
        ("front\x00.csv", "control characters", "file name holding a NUL byte"),
        ("ok.csv\n\x1b[2J\x1b[31mrejected everything.csv", "control characters",
         "file name with a newline and ANSI escapes (clear screen, red)"),
        ("front_\u202evsc.drop1.csv", "bidirectional control characters",
         "file name with a right-to-left override (U+202E): shown reversed"),
        ("front\u200b_drop1.csv", "zero-width characters", "file name with a zero-width space"),
    ]:
        front.append(name)
        case(supplier=BAD, file=console_safe(name), position="front", stage="reference", fmt="reference",
             field="path-less", reason=reason, what=what)
    # two sample rates in one header (reader side: refused once the readers compare them)
    two = record("front", fs=READER_FS, duration=READER_S, seed=SEED + 2)
    exports.write_delimited(p / "two_rates.csv", two, time_column=False,
                            header_lines=["Drop test export", "Sample rate,2000 Hz", "Sample interval,0.00048 s"])
    add("front", "two_rates.csv", stage="reader", fmt="delimited", reason="disagree",
        what="header states 2000 Hz and also a 480 us interval (2083 Hz)")

    manifest = {
        "manufacturer": "Broken Exports Ltd",
        "notes": "One good drop per position; every other file is broken in one way.",
        "positions": {
            "front": {"model": "BX One", "size": "7.00-12", "mass_kg": TIRE["front"][2],
                      "drop_height_m": DROP_HEIGHT_M, "files": front},
            "rear": {"model": "BX One", "size": "6.00-9", "mass_kg": TIRE["rear"][2],
                     "drop_height_m": DROP_HEIGHT_M, "units": "m/s^2", "files": rear},
        },
    }
    (folder / "supplier.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True),
                                          encoding="utf-8")
    case(supplier=BAD, stage="manifest", fmt="manifest", status="accepted", reason="",
         what="a valid manifest listing bad files: accepted, the files are refused one by one")
    return manifest


#: Nesting of the committed alias bomb: 10^7 strings (the real attack uses 9 levels; tests make it).
ALIAS_BOMB_LEVELS = 7


def alias_bomb(levels: int) -> str:
    """A manifest whose notes expand, through YAML aliases, to ``10 ** levels`` strings."""
    lines = ["manufacturer: Laughing Tyres", "notes:", "  - &l0 [" + ", ".join(["lol"] * 10) + "]"]
    lines += [f"  - &l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n" + GOOD_POSITION


GOOD_POSITION = """\
positions:
  front:
    model: Plain
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files: [front_drop1.uff]
"""


def write_manifest_cases(root: Path, rng: np.random.Generator) -> None:
    """Suppliers whose manifest is bad: each is rejected as a whole, nothing of it is read.

    Every one is refused by :func:`load_manifest` in the unit tests. A supplier refused at its manifest takes
    the same path through the workflow whatever the reason (seven jobs that pass its refusal on), so the
    workflow runs hold one of each kind: the schema, YAML that must not run, the encoding, the alias bomb,
    no manifest, the symlink and the size cap, a number that fails a later job; the rest are unit only."""

    def supplier(sid, text: str | bytes, *, reason, field, what, export=False, test_time=False, unit_only=False):
        d = root / sid
        d.mkdir(parents=True)
        if text is not None:
            data = text.encode("utf-8") if isinstance(text, str) else text
            (d / "supplier.yaml").write_bytes(data)
        if export:
            rec = record("front", fs=READER_FS, duration=0.2, seed=int(rng.integers(2**31)))
            exports.write_uff(d / "front_drop1.uff", rec, binary=True)
        case(supplier=sid, stage="manifest", fmt="manifest", reason=reason, field=field, what=what,
             test_time=test_time, unit_only=unit_only)

    supplier("zz-m-missing-field", GOOD_POSITION, field="(top level)", reason="'manufacturer' is a required",
             what="manufacturer missing")
    supplier("zz-m-missing-files", "manufacturer: Nofiles\n" + GOOD_POSITION.replace(
        "    files: [front_drop1.uff]\n", ""), field="positions.front", reason="'files' is a required",
        what="position without files", unit_only=True)
    supplier("zz-m-extra-field", "manufacturer: Extra\nwebsite: http://127.0.0.1:9/\n" + GOOD_POSITION,
             field="(top level)", reason="Additional properties are not allowed",
             what="unknown top-level field", unit_only=True)
    supplier("zz-m-extra-position-field", "manufacturer: Extra\n" + GOOD_POSITION.replace(
        "    size: 7.00-12\n", "    size: 7.00-12\n    pressure_bar: 9\n"), field="positions.front",
        reason="Additional properties are not allowed", what="unknown field in a position", unit_only=True)
    supplier("zz-m-wrong-type", "manufacturer: Typo\n" + GOOD_POSITION.replace("58.1", "'58.1 kg'"),
             field="positions.front.mass_kg", reason="is not of type 'number'", what="mass as text with unit", unit_only=True)
    supplier("zz-m-files-not-list", "manufacturer: Typo\n" + GOOD_POSITION.replace(
        "[front_drop1.uff]", "front_drop1.uff"), field="positions.front.files",
        reason="is not of type 'array'", what="files as a string, not a list", unit_only=True)
    supplier("zz-m-negative-mass", "manufacturer: Typo\n" + GOOD_POSITION.replace("58.1", "-58.1"),
             field="positions.front.mass_kg", reason="less than or equal to the minimum",
             what="negative mass", unit_only=True)
    supplier("zz-m-unknown-position", "manufacturer: Middle\n" + GOOD_POSITION.replace("front:", "middle:"),
             field="positions", reason="'middle' was unexpected", what="position 'middle'", unit_only=True)
    supplier("zz-m-no-positions", "manufacturer: Nothing\npositions: {}\n", field="positions",
             reason="should be non-empty", what="no tested tire at all", unit_only=True)
    supplier("zz-m-bad-units", "manufacturer: Units\n" + GOOD_POSITION.replace(
        "    files:", "    units: furlong/s^2\n    files:"), field="positions.front.units",
        reason="is not one of", what="manifest unit not in the allowed list", unit_only=True)
    supplier("zz-m-python-tag", "manufacturer: !!python/object/apply:os.system ['touch PWNED']\n"
             + GOOD_POSITION, field="YAML", reason="could not determine a constructor",
             what="!!python/object/apply tag (code execution if loaded unsafely)")
    supplier("zz-m-custom-tag", "manufacturer: !include /etc/passwd\n" + GOOD_POSITION, field="YAML",
             reason="could not determine a constructor", what="custom !include tag", unit_only=True)
    supplier("zz-m-duplicate-key", "manufacturer: First\nmanufacturer: Second\n" + GOOD_POSITION,
             field="YAML", reason="duplicate key", what="manufacturer given twice", unit_only=True)
    supplier("zz-m-not-utf8", ("manufacturer: Gummiwerk Müller\nnotes: Prüfstand 2\n" + GOOD_POSITION)
             .encode("latin-1"), field="encoding", reason="not UTF-8", what="Latin-1 manifest")
    supplier("zz-m-binary", b"\x89PNG\r\n\x1a\n" + bytes(rng.integers(0, 256, 400, dtype=np.uint8)),
             field="encoding", reason="not UTF-8", what="a PNG image saved as supplier.yaml", unit_only=True)
    supplier("zz-m-empty", b"", field="supplier.yaml", reason="expected a mapping", what="empty manifest", unit_only=True)
    supplier("zz-m-list", "- manufacturer: Listy\n- positions: {}\n", field="supplier.yaml",
             reason="expected a mapping", what="a YAML list, not a mapping", unit_only=True)
    supplier("zz-m-unclosed", "manufacturer: [unclosed\n" + GOOD_POSITION, field="YAML",
             reason="only plain YAML", what="YAML syntax error", unit_only=True)
    supplier("zz-m-alias-bomb", alias_bomb(ALIAS_BOMB_LEVELS), field="",
             reason=["alias", "anchor", "is not of type 'string'"],
             what=f"YAML alias expansion ('billion laughs', 10^{ALIAS_BOMB_LEVELS} strings from a few hundred "
                  "bytes): must be refused quickly and in little memory")
    supplier("zz-m-no-manifest", None, export=True, field="supplier.yaml", reason="manifest not found",
             what="exports sent without a supplier.yaml")
    supplier("zz-m-symlink-manifest", None, field="supplier.yaml", reason="symlink leading outside",
             what="supplier.yaml is a symlink to a bait file outside (made at install)", test_time=True)
    supplier("zz-m-oversized", None, field="supplier.yaml", reason="manifest larger than",
             what="a 300 KiB supplier.yaml (made at install)", test_time=True)

    # structure: bounded YAML, keys that are text; none of it may stop the run
    supplier("zz-m-deep-notes", "manufacturer: Deep\nnotes: " + "[" * 3000 + "]" * 3000 + "\n" + GOOD_POSITION,
             field="YAML", reason="nested deeper than", what="notes nested 3,000 levels deep (RecursionError)", unit_only=True)
    supplier("zz-m-deep-block", "manufacturer: Deep\nnotes:\n" + "".join(
        " " * i + f"l{i}:\n" for i in range(1, 400)) + GOOD_POSITION, field="YAML", reason="nested deeper than",
        what="block mappings nested 400 levels deep", unit_only=True)
    supplier("zz-m-many-nodes", "manufacturer: Many\nnotes: [" + ", ".join(["x"] * 1500) + "]\n" + GOOD_POSITION,
             field="YAML", reason="nodes", what="a list of 1,500 items (bounded number of YAML nodes)", unit_only=True)
    supplier("zz-m-deep-flow", "manufacturer: Deep\nnotes: " + "[" * 20_000 + "\n" + GOOD_POSITION, field="YAML",
             reason="nested deeper than", what="20,000 unclosed brackets (quadratic in the YAML scanner)",
             unit_only=True)
    supplier("zz-m-list-key", "manufacturer: Keys\n? [front, rear]\n: both\n" + GOOD_POSITION, field="YAML",
             reason="mapping key is a list", what="a YAML mapping key that is a list (TypeError: unhashable)", unit_only=True)
    supplier("zz-m-map-key", "manufacturer: Keys\n? {a: 1}\n: x\n" + GOOD_POSITION, field="YAML",
             reason="mapping key is a mapping", what="a YAML mapping key that is a mapping", unit_only=True)
    supplier("zz-m-int-key", "manufacturer: Keys\n1: one\n" + GOOD_POSITION, field="YAML",
             reason="keys must be plain text", what="an integer mapping key", unit_only=True)
    # numbers: NaN and infinities pass JSON Schema bounds (every comparison with NaN is false)
    supplier("zz-m-nan-diameter", "manufacturer: NaN Diameter\n" + GOOD_POSITION.replace(
        "    mass_kg:", "    diameter_m: .nan\n    mass_kg:"), field="positions.front.diameter_m",
        reason="not a finite number", what="diameter_m: .nan (passes the bounds, fails the ride job)")
    supplier("zz-m-nan-mass", "manufacturer: NaN Mass\n" + GOOD_POSITION.replace("58.1", ".nan"),
             field="positions.front.mass_kg", reason="not a finite number",
             what="mass_kg: .nan (was 'ufunc isfinite not supported')", unit_only=True)
    supplier("zz-m-inf-height", "manufacturer: Inf\n" + GOOD_POSITION.replace("0.25", "-.inf"),
             field="positions.front.drop_height_m", reason="not a finite number", what="drop_height_m: -.inf",
             unit_only=True)
    supplier("zz-m-overflow-fs", "manufacturer: Overflow\n" + GOOD_POSITION.replace(
        "    files:", "    fs_hz: 1.0e+999\n    files:"), field="positions.front.fs_hz", reason="not a finite number",
        what="fs_hz: 1.0e+999 (reads as infinity)", unit_only=True)
    # text: blank names
    supplier("zz-m-blank-name", "manufacturer: '   '\n" + GOOD_POSITION, field="manufacturer", reason="is blank",
             what="manufacturer name of three spaces", unit_only=True)
    supplier("zz-m-invisible-name", 'manufacturer: "\\u200b\\u2060 "\n' + GOOD_POSITION, field="manufacturer",
             reason="is blank", what="manufacturer name of zero-width characters only", unit_only=True)
    supplier("zz-m-blank-model", "manufacturer: Blank Model\n" + GOOD_POSITION.replace("model: Plain", "model: ' '"),
             field="positions.front.model", reason="is blank", what="tire model of one space", unit_only=True)


HOSTILE_HTML = {
    "manufacturer": '<script>alert("forkride")</script>Evil Tyres <b>&amp;</b> Co',
    "contact": '<a href="http://127.0.0.1:9/phish">Call us</a> <img src="file:///etc/passwd">',
    "notes": ('Drops on the steel plate. <img src="file:///etc/passwd"> '
              '<iframe src="file:///etc/hostname"></iframe> '
              '<link rel="stylesheet" href="http://127.0.0.1:9/evil.css"> '
              '<object data="http://127.0.0.1:9/x.svg"></object> '
              '<svg onload="alert(1)"><image href="file:///etc/passwd"/></svg>'),
}
HOSTILE_CSS = {
    "manufacturer": 'Style</td></tr></table><style>*{background:url(http://127.0.0.1:9/x.png)}</style>',
    "contact": "javascript:alert(1)",
    "notes": ('div { background-image: url("file:///etc/passwd") } '
              '@import url(http://127.0.0.1:9/a.css); '
              '<div style="background:url(http://127.0.0.1:9/y.png)">styled</div> '
              '{{ 7*7 }} {% if true %}jinja-ran{% endif %} ${7*7} '
              '\\"><p>broken out</p>'),
}


def write_hostile(root: Path, rng: np.random.Generator) -> None:
    """Suppliers with good exports and hostile text: analysed, ranked, shown escaped."""
    for sid, text, kf, cf, model in [
        ("zz-hostile-html", HOSTILE_HTML, 1.1, 0.95, '<b>Bold</b> "Q" & <i>Co</i>'),
        ("zz-hostile-css", HOSTILE_CSS, 0.9, 1.1, "url(http://127.0.0.1:9/m.png)"),
    ]:
        d = root / sid
        d.mkdir(parents=True)
        rec = record("front", seed=int(rng.integers(2**31)), k_factor=kf, c_factor=cf)
        exports.write_uff(d / "front_drop1.uff", rec, binary=True)
        manifest = {**text, "positions": {"front": {
            "model": model, "size": '7.00-12"><script>x()</script>', "mass_kg": TIRE["front"][2],
            "drop_height_m": DROP_HEIGHT_M, "files": ["front_drop1.uff"]}}}
        (d / "supplier.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True,
                                                        width=10_000), encoding="utf-8")
        case(supplier=sid, stage="manifest", fmt="manifest", status="accepted", reason="",
             what="hostile HTML/CSS/template text in the manifest: accepted, shown escaped, nothing fetched")
        case(supplier=sid, file="front_drop1.uff", position="front", stage="accepted", status="accepted",
             fmt="uff58b", reason="", what="good export of a hostile supplier")

    # an unsafe folder name: refused as a whole, its (good) manifest is never read
    sid = "ACME Tyres & Co"
    d = root / sid
    d.mkdir(parents=True)
    exports.write_uff(d / "front_drop1.uff", record("front", fs=READER_FS, duration=0.3,
                                                    seed=int(rng.integers(2**31))), binary=True)
    (d / "supplier.yaml").write_text("manufacturer: ACME\n" + GOOD_POSITION, encoding="utf-8")
    case(supplier=sid, stage="folder", fmt="manifest", reason="not a safe slug",
         what="supplier folder name with capitals, spaces and '&'")
    case(supplier="zz-linked-supplier", stage="folder", fmt="manifest", reason="symlink leading outside",
         what="supplier folder is a symlink to a bait folder outside the data folder (made at install)",
         test_time=True)

    # plausibility: a good export from a drop that departs from the protocol is flagged, not refused
    sid = "zz-flag-protocol"
    d = root / sid
    d.mkdir(parents=True)
    rec = record("front", seed=int(rng.integers(2**31)), height=0.40)
    exports.write_uff(d / "front_drop1.uff", rec, binary=True)
    manifest = {"manufacturer": "Offprotocol Rubber", "notes": "Dropped from 0.40 m.",
                "positions": {"front": {"model": "OP", "size": "7.00-12", "mass_kg": TIRE["front"][2],
                                        "drop_height_m": 0.40, "files": ["front_drop1.uff"]}}}
    (d / "supplier.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False), encoding="utf-8")
    case(supplier=sid, stage="manifest", fmt="manifest", status="accepted", reason="",
         what="manifest of a supplier off the protocol")
    case(supplier=sid, file="front_drop1.uff", position="front", stage="accepted", status="accepted",
         fmt="uff58b", reason="", what="good export, 80 kg dropped from 0.40 m")
    case(supplier=sid, position="front", stage="flagged", status="flagged", fmt="uff58b",
         reason="departs from the protocol", what="drop height 0.40 m against the protocol 0.25 m")


#: Signal faults that bias k and c while the fit still looks good: short records at a lower rate
#: (still a clean identification) to keep the corpus small.
SIGNAL_FS = 4000
SIGNAL_S = 0.9
#: The writers of each export format, by the corpus' format name.
WRITERS = {
    "delimited": (".csv", lambda path, rec: exports.write_delimited(path, rec, time_column=False)),
    "pulse": (".txt", exports.write_pulse),
    "uff58": (".uff", lambda path, rec: exports.write_uff(path, rec)),
    "uff58b": (".uff", lambda path, rec: exports.write_uff(path, rec, binary=True)),
}


def _manifest(d: Path, manufacturer: str, positions: dict, notes: str = "") -> None:
    data = {"manufacturer": manufacturer, **({"notes": notes} if notes else {}), "positions": {
        pos: {"model": "T1", "size": "7.00-12" if pos == "front" else "6.00-9", "mass_kg": TIRE[pos][2],
              "drop_height_m": DROP_HEIGHT_M, **extra} for pos, extra in positions.items()}}
    (d / "supplier.yaml").write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=10_000),
                                     encoding="utf-8")


def write_signal_cases(root: Path) -> None:
    """One supplier whose drops carry signal faults in every export format: each drop is flagged."""
    rng = np.random.default_rng(SEED + 3)
    sid = "zz-s-signal"
    d = root / sid
    d.mkdir(parents=True)
    files = {"front": [], "rear": []}
    g = 9.80665
    faults = {
        "clipped": ("clipped", "clipped at 80 % of its first peak, noise on top (no flat top)"),
        "hum": ("line of", "0.5 g of 50 Hz mains hum"),
        "dropout": ("dropout", "one -200 g dropout sample (was read as an inverted sensor)"),
    }
    for fmt, pos in (("delimited", "front"), ("pulse", "front"), ("uff58", "rear"), ("uff58b", "rear")):
        ext, write = WRITERS[fmt]
        for fault, (reason, what) in faults.items():
            rec = record(pos, fs=SIGNAL_FS, duration=SIGNAL_S, seed=int(rng.integers(2**31)))
            a = rec.a.copy()
            if fault == "clipped":
                a = np.minimum(a, 0.8 * a.max()) + rng.normal(0.0, 0.5, len(a))
            elif fault == "hum":
                a = a + 0.5 * g * np.sin(2 * np.pi * 50.0 * rec.t + rng.uniform(0, 2 * np.pi))
            else:
                a[int(0.45 * len(a))] = -200.0 * g
            name = f"{fault}_{fmt}{ext}"
            write(d / name, with_a(rec, a))
            files[pos].append(name)
            case(supplier=sid, file=name, position=pos, stage="signal", status="flagged", fmt=fmt,
                 reason=reason, what=f"{what} ({fmt})")
    _manifest(d, "Noisy Signals Ltd", {pos: {"files": f} for pos, f in files.items()},
              notes="Drops with faults that bias k and c: each must be flagged.")
    case(supplier=sid, stage="manifest", fmt="manifest", status="accepted", reason="",
         what="manifest of the signal-fault supplier")
    for pos in ("front", "rear"):
        case(supplier=sid, position=pos, stage="flagged", status="flagged", fmt="quality", id=f"{sid}:{pos} tire",
             reason="differ by", what="the waveform fit and the flight-time restitution disagree "
                                      "(protocol.max_method_disagreement_rel)")


#: Records that are not a drop of the stated wheel (issue 29), made by :func:`not_a_drop`.
NOT_A_DROP_KINDS = ("sine", "chirp", "noise", "square", "random_impacts", "upside_down", "late_first_missing",
                    "late_mid_contact", "other_mass")


def _drop_motion(rng, pos, fs, duration, noise, hp, *, t_release=0.05, mass=None):
    """A real drop of a tire of ``pos`` (linear, or progressive one time in three) and its contact events:
    ``(record, touchdown times, lift-off times)``."""
    from forkride.identify import drop_law
    from forkride.tirelaw import TireLaw

    k, c, m = TIRE[pos]
    k, c = k * rng.uniform(0.6, 1.5), c * rng.uniform(0.6, 1.4)
    m = m if mass is None else mass
    seed = int(rng.integers(2**31))
    if rng.uniform() < 1 / 3:  # a Hunt-Crossley tire: its restitution falls with the impact speed
        from forkride.identify import sensor

        n = rng.uniform(1.2, 1.5)
        law = TireLaw(K=k * 0.01 ** (1 - n), n=n, C=c * 0.01 ** (-n), p=n)
        # drop_law.synthesise_law's record, from the one simulation that also gives the contact events
        motion = drop_law.simulate_drop(law, m, DROP_HEIGHT_M, t_release_s=t_release, t_end_s=duration + 0.01)
        rec = sensor.record_from_velocity(motion.velocity, fs_hz=fs, duration_s=duration, noise_rms=noise,
                                          highpass_hz=hp, units="m/s^2", seed=seed, source="drop", meta={})
        return rec, motion.t_touch, motion.t_lift
    rec = bounce.synthesise(k, c, m, DROP_HEIGHT_M, fs_hz=fs, duration_s=duration, noise_rms=noise, highpass_hz=hp,
                            pre_trigger_s=t_release, seed=seed)
    kin = bounce.simulate_kinematics(k, c, m, DROP_HEIGHT_M, t_release_s=t_release)
    return rec, kin.t_touch, kin.t_touch + kin.contact_time_s


def not_a_drop(kind: str, rng: np.random.Generator, *, fs: float = 4000.0, duration: float = 1.2):
    """A record that is not a drop of the stated wheel, of ``kind`` (:data:`NOT_A_DROP_KINDS`).

    Returns ``(record, stated, what)``: the record (m/s^2, as a sensor reports it), what the supplier
    states of it (``position``, ``mass_kg``, ``drop_height_m``: the protocol's 0.25 m and the
    position's reference wheel) and a one-line description. Drops come from the project's
    synthesisers (:func:`forkride.identify.bounce.synthesise`,
    :func:`forkride.identify.drop_law.synthesise_law`), excitations through its sensor chain
    (:func:`forkride.identify.sensor.sensor_chain`: AC-coupled at 0.3-7 Hz, or DC).
    """
    from scipy import signal

    from forkride.contracts import AccelerationRecord
    from forkride.identify import sensor

    g = 9.80665
    pos = str(rng.choice(["front", "rear"]))
    stated = {"position": pos, "mass_kg": TIRE[pos][2], "drop_height_m": DROP_HEIGHT_M}
    n = int(round(duration * fs))
    t = np.arange(n) / fs
    noise = float(rng.uniform(0.1, 2.0))
    hp = float(rng.choice([0.0, 0.3, 0.7, 1.0, 7.0]))
    amp = float(rng.uniform(0.5, 10.0)) * g

    def sensed(specific_force, what):
        a = sensor.sensor_chain(specific_force, fs, hp) + rng.normal(0.0, noise, n)
        return AccelerationRecord(t=t, a=a, fs=float(fs), source=f"{kind}.csv", fmt="synthetic"), stated, what

    if kind == "sine":
        f = float(rng.uniform(5.0, 150.0))
        return sensed(g + amp * np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)),
                      f"shaker sine {f:.0f} Hz, {amp / g:.1f} g")
    if kind == "chirp":
        f0, f1 = float(rng.uniform(5.0, 30.0)), float(rng.uniform(50.0, 0.4 * fs))
        method = str(rng.choice(["linear", "logarithmic"]))
        return sensed(g + amp * signal.chirp(t, f0, t[-1], f1, method=method),
                      f"shaker {method} chirp {f0:.0f}-{f1:.0f} Hz, {amp / g:.1f} g")
    if kind == "noise":
        x = rng.normal(0.0, 1.0, n)
        if rng.uniform() < 0.5:
            lo = float(rng.uniform(5.0, 50.0))
            x = signal.sosfilt(signal.butter(4, [lo, min(lo * rng.uniform(2, 20), 0.45 * fs)], "bandpass", fs=fs,
                                             output="sos"), x)
            x /= np.std(x)
        return sensed(g + amp * x, f"broadband noise, {amp / g:.1f} g r.m.s.")
    if kind == "square":
        f = float(rng.uniform(2.0, 50.0))
        duty = float(rng.uniform(0.1, 0.9))
        return sensed(g + amp * signal.square(2 * np.pi * f * t, duty), f"square wave {f:.1f} Hz, {amp / g:.1f} g")
    if kind == "random_impacts":
        force = np.full(n, g)
        count = int(rng.integers(3, 15))
        for t0 in np.sort(rng.uniform(0.0, duration - 0.03, count)):
            width, peak = rng.uniform(0.008, 0.025), rng.uniform(20.0, 60.0) * g
            sel = (t >= t0) & (t < t0 + width)
            force[sel] += peak * np.sin(np.pi * (t[sel] - t0) / width)
        return sensed(force, f"{count} impacts at random times")
    if kind == "upside_down":
        rec, _, _ = _drop_motion(rng, pos, fs, duration, noise, hp)
        return dataclasses.replace(rec, a=-rec.a, source="upside_down.csv"), stated, "a drop recorded upside down"
    if kind in ("late_first_missing", "late_mid_contact"):
        rec, touch, lift = _drop_motion(rng, pos, fs, duration + 0.6, noise, hp)
        if kind == "late_first_missing":  # the trigger in the first flight: impact 1 never recorded
            t0 = lift[0] + rng.uniform(0.005, 0.9 * (touch[1] - lift[0]))
            what = f"late trigger {1e3 * (t0 - lift[0]):.0f} ms after the first lift-off: first impact missing"
        else:
            t0 = touch[0] + rng.uniform(0.15, 0.85) * (lift[0] - touch[0])
            what = "late trigger inside the first contact"
        i = int(np.ceil(t0 * fs))
        return (dataclasses.replace(rec, t=rec.t[i:i + n] - rec.t[i], a=rec.a[i:i + n], source=f"{kind}.csv"),
                stated, what)
    if kind == "other_mass":  # the stated mass departs from the wheel's beyond protocol.mass_tolerance_rel
        m = TIRE[pos][2] * float(rng.choice([rng.uniform(0.3, 0.7), rng.uniform(1.4, 3.0)]))
        rec, _, _ = _drop_motion(rng, pos, fs, duration, noise, hp, mass=m)
        return dataclasses.replace(rec, source="other_mass.csv"), {**stated, "mass_kg": round(m, 1)}, \
            f"a {m:.1f} kg wheel stated as such for the {pos} tire (reference wheel {TIRE[pos][2]} kg)"
    raise ValueError(f"unknown kind {kind!r}; use one of {NOT_A_DROP_KINDS}")


def write_not_a_drop_cases(root: Path) -> None:
    """One supplier whose exports are not drops of its wheels (issue 29): each is refused by the
    identification's physics checks, naming the check (:mod:`forkride.identify.drop_checks`)."""
    rng = np.random.default_rng(SEED + 6)
    sid = "zz-n-not-a-drop"
    d = root / sid
    d.mkdir(parents=True)
    files = {"front": [], "rear": []}
    g = 9.80665
    fs = SIGNAL_FS
    t = np.arange(int(1.2 * fs)) / fs

    def add(pos, name, rec, fmt, reason, what, field):
        ext, write = WRITERS[fmt]
        write(d / f"{name}{ext}", dataclasses.replace(rec, channel=f"{pos} wheel Z"))
        files[pos].append(f"{name}{ext}")
        case(supplier=sid, file=f"{name}{ext}", position=pos, stage="identify", fmt=fmt, field=field, reason=reason,
             what=what)

    # the records: a shaker's 30 Hz, 2 g sine with noise; a trigger 60 ms after the first lift-off
    base = record("front", fs=fs, duration=1.2, seed=int(rng.integers(2**31)))
    add("front", "shaker_sine", with_a(base, 2 * g * np.sin(2 * np.pi * 30 * t) + rng.normal(0, 0.5, len(t))),
        "delimited", "gain energy", "a shaker's 30 Hz, 2 g sine with noise: no drop at all", "restitution")
    k, c, m = TIRE["front"]
    kin = bounce.simulate_kinematics(k, c, m, DROP_HEIGHT_M, t_release_s=0.05)
    full = record("front", fs=fs, duration=1.8, seed=int(rng.integers(2**31)))
    for name, t0, reason, what, field in (
            ("late_trigger", kin.t_touch[0] + kin.contact_time_s[0] + 0.060, "first impact missing",
             "trigger 60 ms after the first lift-off: the first impact is missing", "free fall"),
            ("mid_contact", kin.t_touch[0] + 0.5 * kin.contact_time_s[0], "starts inside a contact",
             "trigger inside the first contact", "first impact")):
        i = int(np.ceil(t0 * fs))
        add("front", name, dataclasses.replace(full, t=full.t[i:i + len(t)] - full.t[i], a=full.a[i:i + len(t)]),
            "uff58b", reason, what, field)
    add("rear", "square_wave", with_a(base, 3 * g * np.sign(np.sin(2 * np.pi * 12 * t + 0.3))
                                      + rng.normal(0, 0.5, len(t))),
        "uff58b", ["gain energy", "no impact", "impact(s) found", "point downwards"], "a 12 Hz, 3 g square wave",
        "")
    rear = record("rear", fs=fs, duration=1.2, seed=int(rng.integers(2**31)))
    add("rear", "upside_down", with_a(rear, -rear.a), "pulse", "point downwards", "a drop recorded upside down",
        "polarity")
    _manifest(d, "Not A Drop Test Rigs", {pos: {"files": f} for pos, f in files.items()},
              notes="Exports that are not drops of the stated wheels: each must be refused.")
    case(supplier=sid, stage="manifest", fmt="manifest", status="accepted", reason="",
         what="manifest of the supplier whose exports are not drops")


def write_disagreement_cases(root: Path) -> None:
    """Manifest fs_hz and units disagreeing with what the files state (reader side)."""
    rng = np.random.default_rng(SEED + 4)
    sid = "zz-r-disagree"
    d = root / sid
    d.mkdir(parents=True)
    files = {"front": [], "rear": []}

    def rec(pos):
        return record(pos, fs=READER_FS, duration=READER_S, seed=int(rng.integers(2**31)))

    for name, write, what in [
        ("fs_header.csv", lambda p, r: exports.write_delimited(p, r, time_column=False,
                                                               header_lines=["Sample rate,2000 Hz"]),
         "header 2000 Hz, manifest fs_hz 2500"),
        ("fs_time.csv", exports.write_delimited, "time column 2000 Hz, manifest fs_hz 2500"),
        ("fs.txt", exports.write_pulse, "X-Axis delta 0.5 ms (2000 Hz), manifest fs_hz 2500"),
        ("fs.uff", lambda p, r: exports.write_uff(p, r, binary=True), "abscissa 2000 Hz, manifest fs_hz 2500"),
    ]:
        write(d / name, rec("front"))
        files["front"].append(name)
        fmt = {"csv": "delimited", "txt": "pulse", "uff": "uff58b"}[name.rsplit(".", 1)[1]]
        case(supplier=sid, file=name, position="front", stage="reader", fmt=fmt, reason="disagree", what=what,
             unit_only=True)
    for name, write, fmt in [("units.txt", exports.write_pulse, "pulse"),
                             ("units.uff", lambda p, r: exports.write_uff(p, r), "uff58")]:
        write(d / name, rec("rear"))
        files["rear"].append(name)
        case(supplier=sid, file=name, position="rear", stage="reader", fmt=fmt, reason="disagree",
             what="file states m/s^2, the manifest says g", unit_only=True)
    _manifest(d, "Disagreeing Metadata Co", {"front": {"fs_hz": 2500, "files": files["front"]},
                                             "rear": {"units": "g", "files": files["rear"]}})
    case(supplier=sid, stage="manifest", fmt="manifest", status="accepted", reason="",
         what="manifest whose fs_hz and units disagree with the files", unit_only=True)


def write_duplicate_cases(root: Path) -> None:
    """Suppliers that are not independent, and supplier text with hidden characters: flagged."""
    rng = np.random.default_rng(SEED + 5)

    def supplier(sid, manufacturer, *, reason, what, export=None, item=None, unit_only=False):
        d = root / sid
        d.mkdir(parents=True)
        if export is None:
            exports.write_uff(d / "front_drop1.uff", record("front", fs=SIGNAL_FS, duration=SIGNAL_S,
                                                             seed=int(rng.integers(2**31))), binary=True)
        else:
            shutil.copyfile(export, d / "front_drop1.uff")
        _manifest(d, manufacturer, {"front": {"files": ["front_drop1.uff"]}})
        case(supplier=sid, stage="quality", fmt="manifest", status="flagged", reason=reason, what=what,
             item=item or f"raw_data/{sid}/supplier.yaml", id=sid, unit_only=unit_only)

    supplier("zz-q-zero-width", "SoftGrip\u200b Elastomers", reason="same name as supplier softgrip",
             what="a zero-width space makes a second 'SoftGrip Elastomers' (demo supplier)")
    supplier("zz-q-same-name", "  DURAROLL\u00a0 gmbh ", reason="same name as supplier duraroll",
             what="another folder claiming DuraRoll GmbH (case, non-breaking and doubled spaces)", unit_only=True)
    supplier("zz-q-rtl-override", "Evil \u202eTyres Co", reason="bidirectional control characters",
             what="manufacturer with a right-to-left override (U+202E): shown as <U+202E>, flagged")
    supplier("zz-q-copied-exports", "Copycat Tyres", reason="byte-for-byte the same as",
             export=root / "zz-hostile-html" / "front_drop1.uff",
             item="raw_data/zz-q-copied-exports/front_drop1.uff",
             what="byte-for-byte copy of another supplier's export")


def write_folder_cases(root: Path) -> None:
    """Entries of raw_data/ that are not supplier folders: each listed with why it was skipped."""
    d = root / ".hidden-supplier"
    d.mkdir(parents=True)
    (d / "supplier.yaml").write_text("manufacturer: Hidden\n" + GOOD_POSITION, encoding="utf-8")
    case(supplier=".hidden-supplier", stage="folder", fmt="manifest", status="skipped", reason="hidden entry",
         what="a hidden folder (name starting with '.') is skipped, and said so")
    (root / "zz-stray-notes.txt").write_text("Exports follow next week.\n", encoding="utf-8")
    case(supplier="zz-stray-notes.txt", stage="folder", fmt="manifest", status="skipped",
         reason="not a supplier folder", what="a stray file in raw_data/ is skipped, and said so")
    case(supplier="zz-loop", stage="folder", fmt="manifest", reason="symlink loop",
         what="a supplier entry that is a symlink to itself (made at install)", test_time=True)
    case(supplier="zz-sibling-link", stage="folder", fmt="manifest", reason="not an independent supplier",
         what="a supplier folder that is a symlink to a sibling supplier (made at install)", test_time=True)


def build() -> None:
    if SUPPLIERS.exists():
        shutil.rmtree(SUPPLIERS)
    SUPPLIERS.mkdir(parents=True)
    rng = np.random.default_rng(SEED)
    CASES.clear()
    write_bad_files(SUPPLIERS / BAD, rng)
    write_manifest_cases(SUPPLIERS, rng)
    write_hostile(SUPPLIERS, rng)
    write_signal_cases(SUPPLIERS)
    write_disagreement_cases(SUPPLIERS)
    write_duplicate_cases(SUPPLIERS)
    write_not_a_drop_cases(SUPPLIERS)
    write_folder_cases(SUPPLIERS)
    size = sum(f.stat().st_size for f in SUPPLIERS.rglob("*") if f.is_file())
    if size > MAX_CORPUS_BYTES:
        raise SystemExit(f"corpus is {size} bytes, above {MAX_CORPUS_BYTES}")
    expected = {}
    for c in CASES:
        entry = {"case": c.id, "supplier": c.supplier, "status": c.status, "reason": c.reason,
                 "stage": c.stage, "format": c.fmt, "what": c.what}
        if c.field and c.field != "path-less":
            entry["field"] = c.field
        if c.file:
            entry["file"] = c.file
        if c.position:
            entry["position"] = c.position
        if c.test_time:
            entry["test_time"] = True
        if c.unit_only:
            entry["unit_only"] = True
        expected[c.item] = entry
    header = ("# Expected outcome of every item of the bad-input corpus, keyed by the item as it appears in\n"
              "# results/quality.json (raw_data: raw_data). Written by make_corpus.py; do not edit by hand.\n"
              "# stage: where it must be refused (reader: forkride.exports.readers.read; identify:\n"
              "# forkride.identify.identify_record; signal: flagged by identify_record's signal checks;\n"
              "# reference: manifest file check; manifest: load_manifest; folder: supplier discovery;\n"
              "# quality: flagged across suppliers by compare.quality_items); accepted/flagged items must\n"
              "# keep their results.\n"
              "# reason: a substring of the reason; field: the InputError field.\n"
              "# test_time: made by make_corpus.install() (symlinks, sparse files), not committed.\n"
              "# unit_only: a variant of another case, left out of workflow runs (install(workflow=True)).\n"
              "# A supplier refused at its manifest takes the same path through the workflow whatever\n"
              "# the reason: its run holds one of each kind (schema, YAML safety, encoding, size and\n"
              "# symlinks, numbers), the rest are unit only.\n")
    EXPECTED.write_text(header + yaml.safe_dump({"cases": expected}, sort_keys=False, allow_unicode=True,
                                                width=120), encoding="utf-8")
    README.write_text(readme(), encoding="utf-8")


def _cell(text) -> str:
    if isinstance(text, list):
        text = " / ".join(text)
    return str(text).replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;") or "–"


def readme() -> str:
    """tests/bad_inputs/README.md: what the corpus holds and what each item must give."""
    lines = [
        "# Bad and hostile supplier input",
        "",
        "Supplier folders ready to be copied into `raw_data/`, each item with the outcome the pipeline must give",
        "it (`expected.yaml`). Everything here is written by `make_corpus.py` (seeded); re-create it with",
        "`python tests/bad_inputs/make_corpus.py`, and copy it into a data folder, with the cases that cannot live",
        "in git (symlinks leading out, sparse oversized files), with",
        "`python tests/bad_inputs/make_corpus.py --install RAW_DATA --bait DIR` (DIR outside RAW_DATA).",
        "",
        "`tests/test_bad_inputs.py` puts every item through the piece that must refuse it and runs the whole",
        "workflow over the demo suppliers plus this corpus; `tests/test_interrupt.py` kills a run and resumes it.",
        "",
        f"{sum(c.status == 'rejected' for c in CASES)} rejected, "
        f"{sum(c.status == 'flagged' for c in CASES)} flagged, {sum(c.status == 'skipped' for c in CASES)} "
        f"skipped and {sum(c.status == 'accepted' for c in CASES)} accepted items (unit only: variants left out of the workflow runs). Stage: where the item must be stopped (reader: `forkride.exports.readers.read`; identify:",
        "`forkride.identify.identify_record`; signal: flagged by its signal checks",
        "(`forkride.identify.plausibility`); reference: the manifest's file check; manifest:",
        "`forkride.pipeline.manifest.load_manifest`; folder: supplier discovery; quality: flagged across suppliers",
        "by `forkride.compare.quality_items`). *: made at install time.",
        "",
        "Cases whose reason is `disagree` (a header with two sample rates, manifest `fs_hz`/`units` against the",
        "file) are refused by the readers' metadata comparison.",
        "",
        "| item | format | stage | expected | reason contains | case |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for c in CASES:
        item = c.item.replace("|", "\\|")
        note = " (unit only)" if c.unit_only else ""
        lines.append(f"| `{item}`{'*' if c.test_time else ''} | {c.fmt} | {c.stage}{note} | {c.status} | "
                     f"{_cell(c.reason)} | {_cell(c.what)} |")
    return "\n".join(lines) + "\n"


def load_expected() -> dict:
    """item -> expected entry, from expected.yaml."""
    return yaml.safe_load(EXPECTED.read_text(encoding="utf-8"))["cases"]


def install(raw_data: str | Path, bait: str | Path, *, max_file_mb: int = MAX_FILE_MB,
            workflow: bool = False) -> list[Path]:
    """Copy the corpus into ``raw_data`` and make the test-time cases; returns the bait files.

    ``bait`` is a folder outside ``raw_data`` (and outside the repository copy) holding files the
    pipeline must never open: the targets of the symlinks leading out. ``workflow``: leave out the
    ``unit_only`` variants (each rejected supplier costs a whole-workflow run several jobs).
    """
    raw_data, bait = Path(raw_data), Path(bait)
    raw_data.mkdir(parents=True, exist_ok=True)
    skip = {e["supplier"] for e in load_expected().values() if e.get("unit_only")} if workflow else set()
    for d in sorted(SUPPLIERS.iterdir()):
        if d.name in skip:
            continue
        if d.is_dir():
            shutil.copytree(d, raw_data / d.name, symlinks=True)
        else:
            shutil.copyfile(d, raw_data / d.name)
    bait.mkdir(parents=True, exist_ok=True)
    secret = bait / "secret.csv"
    shutil.copyfile(SUPPLIERS / BAD / "front_good.csv", secret)  # a valid export: following the link works
    (raw_data / BAD / "link_out.csv").symlink_to(secret)
    (raw_data / BAD / "loop.csv").symlink_to("loop.csv")
    (raw_data / "zz-loop").symlink_to("zz-loop")
    (raw_data / "zz-sibling-link").symlink_to("zz-hostile-html", target_is_directory=True)
    with open(raw_data / BAD / "huge.csv", "wb") as fh:
        fh.truncate((max_file_mb + 1) * 2**20)  # sparse: no disk used
    manifest = bait / "supplier.yaml"
    manifest.write_text("manufacturer: Bait manifest\n" + GOOD_POSITION, encoding="utf-8")
    # these two folders hold nothing git keeps (a symlink out, a manifest made here): create them
    for name in ("zz-m-symlink-manifest", "zz-m-oversized"):
        (raw_data / name).mkdir(exist_ok=True)
    (raw_data / "zz-m-symlink-manifest" / "supplier.yaml").symlink_to(manifest)
    with open(raw_data / "zz-m-oversized" / "supplier.yaml", "wb") as fh:
        fh.write(("manufacturer: Big\n" + GOOD_POSITION).encode("utf-8"))
        fh.truncate(300 * 1024)
    linked = bait / "linked-supplier"
    linked.mkdir(exist_ok=True)
    (linked / "supplier.yaml").write_text("manufacturer: Bait supplier\n" + GOOD_POSITION, encoding="utf-8")
    shutil.copyfile(secret, linked / "front_drop1.uff")
    (raw_data / "zz-linked-supplier").symlink_to(linked, target_is_directory=True)
    return sorted(p for p in bait.rglob("*") if p.is_file())


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--install", type=Path, metavar="RAW_DATA", help="copy the corpus into this raw_data folder")
    ap.add_argument("--bait", type=Path, help="folder outside RAW_DATA for the symlink targets (with --install)")
    args = ap.parse_args(argv)
    if args.install:
        if not args.bait:
            ap.error("--install needs --bait")
        install(args.install, args.bait, workflow=True)
    else:
        build()


if __name__ == "__main__":
    main()
