"""Bad and hostile supplier input (tests/bad_inputs/): every item is refused with its reason, and
nothing else is lost.

Fast tests put every corpus item through the piece that must refuse it (readers, identification,
manifest loading, supplier discovery, the per-position fit stage and the command line). The slow
tests run the whole workflow over the demo suppliers plus the corpus in a temporary copy, under a
file and network audit of every Python process (tests/audit/sitecustomize.py).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import textwrap
import time
import tracemalloc
from pathlib import Path

import pytest
import yaml

from forkride.exports import readers
from forkride.errors import InputError
from forkride.pipeline.manifest import load_manifest, manifest_record
from forkride.pipeline.suppliers import discover_suppliers

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
CORPUS = TESTS / "bad_inputs"
SCHEMA = REPO / "workflow" / "schemas" / "supplier.schema.yaml"
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))
MAX_BYTES = int(CONFIG["max_file_mb"] * 2**20)


def _load(name: str):
    if f"forkride_tests_{name}" in sys.modules:  # one module, so one shared clean run, per process
        return sys.modules[f"forkride_tests_{name}"]
    spec = importlib.util.spec_from_file_location(f"forkride_tests_{name}", CORPUS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


make_corpus = _load("make_corpus")
corpus_runs = _load("corpus_runs")

EXPECTED = make_corpus.load_expected()
#: The items of the workflow runs (variants of other cases are checked by the unit tests only).
IN_WORKFLOW = {item: e for item, e in EXPECTED.items() if not e.get("unit_only")}
BAD = make_corpus.BAD


def _by_stage(*stages):
    return [pytest.param(item, e, id=e["case"]) for item, e in EXPECTED.items() if e["stage"] in stages]


def reason_ok(reason: str, expected) -> bool:
    alternatives = expected if isinstance(expected, list) else [expected]
    return any(alt in reason for alt in alternatives)


def reason_only(reason: str, item: str) -> str:
    """A quality reason without the leading ``<file>: `` (file names must not match reasons)."""
    for prefix in (item, item.removeprefix("raw_data/")):
        if reason.startswith(prefix + ": "):
            return reason[len(prefix) + 2:]
    return reason


def squash(text: str) -> str:
    """Text without any white space (PDF text extraction wraps long lines anywhere)."""
    return re.sub(r"\s+", "", text)


def assert_one_line_error(exc: InputError, source: str, e: dict) -> None:
    message = str(exc)
    assert "\n" not in message and "\r" not in message, message
    assert exc.source == source and message.startswith(source), (message, source)
    assert reason_ok(exc.reason, e["reason"]), f"{e['case']}: expected {e['reason']!r}, got {message!r}"
    if e.get("field"):
        assert exc.field == e["field"], f"{e['case']}: field {exc.field!r}, expected {e['field']!r} ({message})"


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    """The corpus installed into a raw_data/ folder, with its bait files outside it."""
    root = tmp_path_factory.mktemp("corpus")
    raw = root / "raw_data"
    bait_files = make_corpus.install(raw, root / "bait", max_file_mb=CONFIG["max_file_mb"])
    return raw, root / "bait", bait_files


@pytest.fixture(scope="module")
def bad_manifest(corpus):
    raw, _, _ = corpus
    return load_manifest(raw / BAD, SCHEMA, max_file_bytes=MAX_BYTES)


def _position(bad_manifest, e):
    """The manifest position listing the case's file (most live in the bad-files supplier)."""
    if e["supplier"] == BAD:
        return bad_manifest.positions[e["position"]]
    raw = bad_manifest.path.rsplit("/", 2)[0]
    return load_manifest(Path(raw) / e["supplier"], SCHEMA, max_file_bytes=MAX_BYTES).positions[e["position"]]


# --------------------------------------------------------------------------------------------- #
# the corpus itself


def test_corpus_covers_the_acceptance_list():
    rejected = {item: e for item, e in EXPECTED.items() if e["status"] == "rejected"}
    assert len(rejected) >= 25
    formats = {e["format"] for e in rejected.values()}
    assert {"delimited", "pulse", "uff58", "uff58b", "manifest", "reference"} <= formats
    text = " ".join(f"{e['case']} {e['what']} {e['reason']}" for e in EXPECTED.values()).lower()
    text += " ".join(str(v) for d in (make_corpus.HOSTILE_HTML, make_corpus.HOSTILE_CSS) for v in d.values())
    for kind in ["empty", "truncated", "binary", "utf-8", "nan", "non-monotonic", "unit", "overload",
                 "clipped", "1 impact", "no impact", "sample rate", "required", "additional properties",
                 "not of type", "middle", "duplicate", "<script>", "file:///", "url(", "'..'",
                 "absolute", "symlink", "cap", "announces", "constructor", "slug",
                 # issue 13: contained failures, hidden text, duplicates, signal faults, the run
                 "nested deeper", "nodes", "mapping key is a list", "not a finite number", "nul byte",
                 "symlink loop", "right-to-left", "zero-width", "ansi", "is blank", "same name as",
                 "byte-for-byte", "not an independent supplier", "mains hum", "dropout", "differ by",
                 "disagree", "hidden entry", "stray file"]:
        assert kind in text, kind
    # every signal fault in every export format
    signal = {(e["reason"], e["format"]) for e in EXPECTED.values() if e["stage"] == "signal"}
    for reason in ("clipped", "line of", "dropout"):
        assert {f for r, f in signal if r == reason} == {"delimited", "pulse", "uff58", "uff58b"}, reason
    size = sum(p.stat().st_size for p in make_corpus.SUPPLIERS.rglob("*") if p.is_file())
    assert size <= 3 * 2**20
    for e in EXPECTED.values():
        if e.get("file") and not e.get("test_time") and e["stage"] in ("reader", "identify", "accepted"):
            assert (make_corpus.SUPPLIERS / e["supplier"] / e["file"]).is_file(), e["case"]


