# Run forkride on a SLURM cluster, from the folder that holds raw_data/ and config.yaml:
#   snakemake --workflow-profile profiles/slurm
# (--workflow-profile, not --profile: it replaces profiles/default, whose 2 local cores and short
# output are for a workstation; with --profile both would be merged.)
# Needs snakemake-executor-plugin-slurm: pip install -r requirements/cluster.txt (or '.[cluster]').
#
# Account and partition are yours to set, here or on the command line:
#   snakemake --workflow-profile profiles/slurm --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# Left out, the executor takes your default account (sacctmgr) and the cluster's default partition.
#
# Jobs declare threads, mem_mb and runtime (minutes) in the rules. Each supplier's fits and ride
# simulations run as one group job (`group: supplier`), the parametric study, figures and PDF as one
# more (`group: summary`); manifests, provenance and the comparison table are local rules. A study of
# N suppliers submits N + 2 jobs (the paper's reference tires count as one supplier); with a truck folder,
# whose calibration the ranking waits for, 2 N + 2 (docs/deployment.md).
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: false
default-resources:
  mem_mb: 1000
  runtime: 10
