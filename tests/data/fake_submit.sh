#!/usr/bin/env bash
# Stands in for a batch scheduler's submit command (sbatch, qsub): runs the job script in the
# background, detached, and prints a job id, as snakemake-executor-plugin-cluster-generic expects.
jobscript="${!#}"
nohup bash "$jobscript" >"$jobscript.out" 2>&1 </dev/null &
echo "$!"