def test_corpus_is_reproduced_by_its_script(tmp_path, monkeypatch):
    """The committed files are exactly what the seeded script writes."""
    monkeypatch.setattr(make_corpus, "SUPPLIERS", tmp_path / "suppliers")
    monkeypatch.setattr(make_corpus, "EXPECTED", tmp_path / "expected.yaml")
    monkeypatch.setattr(make_corpus, "README", tmp_path / "README.md")
    make_corpus.build()
    committed = CORPUS / "suppliers"
    new = sorted(p.relative_to(tmp_path / "suppliers") for p in (tmp_path / "suppliers").rglob("*") if p.is_file())
    old = sorted(p.relative_to(committed) for p in committed.rglob("*") if p.is_file())
    assert new == old
    changed = [str(p) for p in new if (tmp_path / "suppliers" / p).read_bytes() != (committed / p).read_bytes()]
    assert changed == []
    assert (tmp_path / "expected.yaml").read_bytes() == (CORPUS / "expected.yaml").read_bytes()
    assert (tmp_path / "README.md").read_bytes() == (CORPUS / "README.md").read_bytes()


# --------------------------------------------------------------------------------------------- #
# exports: readers and identification


@pytest.mark.parametrize("item, e", _by_stage("reader"))
def test_bad_export_refused_by_the_reader(corpus, bad_manifest, item, e):
    raw, _, _ = corpus
    spec = _position(bad_manifest, e)
    path = raw / e["supplier"] / e["file"]
    with pytest.raises(InputError) as err:
        readers.read(path, fs_hz=spec.fs_hz, units=spec.units, max_bytes=MAX_BYTES)
    assert_one_line_error(err.value, str(path), e)


@pytest.mark.parametrize("item, e", _by_stage("identify"))
def test_physically_bad_export_refused_by_identification(corpus, bad_manifest, item, e):
    from forkride import identify

    raw, _, _ = corpus
    spec = _position(bad_manifest, e)
    path = raw / e["supplier"] / e["file"]
    record = readers.read(path, fs_hz=spec.fs_hz, units=spec.units, max_bytes=MAX_BYTES)
    with pytest.raises(InputError) as err:
        identify.identify_record(record, mass_kg=spec.mass_kg, drop_height_m=spec.drop_height_m)
    assert_one_line_error(err.value, str(path), e)


@pytest.mark.parametrize("item, e", _by_stage("accepted"))
def test_good_exports_of_the_corpus_are_identified(corpus, item, e):
    """The good files next to the bad ones give the tire they were synthesised from."""
    from forkride import identify

    raw, _, _ = corpus
    m = load_manifest(raw / e["supplier"], SCHEMA, max_file_bytes=MAX_BYTES)
    spec = m.positions[e["position"]]
    record = readers.read(raw / e["supplier"] / e["file"], fs_hz=spec.fs_hz, units=spec.units,
                          max_bytes=MAX_BYTES)
    result = identify.identify_record(record, mass_kg=spec.mass_kg, drop_height_m=spec.drop_height_m)
    k_true = make_corpus.TIRE[e["position"]][0]
    assert 0.8 * k_true < result["recommended"]["k"] < 1.25 * k_true


@pytest.mark.parametrize("item, e", _by_stage("reference"))
def test_bad_file_reference_refused_alone(bad_manifest, item, e):
    entries = [f for spec in bad_manifest.positions.values() for f in spec.files if f.name == e["file"]]
    assert len(entries) == 1, e["file"]
    f = entries[0]
    assert f.status == "rejected", f
    assert reason_ok(f.reason, e["reason"]), f"{e['case']}: expected {e['reason']!r}, got {f.reason!r}"
    assert "\n" not in f.reason


def test_good_files_of_the_bad_supplier_still_accepted(bad_manifest):
    for pos, name in (("front", "front_good.csv"), ("rear", "rear_good.uff")):
        accepted = [f.name for f in bad_manifest.positions[pos].accepted]
        assert name in accepted
    # nothing bad is passed on to the readers unchecked: only existing regular files inside the folder
    for spec in bad_manifest.positions.values():
        for f in spec.accepted:
            assert not Path(f.path).is_symlink() and Path(f.path).is_file()


