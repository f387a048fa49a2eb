"""Road inputs: Eq. 16 as printed, the pulse train from geometry, the rolling-wheel path."""

import math

import numpy as np
import pytest

from forkride.ride import road


def eq16_printed(t, N):
    """Paper Eq. 16 typed from the page: 0.00013 + sum 0.009/(n pi) sin(0.0287 n pi) cos(7.23 n t)."""
    x = np.full_like(t, 0.00013)
    for n in range(1, N + 1):
        x += 0.009 / (n * math.pi) * math.sin(0.0287 * n * math.pi) * np.cos(7.23 * n * t)
    return x


def test_eq16_as_printed_front_and_delayed_rear():
    t = np.linspace(0, 5, 777)
    rd = road.eq16(50)
    r, rdot = rd.evaluate(t)
    np.testing.assert_allclose(r[0], eq16_printed(t, 50), atol=1e-15)
    np.testing.assert_allclose(r[1], eq16_printed(t - 1.472, 50), atol=1e-15)
    h = 1e-6
    np.testing.assert_allclose(rdot[0], (eq16_printed(t + h, 50) - eq16_printed(t - h, 50)) / (2 * h),
                               atol=1e-7 * np.abs(rdot).max())
    assert rd.harmonics == 50 and rd.delay_s == 1.472 and rd.omega == 7.23


def test_pulse_train_from_geometry_reproduces_eq16_coefficients():
    """Height 4.5 mm, duty 0.0287, 7.23 rad/s at 0.92 m/s, 1.472 s delay: Eq. 16's coefficients."""
    v = 0.92
    spacing = 2 * math.pi * v / 7.23
    pt = road.pulse_train(bar_height_m=0.0045, bar_width_m=0.0287 * spacing, bar_spacing_m=spacing,
                          speed_m_per_s=v, wheelbase_m=1.472 * v, harmonics=200)
    e = road.eq16(200)
    assert pt.omega == pytest.approx(7.23, rel=1e-12)
    assert pt.delay_s == pytest.approx(1.472, rel=1e-12)
    np.testing.assert_allclose(pt.coeffs, e.coeffs, rtol=1e-12, atol=1e-18)
    assert pt.mean_m[0] == pytest.approx(0.00013, abs=5e-6)  # printed to 2 significant digits


def test_config_geometry_duty_differs_from_printed():
    # 25 mm at 0.92 m/s over 0.7995 m is a duty of 0.0313; Eq. 16's 0.0287 is a 25 ms pulse.
    pt = road.pulse_train(0.0045, 0.025, 0.7995, 0.92, 1.354, harmonics=1)
    d = math.asin(pt.coeffs[0, 0].real * math.pi / 0.009) / math.pi
    assert d == pytest.approx(0.025 / 0.7995, rel=1e-9)
    assert 0.025 * 7.23 / (2 * math.pi) == pytest.approx(0.0287, abs=1e-4)


def test_pulse_series_converges_to_the_rectangle():
    pt = road.pulse_train(0.0045, 0.025, 0.7995, 0.92, 1.354, harmonics=4000)
    T = 2 * math.pi / pt.omega
    r, _ = pt.evaluate(np.array([0.0, T / 2, T]))
    np.testing.assert_allclose(r[0], [0.0045, 0.0, 0.0045], atol=5e-5)


def lift_mean_exact(R, h, w, s):
    """Mean of the rolling-wheel lift over one spacing, integrated analytically."""
    a = math.sqrt(2 * R * h - h * h)
    F = lambda e: 0.5 * (e * math.sqrt(R * R - e * e) + R * R * math.asin(e / R))
    side = (h - R) * a + F(a) - F(0.0)
    return (w * h + 2 * side) / s


@pytest.mark.parametrize("R", [0.32, 0.255])
def test_rolling_wheel_path_geometry(R):
    h, w = 0.0045, 0.025
    a = math.sqrt(2 * R * h - h * h)
    x = np.array([0.0, w / 2, w / 2 + a / 2, w / 2 + a, w / 2 + a + 1e-4, -(w / 2 + a / 2)])
    z = road.wheel_centre_lift(x, R, h, w)
    expect_mid = h - R + math.sqrt(R * R - (a / 2) ** 2)
    np.testing.assert_allclose(z, [h, h, expect_mid, 0.0, 0.0, expect_mid], atol=1e-15)
    # continuous: no step anywhere
    xs = np.linspace(-0.2, 0.2, 400001)
    assert np.abs(np.diff(road.wheel_centre_lift(xs, R, h, w))).max() < 1e-4


def test_rolling_wheel_coefficients_rebuild_the_path():
    rr = road.rolling_wheel(0.0045, 0.025, 0.7995, 0.92, 1.354, front_radius_m=0.32, rear_radius_m=0.255,
                            harmonics=400)
    assert rr.mean_m[0] == pytest.approx(lift_mean_exact(0.32, 0.0045, 0.025, 0.7995), rel=1e-4)
    assert rr.mean_m[1] == pytest.approx(lift_mean_exact(0.255, 0.0045, 0.025, 0.7995), rel=1e-4)
    t = np.linspace(-0.3, 0.3, 601)
    r, _ = rr.evaluate(t)
    # truncation error at the slope jumps ~ jump x spacing / (pi^2 N): 0.5 % of the bar height
    np.testing.assert_allclose(r[0], road.wheel_centre_lift(0.92 * t, 0.32, 0.0045, 0.025), atol=2e-5)
    # slope jumps only: the envelope falls like 1/n^2 (x 1/4 per octave), a step's like 1/n (x 1/2)
    c = np.abs(rr.coeffs[0])
    assert c[199:400].max() < 0.3 * c[99:200].max()
    e = np.abs(road.eq16(400).coeffs[0])
    assert e[199:400].max() > 0.4 * e[99:200].max()


def test_from_config_models():
    cfg = {"model": "pulse", "harmonics": 20, "bar_height_m": 0.0045, "bar_width_m": 0.025,
           "bar_spacing_m": 0.7995, "speed_m_per_s": 0.92}
    assert road.from_config(cfg, 1.354).model == "pulse"
    assert road.from_config({**cfg, "model": "eq16"}, 1.354).coeffs.shape == (2, 20)
    tire = {"diameter_m": 0.64}
    assert road.from_config({**cfg, "model": "rolling"}, 1.354, tire, tire).model == "rolling"
    with pytest.raises(ValueError, match="'road.model' must be one of"):
        road.from_config({**cfg, "model": "cobbles"}, 1.354)


@pytest.mark.parametrize("kw,match", [
    ({"speed_m_per_s": 0.0}, r"'speed_m_per_s' must be a finite number > 0"),
    ({"speed_m_per_s": -0.92}, r"'speed_m_per_s' must be"),
    ({"bar_height_m": 0.0}, r"'bar_height_m' must be"),
    ({"bar_width_m": 0.9}, r"'bar_width_m' must be < bar_spacing_m"),
    ({"wheelbase_m": 0.0}, r"'wheelbase_m' must be"),
    ({"harmonics": 0}, r"'harmonics' must be an integer >= 1"),
])
def test_bad_geometry(kw, match):
    args = dict(bar_height_m=0.0045, bar_width_m=0.025, bar_spacing_m=0.7995, speed_m_per_s=0.92,
                wheelbase_m=1.354, harmonics=10)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        road.pulse_train(**args)
