# One workstation:  snakemake --profile profiles/local
cores: 2
printshellcmds: false
rerun-incomplete: true