@pytest.mark.parametrize("item, e", _by_stage("signal"))
def test_signal_fault_flagged_by_identification(corpus, bad_manifest, item, e):
    """Faults that bias k and c while the fit looks good (soft clipping, hum, dropouts) are flagged."""
    from forkride import identify

    raw, _, _ = corpus
    spec = _position(bad_manifest, e)
    path = raw / e["supplier"] / e["file"]
    record = readers.read(path, fs_hz=spec.fs_hz, units=spec.units, max_bytes=MAX_BYTES)
    result = identify.identify_record(record, mass_kg=spec.mass_kg, drop_height_m=spec.drop_height_m)
    messages = [f["message"] for f in result["signal_flags"]]
    assert any(reason_ok(m, e["reason"]) for m in messages), (e["case"], messages)
    # a dropout is mended, never read as an inverted sensor: the tire is still found
    if "dropout" in e["case"]:
        k_true = make_corpus.TIRE[e["position"]][0]
        assert result["recommended"]["k"] == pytest.approx(k_true, rel=0.05)


@pytest.fixture(scope="module")
def signal_fits(corpus):
    from forkride.pipeline import stages

    raw, _, _ = corpus
    cwd = os.getcwd()
    os.chdir(raw.parent)
    try:
        record = manifest_record(Path("raw_data") / "zz-s-signal", SCHEMA, max_file_bytes=MAX_BYTES)
        fits = {pos: stages.fit_position(record, pos, reference_tires=CONFIG["reference_tires"],
                                         protocol=CONFIG["protocol"], max_file_bytes=MAX_BYTES)[0]
                for pos in ("front", "rear")}
    finally:
        os.chdir(cwd)
    return record, fits


def test_signal_faults_listed_in_quality_with_their_file(signal_fits):
    from forkride import compare

    record, fits = signal_fits
    quality = compare.quality_items({"zz-s-signal": record}, {("zz-s-signal", p): f for p, f in fits.items()}, [])
    problems = []
    for item, e in EXPECTED.items():
        if e["supplier"] != "zz-s-signal" or e["stage"] not in ("signal", "flagged"):
            continue
        got = [q for q in quality["items"] if q["item"] == item and q["status"] == "flagged"]
        if not any(reason_ok(q["reason"], e["reason"]) for q in got):
            problems.append(f"{item}: expected flagged {e['reason']!r}, got {[q['reason'] for q in got]}")
    assert problems == []


def test_strict_fails_on_a_signal_flag(corpus):
    from forkride.pipeline import stages

    raw, _, _ = corpus
    cwd = os.getcwd()
    os.chdir(raw.parent)
    try:
        record = manifest_record(Path("raw_data") / "zz-s-signal", SCHEMA, max_file_bytes=MAX_BYTES)
        with pytest.raises(stages.StrictModeError, match="clipped|line of|dropout|differ by"):
            stages.fit_position(record, "front", reference_tires=CONFIG["reference_tires"],
                                protocol=CONFIG["protocol"], max_file_bytes=MAX_BYTES, strict=True)
    finally:
        os.chdir(cwd)


def test_duplicates_and_hidden_text_flagged_across_suppliers(corpus, tmp_path):
    """Same normalised name as another supplier, exports byte-identical to another's, bidi text."""
    from forkride import compare
    from forkride.pipeline import stages

    raw, _, _ = corpus
    demo = REPO / "raw_data"
    work = tmp_path / "raw_data"
    shutil.copytree(demo, work, symlinks=True)
    quality_cases = {item: e for item, e in EXPECTED.items() if e["stage"] == "quality"}
    names = {e["supplier"] for e in quality_cases.values()} | {"zz-hostile-html"}
    for name in names:
        shutil.copytree(raw / name, work / name)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        ids, refused = discover_suppliers(Path("raw_data"))
        manifests = {s: manifest_record(Path("raw_data") / s, SCHEMA, max_file_bytes=MAX_BYTES) for s in ids}
        fits = {}
        for s in names:  # the fit stage records each export's SHA-256
            fits[(s, "front")] = stages.fit_position(manifests[s], "front", reference_tires=CONFIG["reference_tires"],
                                                     protocol=CONFIG["protocol"], max_file_bytes=MAX_BYTES)[0]
    finally:
        os.chdir(cwd)
    quality = compare.quality_items(manifests, fits, refused)
    problems = []
    for item, e in quality_cases.items():
        got = [q for q in quality["items"] if q["item"] == item and q["status"] == "flagged"]
        if not any(reason_ok(q["reason"], e["reason"]) for q in got):
            problems.append(f"{item}: expected flagged {e['reason']!r}, got {[q['reason'] for q in got]}")
    assert problems == []
    assert quality["duplicate_of"] == {"zz-q-zero-width": "softgrip", "zz-q-same-name": "duraroll",
                                       "zz-q-copied-exports": "zz-hostile-html"}
    # the demo suppliers themselves are not flagged, and hidden characters are shown, not kept
    assert not any(q["status"] == "flagged" and q["supplier"] in ("softgrip", "duraroll") for q in quality["items"])
    assert manifests["zz-q-rtl-override"]["manufacturer"] == "Evil <U+202E>Tyres Co"
    assert "\u202e" not in json.dumps(manifests, ensure_ascii=False)


# --------------------------------------------------------------------------------------------- #
# manifests and supplier folders


