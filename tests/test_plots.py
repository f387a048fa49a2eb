"""Report figures: each writes one deterministic SVG with units on its axes and copes with no data."""

import re
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest

from forkride.contracts import REFERENCE
from forkride.report import figures, kcmap, style, supplier_figures

SVG = "{http://www.w3.org/2000/svg}"


def _texts(path) -> str:
    """All text drawn in an SVG (svg.fonttype 'none' keeps text as text)."""
    root = ET.parse(path).getroot()
    return " ".join("".join(el.itertext()) for el in root.iter(f"{SVG}text"))


@pytest.fixture()
def ride_frames():
    t = np.arange(0, 20, 1 / 2000)
    a = 0.6 * np.sin(2 * np.pi * 1.15 * t) + 0.3 * np.sin(2 * np.pi * 4.6 * t)
    ts = pd.DataFrame({"t_s": t, "body_com_acc_m_s2": a, "seat_acc_m_s2": 1.1 * a,
                       "seat_acc_weighted_m_s2": 0.9 * a})
    f = np.arange(0, 100, 0.05)
    spec = pd.DataFrame({"f_hz": f, "com_amplitude_m_s2": 0.2 / (1 + ((f - 4.7) / 0.8) ** 2),
                         "seat_amplitude_m_s2": 0.25 / (1 + ((f - 4.7) / 0.8) ** 2)})
    return ts, spec


def _comparison():
    rows = []
    for s, aw in (("acme", 0.62), ("bolt", 0.48), (REFERENCE, 0.55), ("cerium", 0.71)):
        for case, factor in (("loaded", 0.8), ("unloaded", 1.0)):
            rows.append({"supplier": s, "case": case, "status": "evaluated", "a_w_seat_m_s2": aw * factor,
                         "k_front_n_per_m": 2.0e6 + 1e5 * len(s), "c_front_n_s_per_m": 2500.0,
                         "k_rear_n_per_m": 1.5e6, "c_rear_n_s_per_m": 1600.0 + 10 * len(s)})
    rows.append({"supplier": "dud", "case": "unloaded", "status": "rejected", "a_w_seat_m_s2": None})
    return pd.DataFrame(rows)


def test_time_history_is_deterministic_with_units_and_small(tmp_path, ride_frames):
    ts, _ = ride_frames
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    supplier_figures.ride_time_history(ts, a, title="acme: no load")
    supplier_figures.ride_time_history(ts, b, title="acme: no load")
    assert a.read_bytes() == b.read_bytes()
    text = a.read_text()
    assert "<dc:date>" not in text
    labels = _texts(a)
    assert "time [s]" in labels and "[m/s²]" in labels and "acme: no load" in labels
    # 40 000 samples per trace are decimated for print, the peaks kept.
    assert a.stat().st_size < 400_000


def test_decimate_keeps_extremes():
    x = np.arange(100_000) / 1000.0
    y = np.sin(x)
    y[54_321] = 7.0
    y[12_345] = -5.0
    xd, yd = style.decimate_minmax(x, y, max_points=1000)
    assert xd.size <= 1000
    assert yd.max() == 7.0 and yd.min() == -5.0
    assert np.all(np.diff(xd) >= 0)
    short = style.decimate_minmax(x[:10], y[:10])
    assert np.array_equal(short[1], y[:10])


