"""Rule figures: the comparison figures of the report (spectra overlay, a_w, k x c map, sweeps)."""

from pathlib import Path

from forkride.report import figures
from forkride.pipeline.jsonio import read_json, read_table
from forkride.pipeline.stages import configure_logging


configure_logging(snakemake.log[0])
inp, out, p = snakemake.input, snakemake.output, snakemake.params
cases = list(p.cases)  # in report order
spectra = {case: {} for case in cases}
for f in inp.spectra:
    path = Path(f)
    case = path.name.removesuffix("_spectrum.csv")
    if case in spectra:
        spectra[case][path.parent.name] = read_table(path)
outputs = {"aw_by_supplier": out.aw, "kc_map": out.kc_map, "parametric_stiffness": out.stiffness,
           "parametric_damping": out.damping}
for f in out.overlays:
    outputs[f"spectra_{Path(f).stem.removeprefix('spectra_overlay_')}"] = f
figures.comparison_figures(
    comparison=read_table(inp.comparison), parametric=read_json(inp.parametric),
    stiffness=read_table(inp.stiffness), damping=read_table(inp.damping), spectra=spectra, outputs=outputs,
    case_labels={c: p.case_labels[c] for c in cases},  # in report order
    band_hz=tuple(p.band_hz))
