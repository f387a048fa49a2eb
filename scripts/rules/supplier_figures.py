"""Rule supplier_figures: one supplier's drop-test overlays, contact laws and ride figures, from the result tables.

One job per supplier draws what its fit and ride jobs computed, so those numerical jobs never load
the plotting stack.
"""

from forkride.report import supplier_figures as figures
from forkride.pipeline.jsonio import read_json, read_table
from forkride.pipeline.stages import configure_logging


configure_logging(snakemake.log[0])
inp, out, p = snakemake.input, snakemake.output, snakemake.params
supplier = p.supplier
for position, fit, trace, loops in zip(p.positions, inp.get("fits", []), inp.get("traces", []), inp.get("laws", [])):
    record = read_json(fit)
    figures.bounce_overlay(read_table(trace), out[f"bounce_{position}"], title=f"{supplier}: {position} tire drop test",
                           nrmse=record["validation"].get("nrmse"))
    figures.law_curves(record, read_table(loops), out[f"law_{position}"],
                       title=f"{supplier}: {position} tire force against compression and its rate")
for case, ts, spec in zip(p.cases, inp.timeseries, inp.spectra):
    label = p.case_labels[case]
    figures.ride_time_history(read_table(ts), out[f"time_{case}"], title=f"{supplier}: body acceleration, {label}")
    figures.ride_spectrum(read_table(spec), out[f"spectrum_{case}"], title=f"{supplier}: acceleration spectrum, {label}",
                          band_hz=tuple(p.band_hz))
