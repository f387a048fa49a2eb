"""Time the PDF report: the demo suppliers (target <= 15 s) and 50 synthetic suppliers (<= 60 s).

Usage: python benchmarks/bench_report.py [RESULTS_DIR]

RESULTS_DIR defaults to ``results/`` of the repository when a pipeline run has produced it
(the demo suppliers); otherwise the three synthetic suppliers of the report tests stand in. The
50-supplier case uses the synthetic result files of ``tests/test_report.py``; its per-supplier
figures are copies of one supplier's (the figures are made by other rules, not timed here),
the comparison figures are drawn for all 50. Only rendering is timed.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from forkride.contracts import REFERENCE
from forkride.report import figures
from forkride.report import render  # noqa: E402
from test_report import SUPPLIERS, load_config, write_results  # noqa: E402

LIMIT_DEMO_S = 15.0
LIMIT_50_S = 60.0


def _render(results: Path, config: dict, out: Path) -> tuple[float, float, int]:
    """Wall-clock and CPU seconds of one render, and its page count (CPU time shows the cost
    when other jobs share the machine)."""
    from pypdf import PdfReader

    start, cpu = time.perf_counter(), time.process_time()
    render.render_report(results, config, out, template_dir=REPO / "workflow" / "templates")
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    return elapsed, cpu, len(PdfReader(out).pages)


def _fifty(root: Path) -> tuple[Path, dict]:
    small = root / "small"
    write_results(small, suppliers=SUPPLIERS[:1])
    suppliers = [(f"supplier-{i:02d}", f"Manufacturer {i:02d} Solid Tires", 0.40 + 0.006 * i,
                  0.37 + 0.0055 * ((i * 7) % 50)) for i in range(50)]
    big = root / "fifty"
    config = write_results(big, suppliers=suppliers, figures=False)
    sid = SUPPLIERS[0][0]
    for s, *_ in suppliers + [(REFERENCE,)]:
        for sub in ("fits", "ride"):
            for svg in (small / sub / sid).glob("*.svg"):
                if s == REFERENCE and sub == "fits":
                    continue
                shutil.copyfile(svg, big / sub / s / svg.name)
    # the comparison figures, for real: the tables read as the figures job reads them
    from forkride.pipeline import jsonio

    cases = list(config["vehicle"]["load_cases"])
    spectra = {c: {p.parent.name: jsonio.read_table(p) for p in sorted((big / "ride").glob(f"*/{c}_spectrum.csv"))}
               for c in cases}
    fig = big / "figures"
    figures.comparison_figures(
        comparison=jsonio.read_table(big / "comparison.csv"),
        parametric=jsonio.read_json(big / "parametric" / "parametric.json"),
        stiffness=jsonio.read_table(big / "parametric" / "stiffness_sweep.csv"),
        damping=jsonio.read_table(big / "parametric" / "damping_sweep.csv"), spectra=spectra,
        outputs={**{f"spectra_{c}": fig / f"spectra_overlay_{c}.svg" for c in cases},
                 **{n: fig / f"{n}.svg" for n in ("aw_by_supplier", "kc_map", "parametric_stiffness",
                                                  "parametric_damping")}},
        case_labels={c: config["vehicle"]["load_cases"][c]["label"] for c in cases})
    return big, config


def main(argv: list[str]) -> int:
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        demo = Path(argv[1]) if len(argv) > 1 else REPO / "results"
        if (demo / "comparison.json").is_file():
            with open(REPO / "config.yaml", encoding="utf-8") as fh:
                config = yaml.safe_load(fh)
            label = f"demo suppliers ({demo})"
        else:
            demo = tmp / "demo"
            config = write_results(demo)
            label = "3 synthetic suppliers (no pipeline results found)"
        elapsed, cpu, pages = _render(demo, config, tmp / "demo.pdf")
        ok &= elapsed <= LIMIT_DEMO_S
        print(f"report, {label}: {elapsed:.1f} s ({cpu:.1f} s CPU), {pages} pages (limit {LIMIT_DEMO_S:.0f} s)")

        big, config = _fifty(tmp)
        elapsed, cpu, pages = _render(big, config, tmp / "fifty.pdf")
        ok &= elapsed <= LIMIT_50_S
        print(f"report, 50 synthetic suppliers: {elapsed:.1f} s ({cpu:.1f} s CPU), {pages} pages "
              f"(limit {LIMIT_50_S:.0f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
