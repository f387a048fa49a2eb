# Stage 3: one comparison table across suppliers and load cases, data quality, provenance, figures.


rule compare:
    input:
        manifests=expand("results/manifests/{supplier}.json", supplier=SUPPLIERS),
        fits=expand(
            "results/fits/{supplier}/{position}.json",
            supplier=SUPPLIERS + [REFERENCE],
            position=POSITIONS,
        ),
        rides=expand(
            "results/ride/{supplier}/{case}.json",
            supplier=SUPPLIERS + [REFERENCE],
            case=CASES,
        ),
        robust=expand(
            "results/robust/{supplier}.json", supplier=SUPPLIERS + [REFERENCE]
        ),
        truck=truck_calibration_input(),
    output:
        table=report(
            "results/comparison.csv",
            caption="../report/comparison.rst",
            category="Comparison",
        ),
        summary="results/comparison.json",
        quality="results/quality.json",
    log:
        "logs/compare.log",
    localrule: True
    conda:
        "../envs/forkride.yaml"
    params:
        refused_folders=REFUSED_FOLDERS,
        reference_name=STUDY.reference_tires.manufacturer,
        case_labels=CASE_LABELS,
        tie_probability=STUDY.ranking.tie_probability,
        cases=CASES,
        max_test_age_years=STUDY.max_test_age_years,
    script:
        "../../scripts/rules/compare.py"


rule provenance:
    input:
        exports=all_inputs(),
        config=workflow.configfiles,
    output:
        "results/provenance.json",
    log:
        "logs/provenance.log",
    localrule: True
    conda:
        "../envs/forkride.yaml"
    script:
        "../../scripts/rules/provenance.py"


rule figures:
    input:
        comparison="results/comparison.csv",
        parametric="results/parametric/parametric.json",
        stiffness="results/parametric/stiffness_sweep.csv",
        damping="results/parametric/damping_sweep.csv",
        spectra=expand(
            "results/ride/{supplier}/{case}_spectrum.csv",
            supplier=SUPPLIERS + [REFERENCE],
            case=CASES,
        ),
    output:
        overlays=report(
            expand("results/figures/spectra_overlay_{case}.svg", case=CASES),
            caption="../report/overlay.rst",
            category="Comparison",
        ),
        aw=report(
            "results/figures/aw_by_supplier.svg",
            caption="../report/aw.rst",
            category="Comparison",
        ),
        kc_map=report(
            "results/figures/kc_map.svg",
            caption="../report/kc_map.rst",
            category="Parametric study",
        ),
        stiffness=report(
            "results/figures/parametric_stiffness.svg",
            caption="../report/parametric.rst",
            category="Parametric study",
        ),
        damping=report(
            "results/figures/parametric_damping.svg",
            caption="../report/parametric.rst",
            category="Parametric study",
        ),
    log:
        "logs/figures.log",
    group:
        "summary"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cases=STUDY.vehicle.report_order,
        case_labels=CASE_LABELS,
        band_hz=list(STUDY.analysis.comfort_band_hz),
    script:
        "../../scripts/rules/figures.py"
