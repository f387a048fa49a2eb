# Snakemake reads this workflow profile by default: a bare `snakemake` runs the study on 2 cores.
# (`--workflow-profile profiles/slurm` replaces it for a cluster run; see README.)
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
