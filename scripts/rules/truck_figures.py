"""Rule truck_figures: the rides, their spectra and the seat's transmissibility of the truck's calibration."""

from forkride.pipeline.jsonio import read_json
from forkride.pipeline.stages import configure_logging
from forkride.report import truck_figures

configure_logging(snakemake.log[0])
inp, out = snakemake.input, snakemake.output
series, calibration = read_json(inp.series), read_json(inp.calibration)
truck_figures.rides(series, out.rides)
truck_figures.spectra(series, out.spectra)
truck_figures.transmissibility(series, calibration, out.transmissibility)
