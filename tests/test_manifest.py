"""Supplier manifests: validation, safe loading and file references that must stay inside."""

import os

import pytest

from forkride.errors import InputError
from forkride.pipeline.manifest import load_manifest, manifest_record
from forkride.pipeline.suppliers import discover_suppliers

GOOD = """\
manufacturer: Acme Tyres
positions:
  front:
    model: Cushion
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files: [front_1.csv, sub/front_2.csv]
"""


def _supplier(tmp_path, text=GOOD, name="acme", files=("front_1.csv", "sub/front_2.csv")):
    d = tmp_path / "raw" / name
    d.mkdir(parents=True)
    (d / "supplier.yaml").write_text(text, encoding="utf-8")
    for i, f in enumerate(files):
        (d / f).parent.mkdir(parents=True, exist_ok=True)
        (d / f).write_text(f"t,a\n0,{i}\n", encoding="utf-8")
    return d


def test_good_manifest(tmp_path, supplier_schema):
    m = load_manifest(_supplier(tmp_path), supplier_schema)
    assert m.manufacturer == "Acme Tyres"
    assert list(m.positions) == ["front"]
    spec = m.positions["front"]
    assert [f.status for f in spec.files] == ["accepted", "accepted"]
    assert spec.diameter_m is None  # not stated: the fit stage takes the reference tire's from config
    assert all(len(f.sha256) == 64 for f in spec.files)


