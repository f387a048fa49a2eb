"""Rule ride: half-car simulation, spectra and ISO 2631-1 metrics for one supplier and load case."""

from forkride.pipeline.jsonio import read_json, write_csv, write_json
from forkride.pipeline.stages import configure_logging, ride_case

configure_logging(snakemake.log[0])
p, out, wc = snakemake.params, snakemake.output, snakemake.wildcards
fits = {"front": read_json(snakemake.input.front), "rear": read_json(snakemake.input.rear)}
res = ride_case(fits, wc.case, vehicle=p.vehicle, road=p.road, analysis=p.analysis, supplier=wc.supplier)
write_json(out.ride, res["record"], schema="forkride.ride")
for key, path in (("timeseries", out.timeseries), ("spectrum", out.spectrum), ("third_octave", out.third_octave),
                  ("psd", out.psd)):
    write_csv(path, res[key] if res[key] is not None else {})
