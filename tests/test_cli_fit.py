"""``forkride fit``: text and JSON output against the synthesiser's truth; one-line errors, exit 2."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from forkride import exports
from forkride.identify import bounce
from forkride.cli import main

K, C, M = 1.570e6, 1661.0, 30.0  # paper Table 1, rear tire
FORKRIDE = Path(sys.executable).with_name("forkride")


@pytest.fixture(scope="module")
def rear_csv(tmp_path_factory):
    rec = bounce.synthesise(K, C, M, 0.25, fs_hz=12800, noise_rms=1.0, highpass_hz=0.7, seed=5)
    p = tmp_path_factory.mktemp("cli") / "rear.csv"
    exports.write_delimited(p, rec, delimiter=";", decimal=",", units="g")
    return p


def test_fit_json(rear_csv, capsys):
    assert main(["fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["schema_version"] == 1 and out["verdict"] == "PASS" and out["flags"] == []
    drop = out["drops"][0]
    assert set(drop["result"]["methods"]) == {"paper", "impacts", "waveform"}
    wf = drop["result"]["methods"]["waveform"]
    assert wf["k_ci95_n_per_m"][0] < K < wf["k_ci95_n_per_m"][1] or abs(wf["k_n_per_m"] / K - 1) < 0.005
    assert {"k_n_per_m", "c_n_s_per_m", "k_ci95_n_per_m", "c_ci95_n_s_per_m", "nrmse"} <= set(wf)
    rec = out["recommended"]
    assert abs(rec["k_n_per_m"] / K - 1) < 0.02 and abs(rec["c_n_s_per_m"] / C - 1) < 0.08
    assert rec["method"] in ("waveform", "impacts", "paper") and rec["reason"]
    assert drop["unit_in_file"] == "g" and drop["channel"] == "Acceleration [g]"
    assert '"k"' not in json.dumps(out) and '"c"' not in json.dumps(out)


def test_fit_text(rear_csv, capsys):
    assert main(["fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25"]) == 0
    text = capsys.readouterr().out
    for word in ("paper", "impacts", "waveform", "recommended", "95% CI", "NRMSE", "MN/m"):
        assert word in text
    assert "1.57" in text  # k in MN/m


def test_fit_bad_file_exit_2_one_line(tmp_path, capsys):
    bad = tmp_path / "nan.csv"
    bad.write_text("time [s];acc [g]\n" + "\n".join(f"{i / 1000:.6f};{'nan' if i == 7 else 0.1}" for i in range(50)))
    assert main(["fit", str(bad), "--mass", "30", "--drop-height", "0.25"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(bad) in err and "NaN" in err and "Traceback" not in err


def test_fit_wrong_units_exit_2(rear_csv, capsys):
    # the file says g; claiming m/s^2 as well is a conflict, refused rather than guessed
    assert main(["fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25", "--units", "m/s^2"]) == 2
    assert "units" in capsys.readouterr().err


def test_console_script_subprocess(rear_csv, tmp_path):
    ok = subprocess.run([str(FORKRIDE), "fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25", "--json"],
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert abs(json.loads(ok.stdout)["recommended"]["k_n_per_m"] / K - 1) < 0.02
    empty = tmp_path / "empty.txt"
    empty.write_bytes(b"")
    bad = subprocess.run([str(FORKRIDE), "fit", str(empty), "--mass", "30", "--drop-height", "0.25"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.strip().count("\n") == 0 and "empty" in bad.stderr and "Traceback" not in bad.stderr


def test_fit_takes_the_identification_limits_of_its_config(rear_csv, tmp_path, capsys):
    """--config's protocol reaches the fit itself, not only the flags: a band that excludes the
    tire's 36 Hz (sqrt(k/m) / 2 pi of paper Table 1's rear tire) refuses it."""
    import yaml

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text(encoding="utf-8"))
    config["protocol"]["natural_frequency_band_hz"] = [5.0, 20.0]
    path = tmp_path / "narrow.yaml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    assert main(["fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25", "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(rear_csv) in err and "20" in err, err
    config["protocol"].pop("max_nrmse")
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    assert main(["fit", str(rear_csv), "--mass", "30", "--drop-height", "0.25", "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "protocol.max_nrmse' is missing" in err, err
