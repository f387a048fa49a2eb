"""Body CoM acceleration spectrum peaks next to the paper's (section 3, Figs 10-11).

The paper reports the largest CoM acceleration at 4-5 Hz, 1.45 m/s^2 unloaded and 1.6 m/s^2 loaded,
with a smaller 2-3 Hz peak when loaded, without stating the simulated duration, the FFT scaling or
the mount stiffness and damping. We print our values with every such choice stated.

Run: ``python benchmarks/paper_peaks.py`` (exit status 1 if the unloaded peak leaves 4-5 Hz).
"""

from __future__ import annotations

from pathlib import Path

import yaml

from forkride.evaluate import ride as evaluate_ride
from forkride.ride import paper


def run_load_case(vehicle, case, front, rear, road, analysis):
    """simulate -> evaluate, as the ride job does."""
    return evaluate_ride.evaluate(paper.simulate(vehicle, case, front, rear, road, analysis), case)

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
PAPER = {"unloaded": 1.45, "loaded": 1.6}
PAPER_BAND_HZ = (4.0, 5.0)


def main() -> int:
    v = CFG["vehicle"]
    print("Body CoM vertical acceleration spectrum, reference tires (paper Table 1), road Eq. 16")
    print(f"mount k {v['mount']['k_front_n_per_m']:.3g}/{v['mount']['k_rear_n_per_m']:.3g} N/m, "
          f"c {v['mount']['c_front_n_s_per_m']:.3g}/{v['mount']['c_rear_n_s_per_m']:.3g} N s/m, "
          f"wheelbase {v['wheelbase_m']} m, {CFG['road']['harmonics']} harmonics")
    print(f"scaling: {evaluate_ride.SPECTRUM_SCALING}")
    variants = [
        ("steady_state", CFG["analysis"]["duration_s"], False),
        ("from_rest", CFG["analysis"]["duration_s"], False),
        ("from_rest", 10.0, False),
        ("steady_state", CFG["analysis"]["duration_s"], True),
    ]
    hdr = (f"{'case':9s} {'solver':12s} {'mount':6s} {'T s':>5s} {'peak Hz':>8s} {'peak m/s2':>9s} "
           f"{'4-5 Hz peak':>11s} {'2-3 Hz':>6s} {'exact line peak':>15s} {'paper':>6s}")
    print(hdr)
    ok = True
    for case in ("unloaded", "loaded"):
        modes = {}
        for solver, T, rigid in variants:
            analysis = {**CFG["analysis"], "solver": solver, "duration_s": T, "rigid_mount": rigid}
            res = run_load_case(v, case, TIRES["front"], TIRES["rear"], CFG["road"], analysis)
            m = res["metrics"]
            spec = res["spectrum"]
            sel = (spec["f_hz"] >= 2.0) & (spec["f_hz"] <= 3.0)
            low = spec.loc[sel, "com_amplitude_m_s2"].max()
            print(f"{case:9s} {solver:12s} {'rigid' if rigid else 'config':6s} {T:5.0f} {m['com_peak_hz']:8.2f} "
                  f"{m['com_peak_m_s2']:9.3f} {m['com_band_peak_m_s2']:6.3f}@{m['com_band_peak_hz']:.2f} "
                  f"{low:6.3f} {m['com_line_peak_m_s2']:8.3f}@{m['com_line_peak_hz']:.2f} {PAPER[case]:6.2f}")
            modes["rigid" if rigid else "config"] = m["natural_frequencies_hz"][:2]
            if case == "unloaded" and solver == "steady_state" and not rigid:
                ok &= PAPER_BAND_HZ[0] <= m["com_peak_hz"] <= PAPER_BAND_HZ[1]
        nat = "; ".join(f"{k} {', '.join(f'{f:.2f}' for f in v)}" for k, v in modes.items())
        print(f"{'':9s} body modes (Hz): {nat}. Eq. 16 is periodic: lines at 1.15 n Hz")
    print("road model (steady state, 20 s): eq16 as printed | pulse from the config geometry "
          "(25 mm at 0.92 m/s: duty 0.0313) | rolling rigid wheels over the real bar")
    for case in ("unloaded", "loaded"):
        row = []
        for model in ("eq16", "pulse", "rolling"):
            res = run_load_case(v, case, TIRES["front"], TIRES["rear"], {**CFG["road"], "model": model},
                                     CFG["analysis"])
            m = res["metrics"]
            row.append(f"{model} {m['com_peak_m_s2']:.3f}@{m['com_peak_hz']:.2f} Hz, seat a_w {m['a_w_m_s2']:.3f}")
        print(f"  {case:9s} " + " | ".join(row))
    print(f"unloaded peak in the paper's 4-5 Hz band: {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