def _decimate_by_loop(x, y, max_points):
    """Per-bin minimum and maximum, bin by bin (the reference for the vectorised decimation)."""
    edges = np.linspace(0, x.size, max_points // 2 + 1).astype(int)
    xs, ys = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        seg = y[lo:hi]
        if hi <= lo or not np.isfinite(seg).any():
            continue
        for i in sorted((lo + int(np.nanargmin(seg)), lo + int(np.nanargmax(seg)))):
            xs.append(x[i])
            ys.append(y[i])
    return np.asarray(xs), np.asarray(ys)


@pytest.mark.parametrize("n, max_points", [(40_001, 800), (1_234, 800), (801, 800), (100_000, 1000)])
def test_decimation_equals_the_bin_by_bin_minimum_and_maximum(n, max_points):
    rng = np.random.default_rng(n)
    x = np.arange(n) / 2000.0
    y = rng.standard_normal(n)
    y[rng.integers(0, n, n // 50)] = np.nan  # gaps, runs of equal values, a bin with no finite value
    y[100:110] = 3.0
    y[200:220] = np.nan
    y[300] = np.inf
    y[301:303] = -np.inf
    xd, yd = style.decimate_minmax(x, y, max_points=max_points)
    xr, yr = _decimate_by_loop(x, y, max_points)
    np.testing.assert_array_equal(xd, xr)
    np.testing.assert_array_equal(yd, yr)


def test_bounce_overlay_with_and_without_drops(tmp_path):
    t = np.arange(0, 0.5, 1e-4)
    trace = pd.DataFrame({"t_s": t, "measured_m_s2": np.sin(200 * t), "simulated_m_s2": np.sin(200 * t)})
    supplier_figures.bounce_overlay(trace, tmp_path / "b.svg", title="front tire", nrmse=0.0613)
    labels = _texts(tmp_path / "b.svg")
    assert "NRMSE 0.061" in labels and "time [s]" in labels and "acceleration [m/s²]" in labels
    supplier_figures.bounce_overlay(pd.DataFrame(columns=["t_s", "measured_m_s2", "simulated_m_s2"]),
                         tmp_path / "e.svg", title="rear tire")
    assert "no accepted drop" in _texts(tmp_path / "e.svg")


def test_spectrum_and_overlay_shade_the_band(tmp_path, ride_frames):
    _, spec = ride_frames
    supplier_figures.ride_spectrum(spec, tmp_path / "s.svg", title="spectrum", band_hz=(2.5, 5.5))
    labels = _texts(tmp_path / "s.svg")
    assert "2.5–5.5 Hz band" in labels and "frequency [Hz]" in labels and "amplitude [m/s²]" in labels
    spectra = {"acme": spec, REFERENCE: spec * 1.1, "rejected-co": pd.DataFrame()}
    figures.spectra_overlay(spectra, tmp_path / "o.svg", title="overlay")
    labels = _texts(tmp_path / "o.svg")
    assert "acme" in labels and style.REFERENCE_LABEL in labels and "rejected-co" not in labels
    assert "seat amplitude [m/s²]" in labels


def test_supplier_colours_are_stable_and_distinct():
    c1 = style.supplier_colors(["b", "a", REFERENCE, "c"])
    c2 = style.supplier_colors(["c", "a", "b"])
    assert c1["a"] == c2["a"] and c1["c"] == c2["c"]
    assert c1[REFERENCE] == (style.REFERENCE_COLOR, "--")
    many = style.supplier_colors([f"s{i:02d}" for i in range(50)])
    assert len(set(many.values())) == 51  # colour x line style distinct for 50 suppliers + reference


def test_aw_by_supplier_orders_by_mean_and_draws_eu_values(tmp_path):
    path = tmp_path / "aw.svg"
    figures.aw_by_supplier(_comparison(), path)
    labels = _texts(path)
    assert "EU action value 0.5" in labels and "seat a_w [m/s²]" in labels
    assert "dud" not in labels  # not evaluated: no bar
    order = [m.group(0) for m in re.finditer(r"bolt|Reference \(Table 1\)|acme|cerium", labels)]
    assert order[:4] == ["bolt", "Reference (Table 1)", "acme", "cerium"]
    figures.aw_by_supplier(pd.DataFrame(), tmp_path / "none.svg")
    assert "no evaluated supplier" in _texts(tmp_path / "none.svg")


def test_kc_map_orientation_markers_and_shape_check(tmp_path):
    k = np.linspace(0.5e6, 4e6, 7)
    c = np.linspace(500, 4000, 5)
    aw = 0.2 + 0.1 * (k[:, None] / 1e6) + 0.0 * c[None, :]
    markers = kcmap.tire_markers(_comparison())
    assert {m["supplier"] for m in markers} == {"acme", "bolt", "cerium", REFERENCE}
    assert all(m["color"] == style.supplier_colors(_comparison()["supplier"])[m["supplier"]][0] for m in markers)
    kcmap.kc_map({"k_n_per_m": k, "c_n_s_per_m": c, "a_w": aw}, tmp_path / "kc.svg", markers=markers)
    labels = _texts(tmp_path / "kc.svg")
    assert "tire stiffness k [MN/m]" in labels and "tire damping c [kN·s/m]" in labels
    assert "seat a_w [m/s²]" in labels and "front tire" in labels and "acme" in labels
    # a_w given as [c][k] is recognised by its shape
    kcmap.kc_map({"k_n_per_m": k, "c_n_s_per_m": c, "a_w": aw.T}, tmp_path / "kcT.svg", markers=[])
    assert kcmap._kc_grid({"k_n_per_m": k, "c_n_s_per_m": c, "a_w": aw.T})[2].shape == (7, 5)
    with pytest.raises(ValueError, match="a_w has shape"):
        kcmap.kc_map({"k_n_per_m": k, "c_n_s_per_m": c, "a_w": np.ones((3, 3))}, tmp_path / "x.svg", markers=[])


def test_parametric_sweep_labels_each_factor(tmp_path):
    t = np.arange(0, 5, 1e-3)
    frame = pd.DataFrame({"t_s": t, "0.5": np.sin(t), "1": np.sin(2 * t), "1.5": np.sin(3 * t)})
    figures.parametric_sweep(frame, tmp_path / "p.svg", title="stiffness", label_unit="× k")
    labels = _texts(tmp_path / "p.svg")
    assert "0.5 × k" in labels and "1 × k" in labels and "1.5 × k" in labels
    assert "time [s]" in labels and "[m/s²]" in labels
    figures.parametric_sweep(pd.DataFrame({"t_s": []}), tmp_path / "e.svg", title="empty", label_unit="")
    assert "no sweep" in _texts(tmp_path / "e.svg")


def test_hostile_labels_are_drawn_literally(tmp_path, ride_frames):
    _, spec = ride_frames
    name = '<script>$x^2$</script> & "co"'
    figures.spectra_overlay({name: spec}, tmp_path / "h.svg", title=name)
    raw = (tmp_path / "h.svg").read_text()
    assert "<script>" not in raw  # escaped as SVG text
    assert "$x^2$" in _texts(tmp_path / "h.svg")  # mathtext off: the dollar signs are printed


def test_long_titles_are_shrunk_or_wrapped_not_clipped(tmp_path, ride_frames):
    _, spec = ride_frames
    title = "a-rather-long-supplier-name: acceleration spectrum, 1,130 kg load"
    supplier_figures.ride_spectrum(spec, tmp_path / "t.svg", title=title)
    root = ET.parse(tmp_path / "t.svg").getroot()
    drawn = [el for el in root.iter(f"{SVG}text") if "supplier" in "".join(el.itertext())
             or "load" in "".join(el.itertext())]
    text = " ".join(" ".join(el.itertext()) for el in drawn)
    assert "a-rather-long-supplier-name:" in text and "1,130 kg load" in text
    # wrapped: the two halves are two lines (two text elements), none clipped at the edge
    lines = ["".join(el.itertext()) for el in drawn]
    assert any("supplier-name" in t and "kg load" not in t for t in lines)
    assert any("kg load" in t and "supplier-name" not in t for t in lines)


def test_figures_of_read_tables_equal_those_of_dataframes(tmp_path, ride_frames):
    """The tables the figure jobs read (jsonio.read_table) draw the figures pandas DataFrames of the same
    files draw, byte for byte."""
    from forkride.pipeline import jsonio

    ts, spec = ride_frames
    comparison = _comparison()
    comparison.loc[0, "status"] = None  # no status: counted as evaluated
    for name, frame in (("ts", ts), ("spec", spec), ("comparison", comparison)):
        jsonio.write_csv(tmp_path / f"{name}.csv", frame)
    light = {n: jsonio.read_table(tmp_path / f"{n}.csv") for n in ("ts", "spec", "comparison")}
    heavy = {n: pd.read_csv(tmp_path / f"{n}.csv") for n in ("ts", "spec", "comparison")}
    assert isinstance(light["comparison"]["supplier"], list) and light["spec"]["f_hz"].dtype == float
    for kind, tables in (("light", light), ("heavy", heavy)):
        supplier_figures.ride_time_history(tables["ts"], tmp_path / f"t_{kind}.svg", title="acme: no load")
        supplier_figures.ride_spectrum(tables["spec"], tmp_path / f"s_{kind}.svg", title="spectrum")
        figures.aw_by_supplier(tables["comparison"], tmp_path / f"aw_{kind}.svg", case_order=["unloaded"])
        kcmap.kc_map({"k_n_per_m": [1e6, 3e6], "c_n_s_per_m": [1e3, 4e3], "a_w": [[0.4, 0.5], [0.6, 0.8]]},
                       tmp_path / f"kc_{kind}.svg", markers=kcmap.tire_markers(tables["comparison"]))
    for name in ("t", "s", "aw", "kc"):
        assert (tmp_path / f"{name}_light.svg").read_bytes() == (tmp_path / f"{name}_heavy.svg").read_bytes(), name
    # the load cases in the given order (the table's is loaded, unloaded)
    assert re.findall(r"\b(?:un)?loaded\b", _texts(tmp_path / "aw_light.svg"))[:2] == ["unloaded", "loaded"]
