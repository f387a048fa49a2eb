# Stage 1: supplier manifests and tire identification (paper section 2, Eq. 1-7).


rule manifest:
    input:
        manifest=manifest_input,
        schema=SUPPLIER_SCHEMA,
    output:
        "results/manifests/{supplier}.json",
    log:
        "logs/manifest/{supplier}.log",
    wildcard_constraints:
        supplier=SUPPLIER_ID,
    localrule: True
    conda:
        "../envs/forkride.yaml"
    params:
        **forkride_job(
            folder=lambda wc: str(RAW / wc.supplier),
            max_file_bytes=MAX_FILE_BYTES,
        ),
    shell:
        run_script("../../scripts/rules/manifest.py")


rule fit_tire:
    input:
        manifest="results/manifests/{supplier}.json",
        exports=position_exports,
    output:
        fit="results/fits/{supplier}/{position}.json",
        trace="results/fits/{supplier}/{position}_bounce.csv",
        law="results/fits/{supplier}/{position}_law.csv",
    log:
        "logs/fit/{supplier}/{position}.log",
    benchmark:
        "results/benchmarks/fit/{supplier}/{position}.tsv"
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
            reference_tires=STUDY.reference_tires.as_dict(),
            protocol=STUDY.protocol.as_dict(),
            vehicle=STUDY.vehicle.as_dict(),
            max_file_bytes=MAX_FILE_BYTES,
            strict=STRICT,
        ),
    shell:
        run_script("../../scripts/rules/fit_tire.py")