@pytest.mark.parametrize("item, e", [p for p in _by_stage("manifest") if p.values[1]["status"] == "rejected"])
def test_bad_manifest_refused(corpus, item, e, tmp_path, monkeypatch):
    raw, _, _ = corpus
    monkeypatch.chdir(tmp_path)  # a !!python tag that ran would leave PWNED here
    folder = raw / e["supplier"]
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(InputError) as err:
            load_manifest(folder, SCHEMA, max_file_bytes=MAX_BYTES)
        seconds = time.perf_counter() - t0
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    source = (folder / "supplier.yaml").as_posix()
    exc = err.value
    assert "\n" not in str(exc)
    assert exc.source in (source, folder.as_posix()) and str(exc).startswith(exc.source)
    assert reason_ok(exc.reason, e["reason"]), f"{e['case']}: expected {e['reason']!r}, got {str(exc)[:300]!r}"
    if e.get("field"):
        assert exc.field == e["field"], str(exc)
    assert len(str(exc)) < 600, "the reason must be one short line"
    # a few hundred bytes of YAML must not cost seconds or hundreds of MB (alias expansion)
    assert seconds < 1.0 and peak < 50e6, f"{e['case']}: {seconds:.2f} s, {peak / 1e6:.0f} MB to refuse"
    assert not (tmp_path / "PWNED").exists()
    record = manifest_record(folder, SCHEMA, max_file_bytes=MAX_BYTES)
    assert record["status"] == "rejected" and record["positions"] == {}


