#!/bin/bash
# Runs a locodyn study as a Slurm job array: every array task runs every N-th case (its shard)
# into its own folder, and a dependent job merges the shards into one study.
#
#   sbatch cases/study-slurm.sh                      # the `paper` study on 4 tasks
#   STUDY=cases/study-example.toml sbatch --array=0-7 cases/study-slurm.sh
#
# locodyn reads the shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (and _MIN, _STEP),
# so no --shard flag is needed; keep the --array range contiguous. --resume makes a resubmitted
# array redo only the cases that did not finish. Each case is single-threaded: one CPU per task,
# or give a task several CPUs and --jobs to match.
#SBATCH --job-name=locodyn-study
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=locodyn-study-%A_%a.log

set -euo pipefail
STUDY=${STUDY:-paper}
OUT=${OUT:-results/$(basename "${STUDY%.toml}")}
LOCODYN=${LOCODYN:-locodyn}

"$LOCODYN" study "$STUDY" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume --quiet

# The last task to start queues the merge, to run after every task of the array has ended.
if [ "$SLURM_ARRAY_TASK_ID" = "$SLURM_ARRAY_TASK_MAX" ]; then
    sbatch --dependency="afterany:$SLURM_ARRAY_JOB_ID" --job-name=locodyn-merge \
        --output="locodyn-merge-%j.log" \
        --wrap="$LOCODYN merge $OUT/shard-* --out $OUT/all"
fi
