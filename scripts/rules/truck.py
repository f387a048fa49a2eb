"""Rule truck: the half-car's mounts and the driver's seat calibrated on the truck's measured rides."""

from pathlib import Path

from forkride.pipeline.jsonio import write_json
from forkride.pipeline.stages import calibrate_truck, configure_logging

configure_logging(snakemake.log[0])
p = snakemake.params
folder = snakemake.input.folder
folder = Path(folder[0] if isinstance(folder, list) else folder).parent  # the folder of its truck.yaml
record = calibrate_truck(folder, list(snakemake.input.get("fits") or []), vehicle=p.vehicle, ranking=p.ranking,
                         max_file_bytes=p.max_file_bytes, tires_problem=p.tires_problem)
series = record.pop("series", {})
write_json(snakemake.output.calibration, record, schema="forkride.truck_calibration")
write_json(snakemake.output.series, series, schema="forkride.truck_series")
