"""`forkride check raw_data/<supplier>`: the manifest and every export, without fitting."""

import json
import shutil
from pathlib import Path

from forkride.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _supplier(tmp_path, name="softgrip"):
    dst = tmp_path / name
    shutil.copytree(ROOT / "raw_data" / name, dst)
    return dst


def test_check_demo_supplier_ok(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    status = main(["check", "raw_data/softgrip"])
    out = capsys.readouterr().out
    assert status in (0, 3), out
    assert "manifest valid" in out and "verdict" in out
    assert main(["check", "raw_data/softgrip", "--json"]) in (0, 3)
    rows = json.loads(capsys.readouterr().out)["files"]
    assert rows and all(r["verdict"] in ("ok", "warning") for r in rows)
    assert all(r["fs_hz"] and r["duration_s"] > 0 and r["unit"] and r["format"] for r in rows)


def test_check_refused_file_exit_2(tmp_path, capsys):
    d = _supplier(tmp_path)
    text = (d / "supplier.yaml").read_text()
    first = next(f for f in sorted(d.iterdir()) if f.name != "supplier.yaml")
    first.write_text("lorem ipsum\n")
    assert main(["check", str(d)]) == 2
    out = capsys.readouterr().out
    assert "refused" in out and first.name in out
    assert text


def test_check_bad_manifest_exit_2(tmp_path, capsys):
    d = _supplier(tmp_path)
    (d / "supplier.yaml").write_text("manufacturer: X\npositions: {front: {model: A}}\n")
    assert main(["check", str(d)]) == 2
    err = capsys.readouterr().err
    assert "supplier.yaml" in err and err.count("\n") == 1


def test_check_warning_only_exit_3(tmp_path, capsys):
    d = _supplier(tmp_path)
    y = (d / "supplier.yaml").read_text()
    import re

    (d / "supplier.yaml").write_text(re.sub(r"drop_height_m:\s*[0-9.]+", "drop_height_m: 0.40", y))
    assert main(["check", str(d)]) == 3
    assert "warning: drop height 0.4 m departs" in capsys.readouterr().out
