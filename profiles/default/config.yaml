# Snakemake reads this workflow profile by default: a bare `snakemake` runs the study on 2 cores.
# (`--workflow-profile profiles/slurm` replaces it for a cluster run; see docs/deployment.md.)
cores: 2
# A run killed mid-way (even with SIGKILL) starts again with a bare `snakemake`: outputs it left
# incomplete are re-made, and the lock the killed run left is cleared because its owner is gone (the
# Snakefile records the owner). Snakemake's lock stays on: a second run in the same folder is refused.
rerun-incomplete: true
# First contact: a few progress lines per finished job, not a block of details per job;
# `snakemake --workflow-profile none --cores 2 --rerun-incomplete` shows every job's details again.
quiet:
  - rules
  - host
  - reason
printshellcmds: false
# Snakemake re-runs its job selection one timespan after every selection round, and each round that
# finds jobs waiting starts a further timer, so the rounds per second grow with the jobs finished
# (about 45,000 rounds, 230 s of Snakemake's CPU, on 50 suppliers at the default 100/1s). A 5 s
# timespan: about 16,000 rounds, 141 s. Jobs still start as soon as one finishes; a run ends at most
# 5 s after its last job.
max-jobs-per-timespan: 500/5s
