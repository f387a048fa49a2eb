# Snakemake reads this workflow profile by default: a bare `snakemake` runs the study on 2 cores.
cores: 2
# A run killed mid-way leaves outputs marked incomplete; start again and they are re-made.
rerun-incomplete: true
