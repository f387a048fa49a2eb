# Snakemake reads this workflow profile by default: a bare `snakemake` runs the study on 2 cores.
cores: 2
# A run killed mid-way (even with SIGKILL) starts again with a bare `snakemake`: outputs it left
# incomplete are re-made, and no directory lock is left to clear. Do not start two runs in one
# folder at the same time.
rerun-incomplete: true
nolock: true
