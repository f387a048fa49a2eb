"""Rule ride: half-car simulation, spectra and ISO 2631-1 metrics for one supplier and load case."""

import pandas as pd

from forkride.report import figures
from forkride.pipeline.jsonio import read_json, write_csv, write_json
from forkride.pipeline.stages import configure_logging, ride_case

configure_logging(snakemake.log[0])
p, out, wc = snakemake.params, snakemake.output, snakemake.wildcards
fits = {"front": read_json(snakemake.input.front), "rear": read_json(snakemake.input.rear)}
res = ride_case(fits, wc.case, vehicle=p.vehicle, road=p.road, analysis=p.analysis, supplier=wc.supplier)
write_json(out.ride, res["record"], schema="forkride.ride")
label = p.vehicle["load_cases"][wc.case]["label"]
for key, path in (("timeseries", out.timeseries), ("spectrum", out.spectrum), ("third_octave", out.third_octave),
                  ("psd", out.psd)):
    write_csv(path, res[key] if res[key] is not None else pd.DataFrame())
empty = pd.DataFrame()
figures.ride_time_history(res["timeseries"] if res["timeseries"] is not None else empty, out.time_figure,
                        title=f"{wc.supplier}: body acceleration, {label}")
figures.ride_spectrum(res["spectrum"] if res["spectrum"] is not None else empty, out.spectrum_figure,
                    title=f"{wc.supplier}: acceleration spectrum, {label}",
                    band_hz=tuple(p.analysis["comfort_band_hz"]))