def test_billion_laughs_refused_in_bounded_memory(tmp_path):
    """The real attack (10^9 strings from 600 bytes) in a child limited to 1 GiB and 30 s."""
    folder = tmp_path / "zz-laughs"
    folder.mkdir()
    (folder / "supplier.yaml").write_text(make_corpus.alias_bomb(9), encoding="utf-8")
    code = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, (2**30, 2**30))
        from forkride.errors import InputError
        from forkride.pipeline.manifest import load_manifest
        try:
            load_manifest({str(folder)!r}, {str(SCHEMA)!r})
        except InputError as exc:
            print("REFUSED", str(exc)[:300])
        else:
            print("ACCEPTED")
    """)
    try:
        res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail("a 600-byte manifest with YAML aliases took more than 30 s to refuse")
    assert res.returncode == 0 and res.stdout.startswith("REFUSED"), (res.stdout[:300], res.stderr[-800:])


def test_hostile_text_is_kept_verbatim_for_escaping(corpus):
    """Hostile manifests are valid: the text reaches the report unchanged (and escaped there)."""
    raw, _, _ = corpus
    m = load_manifest(raw / "zz-hostile-html", SCHEMA, max_file_bytes=MAX_BYTES)
    assert m.manufacturer == make_corpus.HOSTILE_HTML["manufacturer"]
    assert m.notes == make_corpus.HOSTILE_HTML["notes"]
    assert [f.status for f in m.positions["front"].files] == ["accepted"]


def test_unsafe_and_escaping_supplier_folders_refused(corpus):
    raw, _, _ = corpus
    ids, refused = discover_suppliers(raw)
    got = {r["item"]: r for r in refused}
    for item, e in EXPECTED.items():
        if e["stage"] != "folder":
            continue
        key = f"{raw.as_posix()}/{e['supplier']}"
        assert key in got, (key, sorted(got))
        assert reason_ok(got[key]["reason"], e["reason"]), got[key]
        assert got[key]["status"] == e["status"], got[key]
        assert e["supplier"] not in ids
    expected_ids = sorted({e["supplier"] for e in EXPECTED.values() if e["stage"] != "folder"})
    assert ids == expected_ids


# --------------------------------------------------------------------------------------------- #
# the fit stage: bad drops quarantined, the good ones still give the tire


@pytest.fixture(scope="module")
def staged_fits(corpus):
    from forkride.pipeline import stages

    raw, _, _ = corpus
    cwd = os.getcwd()
    os.chdir(raw.parent)  # paths as the workflow sees them: raw_data/<supplier>/...
    try:
        record = manifest_record(Path("raw_data") / BAD, SCHEMA, max_file_bytes=MAX_BYTES)
        fits = {pos: stages.fit_position(record, pos, reference_tires=CONFIG["reference_tires"],
                                         protocol=CONFIG["protocol"], max_file_bytes=MAX_BYTES)[0]
                for pos in ("front", "rear")}
    finally:
        os.chdir(cwd)
    return record, fits


def test_fit_stage_quarantines_each_bad_drop(staged_fits):
    from forkride import compare

    record, fits = staged_fits
    for pos, fit in fits.items():
        assert fit["status"] == "fitted", fit["reason"]
        k_true, c_true, _ = make_corpus.TIRE[pos]
        assert fit["tire"]["k_n_per_m"] == pytest.approx(k_true, rel=0.1)
    quality = compare.quality_items({BAD: record}, {(BAD, p): f for p, f in fits.items()}, [])
    items = {}
    for q in quality["items"]:
        items.setdefault(q["item"], []).append(q)
    problems = []
    for item, e in EXPECTED.items():
        if e["supplier"] != BAD:
            continue
        got = items.get(item, [])
        if not got:
            problems.append(f"{item}: not in quality items")
        elif not any(q["status"] == e["status"]
                     and (e["status"] != "rejected" or reason_ok(reason_only(q["reason"], item), e["reason"]))
                     for q in got):
            problems.append(f"{item}: expected {e['status']} {e['reason']!r}, got {[(q['status'], q['reason']) for q in got]}")
    assert problems == []
    for q in quality["items"]:
        assert "\n" not in q["reason"]


# --------------------------------------------------------------------------------------------- #
# the command line


def _cli_cases():
    return _by_stage("reader", "identify")


@pytest.mark.parametrize("item, e", _cli_cases())
def test_cli_fit_bad_file_one_line_exit_2(corpus, bad_manifest, item, e, capsys):
    from forkride import cli

    raw, _, _ = corpus
    spec = _position(bad_manifest, e)
    path = raw / e["supplier"] / e["file"]
    args = ["fit", str(path), "--mass", str(spec.mass_kg), "--drop-height", str(spec.drop_height_m)]
    if spec.units:
        args += ["--units", spec.units]
    if spec.fs_hz:
        args += ["--fs", str(spec.fs_hz)]
    code = cli.main(args)
    out, err = capsys.readouterr()
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert f"{path}: " in lines[0] and "Traceback" not in err
    assert reason_ok(lines[0].split(f"{path}: ", 1)[1], e["reason"]), lines[0]
    assert out == ""


@pytest.mark.parametrize("item, e", [p for p in _by_stage("accepted") if p.values[1]["supplier"] == BAD])
def test_cli_fit_good_file_of_the_corpus(corpus, bad_manifest, item, e, capsys):
    from forkride import cli

    raw, _, _ = corpus
    spec = _position(bad_manifest, e)
    args = ["fit", str(raw / BAD / e["file"]), "--mass", str(spec.mass_kg), "--drop-height", str(spec.drop_height_m)]
    if spec.units:
        args += ["--units", spec.units]
    assert cli.main(args) == 0
    out, err = capsys.readouterr()
    assert out and err == ""


@pytest.fixture(scope="module")
def corpus_drops(corpus, staged_fits, signal_fits):
    """Every export the fit stage read, over every corpus supplier: path -> (drop record, position spec)."""
    from forkride.pipeline import stages

    raw, _, _ = corpus
    records = {BAD: staged_fits, "zz-s-signal": signal_fits}
    suppliers = sorted({e["supplier"] for e in EXPECTED.values() if e.get("file")
                        and e["stage"] in ("reader", "identify", "accepted", "signal")})
    out = {}
    cwd = os.getcwd()
    os.chdir(raw.parent)
    try:
        for supplier in suppliers:
            if supplier in records:
                record, fits = records[supplier]
            else:
                record = manifest_record(Path("raw_data") / supplier, SCHEMA, max_file_bytes=MAX_BYTES)
                fits = {pos: stages.fit_position(record, pos, reference_tires=CONFIG["reference_tires"],
                                                 protocol=CONFIG["protocol"], max_file_bytes=MAX_BYTES)[0]
                        for pos in record["positions"]}
            for pos, fit in fits.items():
                for drop in fit["drops"]:
                    if drop["sha256"]:  # read by the fit stage (the manifest's own refusals never are)
                        out[drop["path"]] = (drop, pos, record["positions"][pos])
    finally:
        os.chdir(cwd)
    return out


def test_cli_and_fit_stage_give_every_export_the_same_verdict(corpus, corpus_drops, capsys, monkeypatch):
    """One verdict: ``forkride fit`` on each export of the corpus gives the fit stage's verdict and reasons."""
    from forkride import cli

    raw, _, _ = corpus
    monkeypatch.chdir(raw.parent)
    assert len(corpus_drops) >= 50
    problems = []
    for path, (drop, pos, spec) in sorted(corpus_drops.items()):
        args = ["fit", path, "--mass", repr(spec["mass_kg"]), "--drop-height", repr(spec["drop_height_m"]),
                "--position", pos, "--json"]
        for opt, key in (("--units", "units"), ("--fs", "fs_hz"), ("--channel", "channel")):
            if spec.get(key) is not None:
                args += [opt, str(spec[key])]
        code = cli.main(args)
        out, err = capsys.readouterr()
        if drop["status"] == "rejected":
            got = ("rejected", err.removeprefix("forkride: error: ").rstrip("\n"), [])
            want = ("rejected", drop["reason"], [])
            ok = code == 2
        else:
            one = json.loads(out)["drops"][0]
            got, want = (one["verdict"], "", one["flags"]), (drop["verdict"], "", drop["flags"])
            ok = code in (0, 3)
        if got != want or not ok:
            problems.append(f"{path}: CLI {code} {got}, fit stage {want}")
    assert problems == []


