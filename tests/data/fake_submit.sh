#!/usr/bin/env bash
# Stands in for a batch scheduler's submit command (sbatch, qsub): runs the job script in the
# background, detached, and prints a job id, as snakemake-executor-plugin-cluster-generic expects.
# With FAKE_SUBMIT_LOG set, appends one line per submission (the job script) to that file.
jobscript="${!#}"
if [[ -n "${FAKE_SUBMIT_LOG:-}" ]]; then
    echo "$jobscript" >>"$FAKE_SUBMIT_LOG"
fi
nohup bash "$jobscript" >"$jobscript.out" 2>&1 </dev/null &
echo "$!"
