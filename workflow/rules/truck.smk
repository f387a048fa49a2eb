# Stage 1b: the truck as measured. The half-car's mounts and the driver's seat calibrated on the truck's
# test-track rides (truck_data: truck.yaml and its exports), on the tires of the supplier that the rides
# were driven on. Without a truck folder the configured vehicle is used and this stage is not in the DAG.

if HAS_TRUCK:

    rule truck:
        input:
            folder=truck_inputs(TRUCK_DIR),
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
        group:
            "summary"
        conda:
            "../envs/forkride.yaml"
        threads: 1
        resources:
            mem_mb=1000,
            runtime=10,
        script:
            "../../scripts/rules/truck_figures.py"
