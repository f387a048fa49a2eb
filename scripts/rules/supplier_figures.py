"""Rule supplier_figures: one supplier's drop-test overlays and ride figures, from the result tables.

One job per supplier draws what its fit and ride jobs computed, so those numerical jobs never load
the plotting stack.
"""

import pandas as pd

from forkride.report import figures
from forkride.pipeline.jsonio import read_json
from forkride.pipeline.stages import configure_logging


def read_table(path) -> pd.DataFrame:
    """A result CSV; a skipped job's empty file reads as an empty frame."""
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()


configure_logging(snakemake.log[0])
inp, out, p = snakemake.input, snakemake.output, snakemake.params
supplier = p.supplier
for position, fit, trace in zip(p.positions, inp.get("fits", []), inp.get("traces", [])):
    figures.bounce_overlay(read_table(trace), out[f"bounce_{position}"], title=f"{supplier}: {position} tire drop test",
                           nrmse=read_json(fit)["validation"].get("nrmse"))
for case, ts, spec in zip(p.cases, inp.timeseries, inp.spectra):
    label = p.case_labels[case]
    figures.ride_time_history(read_table(ts), out[f"time_{case}"], title=f"{supplier}: body acceleration, {label}")
    figures.ride_spectrum(read_table(spec), out[f"spectrum_{case}"], title=f"{supplier}: acceleration spectrum, {label}",
                          band_hz=tuple(p.band_hz))
