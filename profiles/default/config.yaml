# Snakemake reads this workflow profile by default: a bare `snakemake` runs the study on 2 cores.
# (`--workflow-profile profiles/slurm` replaces it for a cluster run; see README.)
cores: 2
# A run killed mid-way (even with SIGKILL) starts again with a bare `snakemake`: outputs it left
# incomplete are re-made, and the lock the killed run left is cleared because its owner is gone (the
# Snakefile records the owner). Snakemake's lock stays on: a second run in the same folder is refused.
rerun-incomplete: true
# First contact: one progress line per finished job, not a block per job. `snakemake --quiet none
# --printshellcmds` (or -p) shows everything again.
quiet:
  - rules
  - host
  - reason
printshellcmds: false