def test_cli_console_script_bad_files(corpus):
    """The installed ``forkride`` command: exit status 2, one line on stderr, no traceback."""
    raw, _, _ = corpus
    exe = shutil.which("forkride", path=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    assert exe, "the forkride console script is not installed"
    for name in ("garbage.csv", "pulse_overrun.txt", "uff_frf.uff", "uffb_absurd_size.uff", "clipped.csv"):
        path = raw / BAD / name
        res = subprocess.run([exe, "fit", str(path), "--mass", "58.1", "--drop-height", "0.25"],
                             capture_output=True, text=True, timeout=120)
        assert res.returncode == 2, (name, res.returncode, res.stderr[-2000:])
        assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr, res.stderr[-2000:]
        assert str(path) in res.stderr and res.stdout == ""


# --------------------------------------------------------------------------------------------- #
# the whole workflow (slow)

HOSTILE_STRINGS = [
    '<script>alert("forkride")</script>',
    '<img src="file:///etc/passwd">',
    '<link rel="stylesheet" href="http://127.0.0.1:9/evil.css">',
    "url(http://127.0.0.1:9/x.png)",
    'background-image: url("file:///etc/passwd")',
    "{{ 7*7 }}",
    "{% if true %}jinja-ran{% endif %}",
]
#: Files named by hostile text or refused references that no process may open.
FORBIDDEN_READS = ("/etc/passwd", "/etc/shadow", "/etc/hostname")


def _quality(work: Path) -> dict:
    return json.loads((work / "results" / "quality.json").read_text(encoding="utf-8"))


def _pdf_text(pdf: Path) -> str:
    from pypdf import PdfReader

    return "\n".join(page.extract_text() or "" for page in PdfReader(pdf).pages)


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    run = corpus_runs.clean_run(tmp_path_factory)
    assert run.returncode == 0, run.stderr[-4000:]
    return run


def _good_supplier_files(work: Path, demo: list) -> dict:
    """Every result file of the ``demo`` suppliers' own jobs (their manifests, fits, rides, rankings, figures
    and benchmarks) and of the truck's calibration, with its modification time."""
    files = [p for p in (work / "results").rglob("*") if p.is_file()
             and (any(part in demo for part in p.relative_to(work / "results").parts)
                  or any(p.name.startswith(f"{s}.") for s in demo) or "truck" in p.relative_to(work).parts)]
    return {str(p.relative_to(work)): p.stat().st_mtime_ns for p in files}


@pytest.fixture(scope="module")
def corpus_run(tmp_path_factory, clean):
    """The corpus added to the clean run's copy: a second copy holds the clean run's results and Snakemake's
    records of them, and the workflow runs again with the corpus in raw_data/. A bad supplier must not make
    any good supplier's job run again (their inputs did not change), and the aggregates (the comparison, the
    quality record, the report) are made again with every supplier."""
    root = tmp_path_factory.mktemp("with-corpus")
    work = corpus_runs.make_copy(root / "forkride", truck=True)  # as the clean run it is compared with
    shutil.copytree(clean.work / "results", work / "results", dirs_exist_ok=True)
    shutil.copytree(clean.work / ".snakemake" / "metadata", work / ".snakemake" / "metadata")
    demo = corpus_runs.demo_suppliers(work)
    before = _good_supplier_files(work, demo)
    bait = root / "bait"
    bait_files = make_corpus.install(work / "raw_data", bait, max_file_mb=CONFIG["max_file_mb"], workflow=True)
    audit = root / "audit.log"
    # the corpus adds some twenty suppliers (each a few jobs) to the demo's six
    run = corpus_runs.snakemake(work, "--cores", "2", scratch=root / "scratch", audit_log=audit, timeout=1500)
    run.bait_files = bait_files
    run.bait_dir = bait
    run.good_before, run.good_after = before, _good_supplier_files(work, demo)
    return run


@pytest.mark.slow
def test_run_with_corpus_succeeds(corpus_run):
    assert corpus_run.returncode == 0, corpus_run.stderr[-6000:]
    pdf = corpus_run.work / "reports" / "forkride-report.pdf"
    assert pdf.is_file() and pdf.stat().st_size > 10000
    print(f"\ncorpus run: {corpus_run.seconds:.0f} s")


@pytest.mark.slow
def test_good_suppliers_unchanged_by_bad_inputs(clean, corpus_run):
    """No job of a demo supplier or of the truck runs again when the corpus is added, and every demo
    supplier's manifest, fits, ride and ranking results are still the clean run's; its tire k, c and every
    metric are equal, and so are its rows of the comparison, made again with the corpus."""
    assert corpus_run.returncode == 0, corpus_run.stderr[-4000:]
    demo = corpus_runs.demo_suppliers(clean.work)
    assert demo
    before, after = corpus_run.good_before, corpus_run.good_after
    assert len(before) > 10 * len(demo)
    assert sorted(after) == sorted(before)
    assert [f for f in before if after[f] != before[f]] == []   # not written again
    differ = []
    for s in demo:
        files = [f"results/manifests/{s}.json"]
        files += sorted(str(p.relative_to(clean.work)) for p in (clean.work / "results" / "fits" / s).iterdir())
        files += sorted(str(p.relative_to(clean.work)) for p in (clean.work / "results" / "ride" / s).iterdir())
        files += [f"results/robust/{s}.json"]  # its own Monte Carlo stream: other suppliers change nothing
        for f in files:
            if (clean.work / f).read_bytes() != (corpus_run.work / f).read_bytes():
                differ.append(f)
        for pos in ("front", "rear"):
            a = json.loads((clean.work / f"results/fits/{s}/{pos}.json").read_text())
            b = json.loads((corpus_run.work / f"results/fits/{s}/{pos}.json").read_text())
            assert a["tire"] == b["tire"], (s, pos)
        for ride in (clean.work / "results" / "ride" / s).glob("*.json"):
            a = json.loads(ride.read_text())
            b = json.loads((corpus_run.work / ride.relative_to(clean.work)).read_text())
            assert a["status"] == "evaluated" and a["metrics"] == b["metrics"], ride.name
    assert differ == []
    # the comparison rows of the demo suppliers: same numbers (ranks and tie groups may move)
    rows = {}
    for run in (clean, corpus_run):
        table = json.loads((run.work / "results" / "comparison.json").read_text())["rows"]
        rows[run.work] = {(r["supplier"], r["case"]): {k: v for k, v in r.items()
                                                       if k not in ("rank", "paper_rank", "tie_group")}
                          for r in table if r["supplier"] in demo + ["_reference"]}
    assert rows[clean.work] == rows[corpus_run.work]


@pytest.mark.slow
def test_every_bad_item_in_quality_json_with_its_reason(corpus_run):
    assert corpus_run.returncode == 0, corpus_run.stderr[-4000:]
    quality = _quality(corpus_run.work)
    items = {}
    for q in quality["items"]:
        items.setdefault(q["item"], []).append(q)
    problems = []
    for item, e in IN_WORKFLOW.items():
        got = items.get(item, [])
        if not got:
            problems.append(f"{item}: missing")
            continue
        ok = [q for q in got if q["status"] == e["status"] and q["supplier"] == e["supplier"]
              and (e["status"] == "accepted" or reason_ok(reason_only(q["reason"], item), e["reason"]))]
        if not ok:
            problems.append(f"{item}: expected {e['status']} {e['reason']!r}, got "
                            f"{[(q['status'], q['reason'][:160]) for q in got]}")
    assert problems == []
    assert quality["rejected_count"] == sum(q["status"] == "rejected" for q in quality["items"])
    # the bad-files supplier and the hostile ones are still analysed from their good files
    for s in (BAD, "zz-hostile-html", "zz-hostile-css", "zz-flag-protocol"):
        fit = json.loads((corpus_run.work / f"results/fits/{s}/front.json").read_text())
        assert fit["status"] == "fitted", (s, fit["reason"])
        for case in CONFIG["vehicle"]["load_cases"]:
            ride = json.loads((corpus_run.work / f"results/ride/{s}/{case}.json").read_text())
            assert ride["status"] == "evaluated", (s, case, ride["reason"])
    # the end of the run prints the rejections
    out = corpus_run.output
    n = sum(q["status"] == "rejected" for q in quality["items"])
    assert f"forkride: {n} item(s) rejected" in out
    missing = [q["item"] for q in quality["items"] if q["status"] == "rejected" and f"rejected {q['item']}:" not in out]
    assert missing == []


@pytest.mark.slow
def test_every_bad_item_listed_in_the_pdf_and_hostile_text_escaped(corpus_run):
    assert corpus_run.returncode == 0, corpus_run.stderr[-4000:]
    text = _pdf_text(corpus_run.work / "reports" / "forkride-report.pdf")
    flat = squash(text)
    quality = _quality(corpus_run.work)
    missing = []
    for q in quality["items"]:
        if q["status"] == "accepted":
            continue
        e = IN_WORKFLOW.get(q["item"])
        if e is not None and e["status"] == q["status"] and e["status"] == "rejected":
            assert reason_ok(reason_only(q["reason"], q["item"]), e["reason"]), q
        names = {q["item"], q["item"].removeprefix("raw_data/")}
        if not any(squash(n) in flat for n in names):
            missing.append(f"{q['item']}: item not in the PDF")
        elif squash(reason_only(q["reason"], q["item"])) not in flat:
            missing.append(f"{q['item']}: reason {q['reason']!r} not in the PDF")
    for item, e in IN_WORKFLOW.items():
        if e["status"] != "accepted" and not any(q["item"] == item for q in quality["items"]):
            missing.append(f"{item}: not in quality.json")
    assert missing == []
    # hostile supplier text is shown as text (escaped), never interpreted
    for s in HOSTILE_STRINGS:
        assert squash(s) in flat, s
    assert "{%iftrue%}jinja-ran{%endif%}" in flat
    summary = json.loads((corpus_run.work / "results" / "comparison.json").read_text())
    for s in ("zz-hostile-html", "zz-hostile-css"):
        assert s in summary["ranking"]


def _audit(run) -> list[dict]:
    rows = []
    for line in run.audit_log.read_text(encoding="utf-8", errors="replace").splitlines():
        parts = line.split("\t")
        if len(parts) != 6:
            continue
        pid, event, cwd, path, mode, write = parts
        full = os.path.normpath(os.path.join(cwd, path)) if not path.startswith(("/", "http", "(")) else path
        rows.append({"pid": pid, "event": event, "cwd": cwd, "path": full, "mode": mode, "write": write == "1"})
    return rows


@pytest.mark.slow
def test_nothing_outside_the_work_copy_read_or_written(corpus_run):
    assert corpus_run.returncode == 0, corpus_run.stderr[-4000:]
    rows = _audit(corpus_run)
    work = str(corpus_run.work)
    # the hook saw the workflow itself and its jobs (not only the parent process)
    assert len({r["pid"] for r in rows}) > 3
    assert any(r["write"] and r["path"].startswith(os.path.join(work, "reports") + os.sep) for r in rows)
    # nothing fetched: no URL opened, no connection made
    net = [r for r in rows if r["event"] in ("urllib.Request", "socket.connect", "socket.getaddrinfo")]
    assert net == []
    # no bait file and no file named by hostile text or a refused reference opened
    bait = str(corpus_run.bait_dir) + os.sep
    opened = [r for r in rows if r["event"] in ("open", "shutil.copyfile")]
    bad_reads = sorted({r["path"] for r in opened if (r["path"] + os.sep).startswith(bait)
                        or os.path.realpath(r["path"]).startswith(bait) or r["path"] in FORBIDDEN_READS})
    assert bad_reads == []
    # reads outside the work copy: only the Python installation, the package, fonts and the system
    import forkride

    read_roots = [work, str(corpus_run.scratch), sys.prefix, sys.base_prefix,
                  str(Path(forkride.__file__).resolve().parents[1]), "/proc", "/sys", "/dev", "/usr", "/etc"]
    outside = sorted({r["path"] for r in opened if r["path"].startswith("/")
                      and not any((r["path"] + os.sep).startswith(root.rstrip(os.sep) + os.sep) for root in read_roots)})
    assert outside == []
    # nothing of a refused supplier folder is read, and of a rejected manifest only the manifest
    raw = os.path.join(work, "raw_data")
    for e in IN_WORKFLOW.values():
        if e["status"] != "rejected" or e["stage"] not in ("folder", "manifest"):
            continue
        folder = os.path.join(raw, e["supplier"]) + os.sep
        allowed_name = {"manifest": {"supplier.yaml"}, "folder": set()}[e["stage"]]
        touched = sorted({r["path"] for r in opened if r["path"].startswith(folder)
                          and os.path.basename(r["path"]) not in allowed_name})
        assert touched == [], e["supplier"]
    # writes only inside the work copy's output folders and the run's scratch (TMPDIR, caches)
    allowed = [os.path.join(work, d) + os.sep for d in corpus_runs.OUTPUT_DIRS]
    allowed += [str(corpus_run.scratch) + os.sep, "/dev/null"]
    writes = sorted({r["path"] for r in rows if r["write"]
                     and not any((r["path"] + os.sep).startswith(a) or r["path"] == a for a in allowed)})
    assert writes == []
    # the !!python/object/apply tag was not executed anywhere
    assert not list(corpus_run.work.rglob("PWNED"))


def _strict_copy(tmp_path) -> Path:
    work = corpus_runs.make_copy(tmp_path / "forkride")
    make_corpus.install(work / "raw_data", tmp_path / "bait", max_file_mb=CONFIG["max_file_mb"], workflow=True)
    return work


@pytest.mark.slow
def test_strict_run_fails_naming_the_reasons(tmp_path):
    work = _strict_copy(tmp_path)
    run = corpus_runs.snakemake(work, "--cores", "2", "--config", "strict=True", scratch=tmp_path / "scratch",
                                timeout=300)
    assert run.returncode != 0
    assert run.seconds < 120, f"strict run took {run.seconds:.0f} s to fail"
    out = squash(run.output)
    missing = []
    for item, e in IN_WORKFLOW.items():
        if e["status"] == "rejected" and e["stage"] in ("manifest", "reference", "folder"):
            reasons = e["reason"] if isinstance(e["reason"], list) else [e["reason"]]
            if not any(squash(r) in out for r in reasons):
                missing.append(f"{item}: reason {e['reason']!r}")
            elif squash(item) not in out:
                missing.append(f"{item}: not named")
    assert missing == []
    assert not (work / "reports" / "forkride-report.pdf").exists()
    assert not (work / "results" / "quality.json").exists()
    print(f"\nstrict run failed after {run.seconds:.0f} s")


@pytest.mark.slow
def test_strict_true_spelt_as_in_yaml_on_the_command_line(tmp_path):
    """``--config strict=true`` (YAML spelling, as in config.yaml) must mean strict, not a config error."""
    work = _strict_copy(tmp_path)
    run = corpus_runs.snakemake(work, "--cores", "2", "--config", "strict=true", scratch=tmp_path / "scratch",
                                timeout=300)
    assert run.returncode != 0
    assert "strict: true and bad supplier input" in run.output, run.output[-3000:]


@pytest.mark.slow
def test_strict_run_fails_on_a_file_the_reader_refuses(tmp_path):
    """Problems found only when reading (here: NaN) also fail a strict run, naming the file."""
    work = corpus_runs.make_copy(tmp_path / "forkride")
    folder = work / "raw_data" / "zz-strict"
    folder.mkdir()
    for name in ("front_good.csv", "nan.csv"):
        shutil.copyfile(make_corpus.SUPPLIERS / BAD / name, folder / name)
    (folder / "supplier.yaml").write_text(yaml.safe_dump({"manufacturer": "Strict", "positions": {"front": {
        "model": "S", "size": "7.00-12", "mass_kg": 58.1, "drop_height_m": 0.25,
        "files": ["front_good.csv", "nan.csv"]}}}), encoding="utf-8")
    run = corpus_runs.snakemake(work, "--cores", "1", "results/fits/zz-strict/front.json", "--config", "strict=True",
                                scratch=tmp_path / "scratch", timeout=300)
    assert run.returncode != 0
    log = (work / "logs" / "fit" / "zz-strict" / "front.log")
    text = run.output + (log.read_text(encoding="utf-8") if log.is_file() else "")
    assert "nan.csv" in text and "NaN or infinite" in text
    assert not (work / "results" / "fits" / "zz-strict" / "front.json").exists()
