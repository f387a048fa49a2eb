# Stage 4: the PDF comparison report (jinja2 HTML + CSS -> WeasyPrint).


rule report:
    input:
        comparison="results/comparison.json",
        table="results/comparison.csv",
        quality="results/quality.json",
        provenance="results/provenance.json",
        parametric="results/parametric/parametric.json",
        figures=rules.figures.output,
        robust_figures=rules.robust_figures.output,
        manifests=expand("results/manifests/{supplier}.json", supplier=SUPPLIERS),
        fit_records=expand(
            "results/fits/{supplier}/{position}.json",
            supplier=SUPPLIERS + [REFERENCE],
            position=POSITIONS,
        ),
        ride_records=expand(
            "results/ride/{supplier}/{case}.json",
            supplier=SUPPLIERS + [REFERENCE],
            case=CASES,
        ),
        robust=expand(
            "results/robust/{supplier}.json", supplier=SUPPLIERS + [REFERENCE]
        ),
        fits=expand(
            "results/fits/{supplier}/{position}_{kind}.svg",
            supplier=SUPPLIERS,
            position=POSITIONS,
            kind=["bounce", "law"],
        ),
        rides=expand(
            "results/ride/{supplier}/{case}_{kind}.svg",
            supplier=SUPPLIERS + [REFERENCE],
            case=CASES,
            kind=["time", "spectrum"],
        ),
        truck=truck_report_inputs(),
        template=workflow_file("../templates/report.html.j2"),
        stylesheet=workflow_file("../templates/report.css"),
    output:
        pdf=report(
            "reports/forkride-report.pdf",
            caption="../report/pdf.rst",
            category="Report",
        ),
    log:
        "logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    group:
        "summary"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        config=STUDY.as_dict(),
    script:
        "../../scripts/rules/render_report.py"