@pytest.mark.parametrize(
    "text, field",
    [
        ("positions: {}\n", "(top level)"),  # manufacturer missing
        (GOOD.replace("mass_kg: 58.1", "mass_kg: heavy"), "positions.front.mass_kg"),
        (GOOD.replace("mass_kg: 58.1", "mass_kg: -3"), "positions.front.mass_kg"),
        (GOOD.replace("  front:", "  middle:"), "positions"),
        (GOOD + "colour: red\n", "(top level)"),
        (GOOD.replace("Acme Tyres", "!!python/object/apply:os.system ['true']"), "YAML"),
        (GOOD.replace("Acme Tyres", "!custom x"), "YAML"),
        (GOOD + "manufacturer: Other\n", "YAML"),
        ("- a\n- b\n", "supplier.yaml"),
        ("manufacturer: [unclosed\n", "YAML"),
        (GOOD.replace("Acme Tyres", "&a Acme").replace("model: Cushion", "model: *a"), "YAML"),
    ],
)
def test_bad_manifest_is_refused_with_field(tmp_path, supplier_schema, text, field):
    d = _supplier(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_manifest(d, supplier_schema)
    assert err.value.field == field
    assert "\n" not in str(err.value)
    assert str(d / "supplier.yaml") in str(err.value)


def test_not_utf8_manifest(tmp_path, supplier_schema):
    d = _supplier(tmp_path)
    (d / "supplier.yaml").write_bytes(GOOD.encode("utf-16"))
    with pytest.raises(InputError, match="UTF-8"):
        load_manifest(d, supplier_schema)


def test_missing_manifest_gives_rejected_record(tmp_path, supplier_schema):
    d = tmp_path / "raw" / "empty"
    d.mkdir(parents=True)
    rec = manifest_record(d, supplier_schema, max_file_bytes=2**20)
    assert rec["status"] == "rejected" and "manifest not found" in rec["reason"]


@pytest.mark.parametrize(
    "name, reason",
    [
        ("../other/front.csv", "'..'"),
        ("/etc/passwd", "absolute"),
        ("C:/data/front.csv", "absolute"),
        ("missing.csv", "not found"),
        ("front_1.csv", "duplicate"),
    ],
)
def test_file_references_refused_individually(tmp_path, supplier_schema, name, reason):
    text = GOOD.replace("files: [front_1.csv, sub/front_2.csv]", f"files: [front_1.csv, '{name}']")
    m = load_manifest(_supplier(tmp_path, text, files=("front_1.csv",)), supplier_schema)
    first, second = m.positions["front"].files
    assert first.status == "accepted"
    assert second.status == "rejected" and reason in second.reason


def test_symlink_leading_outside_is_refused(tmp_path, supplier_schema):
    secret = tmp_path / "secret.csv"
    secret.write_text("t,a\n0,1\n")
    d = _supplier(tmp_path, files=("front_1.csv",))
    (d / "sub").mkdir()
    os.symlink(secret, d / "sub" / "front_2.csv")
    f = load_manifest(d, supplier_schema).positions["front"].files[1]
    assert f.status == "rejected" and "outside" in f.reason


def test_oversized_file_refused_before_reading(tmp_path, supplier_schema):
    d = _supplier(tmp_path)
    with open(d / "sub" / "front_2.csv", "wb") as fh:
        fh.truncate(3 * 2**20)  # sparse: the cap must act on the size, not on content
    f = load_manifest(d, supplier_schema, max_file_bytes=2**20).positions["front"].files[1]
    assert f.status == "rejected" and "cap" in f.reason and f.sha256 == ""


def test_discovery_refuses_unsafe_ids_and_escaping_links(tmp_path):
    root = tmp_path / "raw"
    for name in ("good-one", "Bad Name", "..hidden", "x" * 65):
        (root / name).mkdir(parents=True)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    os.symlink(outside, root / "linked")
    ids, refused = discover_suppliers(root)
    assert ids == ["good-one"]
    reasons = {r["supplier"]: r["reason"] for r in refused}
    assert "slug" in reasons["Bad Name"] and "slug" in reasons["x" * 65]
    assert "outside" in reasons["linked"]


# --------------------------------------------------------------------------------------------- #
# failures contained: nothing read from one supplier's folder may raise anything but InputError


@pytest.mark.parametrize("text, field, reason", [
    ("manufacturer: X\nnotes: " + "[" * 3000 + "]" * 3000 + "\n" + GOOD.split("\n", 1)[1], "YAML", "nested deeper"),
    ("? [front, rear]\n: x\n" + GOOD, "YAML", "mapping key is a list"),
    ("true: x\n" + GOOD, "YAML", "keys must be plain text"),
    (GOOD.replace("58.1", ".nan"), "positions.front.mass_kg", "not a finite number"),
    (GOOD.replace("0.25", ".inf"), "positions.front.drop_height_m", "not a finite number"),
    (GOOD.replace("    files:", "    diameter_m: .NaN\n    files:"), "positions.front.diameter_m", "not a finite"),
    (GOOD.replace("Acme Tyres", "'  '"), "manufacturer", "is blank"),
    (GOOD.replace("Acme Tyres", '"\\u200b"'), "manufacturer", "is blank"),
])
def test_structurally_hostile_manifest_refused_naming_the_field(tmp_path, supplier_schema, text, field, reason):
    d = _supplier(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_manifest(d, supplier_schema)
    assert err.value.field == field and reason in err.value.reason, str(err.value)


def test_unforeseen_exception_becomes_the_suppliers_rejection(tmp_path, supplier_schema, monkeypatch):
    from forkride.pipeline import manifest

    d = _supplier(tmp_path)
    monkeypatch.setattr(manifest, "_check_numbers", lambda *a: (_ for _ in ()).throw(TypeError("boom\nline")))
    exc = manifest.try_load_manifest(d, supplier_schema)
    assert isinstance(exc, InputError) and "TypeError: boom\\nline" in exc.reason and "\n" not in str(exc)
    rec = manifest_record(d, supplier_schema, max_file_bytes=2**20)
    assert rec["status"] == "rejected" and "TypeError" in rec["reason"]


def test_manifest_that_is_a_symlink_loop_is_refused(tmp_path, supplier_schema):
    d = tmp_path / "raw" / "acme"
    d.mkdir(parents=True)
    os.symlink("supplier.yaml", d / "supplier.yaml")
    rec = manifest_record(d, supplier_schema, max_file_bytes=2**20)
    assert rec["status"] == "rejected" and "symlink loop" in rec["reason"]


@pytest.mark.parametrize("name, reason", [
    ("front\x00.csv", "control characters"),
    ("a.csv\n\x1b[31mred.csv", "control characters"),
    ("front\u202evsc.csv", "bidirectional"),
    ("front\u200b.csv", "zero-width"),
])
def test_file_names_with_hidden_characters_refused_and_shown_escaped(tmp_path, supplier_schema, name, reason):
    import yaml

    text = GOOD.replace("files: [front_1.csv, sub/front_2.csv]", "files: " + yaml.safe_dump([name], default_flow_style=True).strip())
    f = load_manifest(_supplier(tmp_path, text), supplier_schema).positions["front"].files[0]
    assert f.status == "rejected" and reason in f.reason
    assert not any(ch in f.name for ch in "\x00\n\x1b\u202e\u200b"), f.name


def test_file_symlink_loop_refused_alone(tmp_path, supplier_schema):
    d = _supplier(tmp_path, GOOD.replace("sub/front_2.csv", "loop.csv"), files=("front_1.csv",))
    os.symlink("loop.csv", d / "loop.csv")
    files = load_manifest(d, supplier_schema).positions["front"].files
    assert [f.status for f in files] == ["accepted", "rejected"] and "symlink loop" in files[1].reason


def test_supplier_text_shown_visibly_normalised_and_flagged(tmp_path, supplier_schema):
    d = _supplier(tmp_path, GOOD.replace("Acme Tyres", '"Acme\\u202e Tyres\\u200b"'))
    m = load_manifest(d, supplier_schema)
    assert m.manufacturer == "Acme<U+202E> Tyres<U+200B>"
    assert m.manufacturer_key == "acme tyres"
    assert [f["field"] for f in m.text_flags] == ["manufacturer"]
    assert "bidirectional" in m.text_flags[0]["message"] and "zero-width" in m.text_flags[0]["message"]
    assert m.to_dict()["text_flags"][0]["code"] == "hidden_characters"


def test_discovery_names_every_entry_it_does_not_take(tmp_path):
    root = tmp_path / "raw"
    for name in ("acme", "beta", ".git"):
        (root / name).mkdir(parents=True)
    (root / "notes.txt").write_text("x", encoding="utf-8")
    os.symlink("acme", root / "acme-copy")
    os.symlink("loop", root / "loop")
    os.symlink("nowhere", root / "dangling")
    ids, refused = discover_suppliers(root)
    assert ids == ["acme", "beta"]
    got = {r["supplier"]: (r["status"], r["reason"]) for r in refused}
    assert got[".git"][0] == "skipped" and "hidden" in got[".git"][1]
    assert got["notes.txt"][0] == "skipped" and "not a supplier folder" in got["notes.txt"][1]
    assert got["acme-copy"][0] == "rejected" and "not an independent supplier" in got["acme-copy"][1]
    assert got["loop"] == ("rejected", "cannot be examined: symlink loop")
    assert got["dangling"][0] == "rejected"


def test_discovery_of_a_missing_data_folder_fails_naming_it(tmp_path):
    with pytest.raises(InputError, match="raw_dta: raw_data: the supplier data folder does not exist"):
        discover_suppliers(tmp_path / "raw_dta")
    assert discover_suppliers(tmp_path) == ([], [])


@pytest.mark.parametrize("line, expected", [
    ("test_date: 2025-03-14\n", "2025-03-14"),                 # unquoted: YAML reads a date
    ("test_date: '2025-03-14T09:30:00+01:00'\n", "2025-03-14"),
    ("test_date: 2025-03-14 09:30:00\n", "2025-03-14"),        # unquoted: YAML reads a timestamp
    ("", ""),
])
def test_test_date_is_optional_and_kept_as_an_iso_date(tmp_path, supplier_schema, line, expected):
    m = load_manifest(_supplier(tmp_path, line + GOOD), supplier_schema)
    assert m.test_date == expected
    assert m.to_dict()["test_date"] == expected


@pytest.mark.parametrize("line", ["test_date: 14.03.2025\n", "test_date: '2025-02-30'\n", "test_date: 2025\n",
                                  "test_date: last spring\n"])
def test_a_test_date_that_is_not_iso_8601_rejects_the_manifest_naming_the_field(tmp_path, supplier_schema, line):
    with pytest.raises(InputError) as err:
        load_manifest(_supplier(tmp_path, line + GOOD), supplier_schema)
    assert err.value.field == "test_date" and err.value.source.endswith("acme/supplier.yaml")


def test_a_drop_may_state_its_own_height(tmp_path, supplier_schema):
    text = GOOD.replace("files: [front_1.csv, sub/front_2.csv]",
                        "files: [front_1.csv, {file: sub/front_2.csv, drop_height_m: 0.15}]")
    rec = manifest_record(_supplier(tmp_path, text), supplier_schema, max_file_bytes=2**20)
    assert rec["status"] == "accepted", rec["reason"]
    assert [f["drop_height_m"] for f in rec["positions"]["front"]["files"]] == [0.25, 0.15]
    bad = GOOD.replace("files: [front_1.csv, sub/front_2.csv]",
                       "files: [front_1.csv, {file: sub/front_2.csv, drop_height_m: -1}]")
    got = manifest_record(_supplier(tmp_path / "b", bad), supplier_schema, max_file_bytes=2**20)
    assert got["status"] == "rejected" and "files" in got["reason"]
