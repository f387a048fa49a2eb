# Stage 1b: the truck as measured. The half-car's mounts and the driver's seat calibrated on the truck's
# test-track rides (truck_data: truck.yaml and its exports), on the tires of the supplier that the rides
# were driven on. Without a truck folder the configured vehicle is used and this stage is not in the DAG.

import yaml as _yaml

from forkride.truck.folder import truck_inputs as _truck_inputs

TRUCK_DIR = Path(STUDY.truck_data)
HAS_TRUCK = (TRUCK_DIR / "truck.yaml").is_file()
TRUCK_CALIBRATION = "results/truck/calibration.json"


def truck_tires():
    """The supplier id named by truck.yaml's ``tires`` (None where truck.yaml cannot say)."""
    try:
        return str(
            _yaml.safe_load((TRUCK_DIR / "truck.yaml").read_text(encoding="utf-8")).get(
                "tires"
            )
        )
    except Exception:
        return None


def truck_tires_problem():
    """Why the rides' tires cannot be used: their supplier is absent from raw_data or rejected."""
    s = truck_tires()
    if s is None:
        return ""  # the job reads truck.yaml and says what is wrong with it
    if s not in SUPPLIERS:
        return (
            f"{(TRUCK_DIR / 'truck.yaml').as_posix()}: tires: '{s}' names no supplier folder of "
            f"{RAW.as_posix()}: the rides' tires are unknown"
        )
    if isinstance(MANIFESTS.get(s), InputError):
        return f"{(TRUCK_DIR / 'truck.yaml').as_posix()}: tires: supplier '{s}' was rejected ({MANIFESTS[s]})"
    return ""


def truck_tire_fits():
    s = truck_tires()
    if s is None or truck_tires_problem():
        return []
    return expand(
        "results/fits/{supplier}/{position}.json", supplier=s, position=POSITIONS
    )


def truck_calibration_input(wildcards=None):
    """The calibration, for the jobs that use it (none without a truck folder)."""
    return [TRUCK_CALIBRATION] if HAS_TRUCK else []


if HAS_TRUCK:

    rule truck:
        input:
            folder=_truck_inputs(TRUCK_DIR),
            fits=truck_tire_fits(),
        output:
            calibration=TRUCK_CALIBRATION,
            series="results/truck/series.json",
        log:
            "logs/truck/calibration.log",
        benchmark:
            "results/benchmarks/truck/calibration.tsv"
        priority: 20
        conda:
            "../envs/forkride.yaml"
        threads: 1
        resources:
            mem_mb=2000,
            runtime=20,
        params:
            **forkride_job(
                folder=TRUCK_DIR.as_posix(),
                vehicle=STUDY.vehicle.as_dict(),
                ranking=STUDY.ranking.as_dict(),
                max_file_bytes=MAX_FILE_BYTES,
                tires_problem=truck_tires_problem(),
            ),
        shell:
            run_script("../../scripts/rules/truck.py")

    rule truck_figures:
        input:
            calibration=TRUCK_CALIBRATION,
            series="results/truck/series.json",
        output:
            rides="results/figures/truck_rides.svg",
            spectra="results/figures/truck_spectra.svg",
            transmissibility="results/figures/truck_transmissibility.svg",
        log:
            "logs/truck/figures.log",
        conda:
            "../envs/forkride.yaml"
        threads: 1
        resources:
            mem_mb=1000,
            runtime=10,
        script:
            "../../scripts/rules/truck_figures.py"


def truck_report_inputs():
    """What the report reads of the truck (none without a truck folder)."""
    if not HAS_TRUCK:
        return []
    return [TRUCK_CALIBRATION] + [
        f"results/figures/truck_{k}.svg"
        for k in ("rides", "spectra", "transmissibility")
    ]
