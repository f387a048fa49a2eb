# Stage 2b: the ranking model. Tires that can only push, a finite test track from rest over a range of
# speeds, and each tire's uncertainty carried by a seeded Monte Carlo (one job per supplier).


rule robust:
    input:
        front="results/fits/{supplier}/front.json",
        rear="results/fits/{supplier}/rear.json",
        truck=truck_calibration_input(),
    output:
        "results/robust/{supplier}.json",
    log:
        "logs/robust/{supplier}.log",
    benchmark:
        "results/benchmarks/robust/{supplier}.tsv"
    # the longest jobs of a run: started first, the short ones fill the cores around them
    priority: 10
    # with a truck folder the ranking waits for the truck's calibration, which waits for its tires' fits:
    # the ranking's jobs then leave the suppliers' groups (a group may not depend on itself through another job)
    group:
        "supplier" if not HAS_TRUCK else "ranking"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        **forkride_job(
            vehicle=STUDY.vehicle.as_dict(),
            ranking=STUDY.ranking.as_dict(),
            rigid=STUDY.analysis.rigid_mount,
        ),
    shell:
        run_script("../../scripts/rules/robust.py")


rule robust_map:
    output:
        "results/parametric/robust_kc_map.json",
    log:
        "logs/robust_map.log",
    benchmark:
        "results/benchmarks/robust_map.tsv"
    priority: 10
    group:
        "summary"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        **forkride_job(
            vehicle=STUDY.vehicle.as_dict(),
            reference_tires=STUDY.reference_tires.as_dict(),
            ranking=STUDY.ranking.as_dict(),
            parametric=STUDY.parametric.as_dict(),
            rigid=STUDY.analysis.rigid_mount,
        ),
    shell:
        run_script("../../scripts/rules/robust_map.py")


rule robust_figures:
    input:
        comparison="results/comparison.json",
        table="results/comparison.csv",
        robust=expand(
            "results/robust/{supplier}.json", supplier=SUPPLIERS + [REFERENCE]
        ),
        kc_map="results/parametric/robust_kc_map.json",
    output:
        pairwise=report(
            "results/figures/pairwise_p_better.svg",
            caption="../report/pairwise_p_better.rst",
            category="Ranking",
        ),
        rank_probabilities=report(
            "results/figures/rank_probabilities.svg",
            caption="../report/rank_probabilities.rst",
            category="Ranking",
        ),
        aw_vs_speed=report(
            "results/figures/aw_vs_speed.svg",
            caption="../report/aw_vs_speed.rst",
            category="Ranking",
        ),
        kc_map=report(
            "results/figures/robust_kc_map.svg",
            caption="../report/robust_kc_map.rst",
            category="Ranking",
        ),
    log:
        "logs/robust_figures.log",
    group:
        "summary"
    conda:
        "../envs/forkride.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cases=CASES,
        case_labels=CASE_LABELS,
    script:
        "../../scripts/rules/robust_figures.py"
