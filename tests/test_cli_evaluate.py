"""`forkride evaluate FILE [--json]` on a plain time,acceleration CSV."""

import json
import math

import numpy as np
import pytest

from forkride import cli
from forkride.evaluate import iso2631

pytest.importorskip("forkride.exports.readers")


@pytest.fixture
def tone_csv(tmp_path):
    fs, f, A = 1000.0, 5.0, 1.2
    t = np.arange(int(30 * fs)) / fs
    path = tmp_path / "seat.csv"
    np.savetxt(path, np.column_stack([t, A * np.sin(2 * np.pi * f * t)]), delimiter=",",
               header="time,acceleration", comments="", fmt="%.9g")
    return path, abs(iso2631.weighting_response(f, "Wk")) * A / math.sqrt(2)


def test_evaluate_json(tone_csv, capsys):
    path, a_w = tone_csv
    assert cli.main(["evaluate", str(path), "--units", "m/s^2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["a_w_m_s2"] == pytest.approx(a_w, rel=3e-3)
    assert out["hours_to_action_value"] == pytest.approx(8 * (0.5 / out["a_w_m_s2"]) ** 2, rel=1e-6)
    for key in ("mtvv_m_s2", "vdv_m_s175", "crest_factor", "comfort_reaction", "hours_to_limit_value"):
        assert key in out


def test_evaluate_text(tone_csv, capsys):
    path, _ = tone_csv
    assert cli.main(["evaluate", str(path), "--units", "m/s^2", "--exposure-hours", "2"]) == 0
    text = capsys.readouterr().out
    assert "a_w" in text and "comfort (Annex C)" in text and "EU action value" in text


def test_evaluate_sample_rate_too_low(tmp_path, capsys):
    path = tmp_path / "slow.csv"
    t = np.arange(1000) / 100.0
    np.savetxt(path, np.column_stack([t, np.sin(t)]), delimiter=",", header="time,acceleration",
               comments="", fmt="%.9g")
    assert cli.main(["evaluate", str(path), "--units", "m/s^2"]) == 2
    err = capsys.readouterr().err
    assert "slow.csv" in err and "200 Hz" in err
