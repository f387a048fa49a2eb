# Run forkride on a SLURM cluster:  snakemake --profile profiles/slurm
# Needs snakemake-executor-plugin-slurm (pip install -e '.[cluster]'). Jobs declare threads, mem_mb and
# runtime (minutes) in the rules; set your account and partition below or with --default-resources.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
printshellcmds: true
default-resources:
  slurm_account: "your-account"
  slurm_partition: "standard"
  mem_mb: 1000
  runtime: 10
# The tiny aggregation rules are localrules and run on the submitting node.
