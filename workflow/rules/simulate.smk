# Stage 2: half-car ride simulation, spectra and ISO 2631-1 metrics (paper section 3, Eq. 8-16).


rule reference_fit:
    output:
        fit="results/fits/_reference/{position}.json",
    log:
        "logs/fit/_reference/{position}.log",
    group:
        "supplier"
    localrule: True
    conda:
        "../envs/forkride.yaml"
    params:
        reference_tires=config["reference_tires"],
    script:
        "../../scripts/rules/reference_fit.py"


rule ride:
    input:
        front="results/fits/{supplier}/front.json",
        rear="results/fits/{supplier}/rear.json",
    output:
        ride="results/ride/{supplier}/{case}.json",
        timeseries="results/ride/{supplier}/{case}_timeseries.csv",
        spectrum="results/ride/{supplier}/{case}_spectrum.csv",
        third_octave="results/ride/{supplier}/{case}_thirdoctave.csv",
        psd="results/ride/{supplier}/{case}_psd.csv",
        time_figure=report(
            "results/ride/{supplier}/{case}_time.svg",
            caption="../report/time.rst",
            category="Ride simulation",
            labels={
                "supplier": "{supplier}",
                "case": "{case}",
                "figure": "time history",
            },
        ),
        spectrum_figure=report(
            "results/ride/{supplier}/{case}_spectrum.svg",
            caption="../report/spectrum.rst",
            category="Ride simulation",
            labels={"supplier": "{supplier}", "case": "{case}", "figure": "spectrum"},
        ),
    log:
        "logs/ride/{supplier}/{case}.log",
    benchmark:
        "results/benchmarks/ride/{supplier}/{case}.tsv"
    group:
        "supplier"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        vehicle=config["vehicle"],
        road=config["road"],
        analysis=config["analysis"],
    script:
        "../../scripts/rules/ride.py"


rule parametric:
    output:
        summary="results/parametric/parametric.json",
        stiffness="results/parametric/stiffness_sweep.csv",
        damping="results/parametric/damping_sweep.csv",
    log:
        "logs/parametric.log",
    benchmark:
        "results/benchmarks/parametric.tsv"
    group:
        "summary"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        vehicle=config["vehicle"],
        reference_tires=config["reference_tires"],
        road=config["road"],
        analysis=config["analysis"],
        parametric=config["parametric"],
    script:
        "../../scripts/rules/parametric.py"
