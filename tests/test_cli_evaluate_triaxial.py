"""`forkride evaluate`: tri-axial seat data and a day of tasks against hand-computed values.

Pure sinusoids: the weighted r.m.s. is |W(f)| A / sqrt(2), with W the weighting's gain at f."""

import json
import math

import numpy as np
import pytest

from forkride.cli import main
from forkride.evaluate import iso2631

FS, T = 1000.0, 20.0
(FX, AX), (FY, AY), (FZ, AZ) = (4.0, 0.9), (6.3, 0.8), (5.0, 1.0)


def _aw(f, amp, w):
    return abs(iso2631.weighting_response(f, w)) * amp / math.sqrt(2)


@pytest.fixture
def tri_csv(tmp_path):
    t = np.arange(int(T * FS)) / FS
    cols = [np.sin(2 * np.pi * f * t) * a for f, a in ((FX, AX), (FY, AY), (FZ, AZ))]
    p = tmp_path / "seat_xyz.csv"
    np.savetxt(p, np.column_stack([t, *cols]), delimiter=",", header="time_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2",
               comments="", fmt="%.9g")
    return p


def test_triaxial_health_values(tri_csv, capsys):
    assert main(["evaluate", str(tri_csv), "--exposure-hours", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    task = out["tasks"][0]
    ax, ay, az = (_aw(FX, AX, "Wd"), _aw(FY, AY, "Wd"), _aw(FZ, AZ, "Wk"))
    got = task["axes"]
    assert got["x"]["weighting"] == "Wd" and got["z"]["weighting"] == "Wk"
    assert got["x"]["a_w_m_s2"] == pytest.approx(ax, rel=1e-2)
    assert got["y"]["a_w_m_s2"] == pytest.approx(ay, rel=1e-2)
    assert got["z"]["a_w_m_s2"] == pytest.approx(az, rel=1e-2)
    assert [got[a]["health_k"] for a in "xyz"] == [1.4, 1.4, 1.0]
    kaw = {"x": 1.4 * ax, "y": 1.4 * ay, "z": az}
    dom = max(kaw, key=kaw.get)
    assert task["dominant_axis"] == dom
    assert task["a8_m_s2"] == pytest.approx(kaw[dom] * math.sqrt(4 / 8), rel=1e-2)
    assert task["a_v_health_m_s2"] == pytest.approx(math.sqrt(sum(v * v for v in kaw.values())), rel=1e-2)
    # VDV of a sinusoid: (T * 3/8 * A_w^4)^(1/4) with A_w the weighted amplitude
    vdv_z = (T * 3 / 8 * (az * math.sqrt(2)) ** 4) ** 0.25
    assert got["z"]["vdv_m_s175"] == pytest.approx(vdv_z, rel=1e-2)
    assert out["day"]["points"] == pytest.approx(100 * (task["a8_m_s2"] / 0.5) ** 2, rel=1e-9)


def test_three_files_and_axes_option(tri_csv, tmp_path, capsys):
    assert main(["evaluate", str(tri_csv), "--axes", "acc_x_m_s2,acc_y_m_s2,3", "--json"]) == 0
    a = json.loads(capsys.readouterr().out)["tasks"][0]["axes"]
    data = np.loadtxt(tri_csv, delimiter=",", skiprows=1)
    files = []
    for j, axis in enumerate("xyz", 1):
        p = tmp_path / f"{axis}.csv"
        np.savetxt(p, data[:, [0, j]], delimiter=",", header="time,acc [m/s^2]", comments="", fmt="%.9g")
        files.append(str(p))
    assert main(["evaluate", *files, "--json"]) == 0
    b = json.loads(capsys.readouterr().out)["tasks"][0]["axes"]
    for axis in "xyz":
        assert b[axis]["a_w_m_s2"] == pytest.approx(a[axis]["a_w_m_s2"], rel=1e-9)


def test_day_of_tasks_points(tri_csv, capsys):
    assert main(["evaluate", "--task", f"{tri_csv}:2", "--task", f"{tri_csv}:6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    day = out["day"]
    kaz = _aw(FZ, AZ, "Wk")
    kax = 1.4 * _aw(FX, AX, "Wd")
    dom_val = max(kaz, kax, 1.4 * _aw(FY, AY, "Wd"))
    assert day["hours"] == 8 and day["a8_m_s2"] == pytest.approx(dom_val, rel=1e-2)  # 2 h + 6 h = 8 h
    assert day["action_points"] == pytest.approx(100) and day["limit_points"] == pytest.approx(529)
    assert day["points"] == pytest.approx(100 * (dom_val / 0.5) ** 2, rel=1e-2)


def test_project_timeseries_defaults_to_seat(tmp_path, capsys):
    t = np.arange(int(10 * FS)) / FS
    p = tmp_path / "demo_unloaded_timeseries.csv"
    np.savetxt(p, np.column_stack([t, 0 * t, 3 * np.sin(2 * np.pi * 4 * t), np.sin(2 * np.pi * 5 * t)]),
               delimiter=",", header="t_s,road_front_m,body_com_acc_m_s2,seat_acc_m_s2", comments="", fmt="%.9g")
    assert main(["evaluate", str(p)]) == 0
    text = capsys.readouterr().out
    assert "channel           seat_acc_m_s2 (the seat" in text
    assert main(["evaluate", str(p), "--channel", "body_com_acc_m_s2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["channel"] == "body_com_acc_m_s2"
    assert out["a_w_m_s2"] == pytest.approx(_aw(4.0, 3.0, "Wk"), rel=1e-2)


def test_bad_task_argument(capsys):
    assert main(["evaluate", "--task", "seat.csv"]) == 2
    assert "FILE:HOURS" in capsys.readouterr().err
