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
        **forkride_job(
            reference_tires=STUDY.reference_tires.as_dict(),
        ),
    shell:
        run_script("../../scripts/rules/reference_fit.py")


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
        **forkride_job(
            vehicle=STUDY.vehicle.as_dict(),
            road=STUDY.road.as_dict(),
            analysis=STUDY.analysis.as_dict(),
        ),
    shell:
        run_script("../../scripts/rules/ride.py")


# The figures of one supplier's fits and rides: one job per supplier draws them from the tables, so
# the numerical jobs above never import the plotting stack (a fresh interpreter per job). The reference
# pseudo-supplier has rides but no drop tests.
RIDE_FIGURES = {
    supplier: {
        f"{kind}_{case}": report(
            f"results/ride/{supplier}/{case}_{kind}.svg",
            caption=f"../report/{kind}.rst",
            category="Ride simulation",
            labels={
                "supplier": supplier,
                "case": case,
                "figure": {"time": "time history", "spectrum": "spectrum"}[kind],
            },
        )
        for case in CASES
        for kind in ("time", "spectrum")
    }
    for supplier in ("{supplier}", REFERENCE)
}


rule supplier_figures:
    input:
        fits=expand("results/fits/{{supplier}}/{position}.json", position=POSITIONS),
        traces=expand(
            "results/fits/{{supplier}}/{position}_bounce.csv", position=POSITIONS
        ),
        laws=expand("results/fits/{{supplier}}/{position}_law.csv", position=POSITIONS),
        timeseries=expand("results/ride/{{supplier}}/{case}_timeseries.csv", case=CASES),
        spectra=expand("results/ride/{{supplier}}/{case}_spectrum.csv", case=CASES),
    output:
        **{
            f"bounce_{position}": report(
                f"results/fits/{{supplier}}/{position}_bounce.svg",
                caption="../report/bounce.rst",
                category="Tire identification",
                labels={"supplier": "{supplier}", "position": position},
            )
            for position in POSITIONS
        },
        **{
            f"law_{position}": report(
                f"results/fits/{{supplier}}/{position}_law.svg",
                caption="../report/law.rst",
                category="Tire identification",
                labels={"supplier": "{supplier}", "position": position},
            )
            for position in POSITIONS
        },
        **RIDE_FIGURES["{supplier}"],
    log:
        "logs/figures/{supplier}.log",
    wildcard_constraints:
        supplier=SUPPLIER_ID,
    group:
        "supplier"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        **forkride_job(
            supplier=lambda wc: wc.supplier,
            positions=POSITIONS,
            cases=CASES,
            case_labels=CASE_LABELS,
            band_hz=list(STUDY.analysis.comfort_band_hz),
        ),
    shell:
        run_script("../../scripts/rules/supplier_figures.py")


rule reference_figures:
    input:
        timeseries=expand(
            "results/ride/{supplier}/{case}_timeseries.csv",
            supplier=REFERENCE,
            case=CASES,
        ),
        spectra=expand(
            "results/ride/{supplier}/{case}_spectrum.csv",
            supplier=REFERENCE,
            case=CASES,
        ),
    output:
        **RIDE_FIGURES[REFERENCE],
    log:
        f"logs/figures/{REFERENCE}.log",
    group:
        "supplier"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        **forkride_job(
            supplier=REFERENCE,
            positions=[],
            cases=CASES,
            case_labels=CASE_LABELS,
            band_hz=list(STUDY.analysis.comfort_band_hz),
        ),
    shell:
        run_script("../../scripts/rules/supplier_figures.py")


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
        **forkride_job(
            vehicle=STUDY.vehicle.as_dict(),
            reference_tires=STUDY.reference_tires.as_dict(),
            road=STUDY.road.as_dict(),
            analysis=STUDY.analysis.as_dict(),
            parametric=STUDY.parametric.as_dict(),
        ),
    shell:
        run_script("../../scripts/rules/parametric.py")
