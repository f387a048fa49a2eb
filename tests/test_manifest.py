"""Supplier manifests: validation, safe loading and file references that must stay inside."""

import os

import pytest

from forkride.errors import InputError
from forkride.pipeline.manifest import discover_suppliers, load_manifest, manifest_record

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
    assert spec.diameter_m == pytest.approx(0.640)  # paper Table 1 default for the front wheel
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
