#!/bin/bash
# Runs a locodyn study as a Slurm job array: every array task runs every N-th case (its shard)
# into its own folder, and a dependent job merges the shards into one study.
#
#   sbatch cases/study-slurm.sh                      # the `paper` study on 4 tasks
#   STUDY=cases/study-example.toml sbatch --array=0-7 cases/study-slurm.sh
#   LOCODYN=/path/to/locodyn sbatch cases/study-slurm.sh
#
# locodyn reads the shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (and _MIN, _STEP),
# so no --shard flag is needed; keep the --array range contiguous. --resume makes a resubmitted
# array redo only the cases that did not finish. Each case is single-threaded: one CPU per task,
# or give a task several CPUs and --jobs to match.
#
# The binary: $LOCODYN if set, else `locodyn` on PATH, else target/release/locodyn of the
# repository this script lives in (build it with `cargo build --release -p locodyn-cli`).
# Progress: without a terminal locodyn writes a progress line (percent, elapsed, ETA) to stderr
# every few seconds, which lands in the task's log below.
#SBATCH --job-name=locodyn-study
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=locodyn-study-%A_%a.log

set -euo pipefail
STUDY=${STUDY:-paper}
OUT=${OUT:-results/$(basename "${STUDY%.toml}")}

# Slurm copies a batch script to a spool folder, so its own path is not the repository's:
# SLURM_SUBMIT_DIR (where sbatch ran) is tried as well.
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -z "${LOCODYN:-}" ]; then
    if command -v locodyn >/dev/null 2>&1; then
        LOCODYN=$(command -v locodyn)
    else
        for candidate in "$script_dir/../target/release/locodyn" \
            "${SLURM_SUBMIT_DIR:-.}/target/release/locodyn"; do
            if [ -x "$candidate" ]; then
                LOCODYN=$candidate
                break
            fi
        done
    fi
fi
if [ -z "${LOCODYN:-}" ] || ! [ -x "$(command -v "$LOCODYN" 2>/dev/null || echo "$LOCODYN")" ]; then
    echo "locodyn not found: put it on PATH, build target/release/locodyn in the repository" \
        "(cargo build --release -p locodyn-cli) and submit from there, or set LOCODYN=/path/to/locodyn" >&2
    exit 2
fi
echo "task ${SLURM_ARRAY_TASK_ID:-?} of job ${SLURM_ARRAY_JOB_ID:-?}: $LOCODYN study $STUDY -> $OUT" >&2

# The last task queues the merge before it runs its own shard, so the merge is queued whatever
# this task's exit status; afterany runs it once every task of the array has ended.
if [ "$SLURM_ARRAY_TASK_ID" = "$SLURM_ARRAY_TASK_MAX" ]; then
    sbatch --dependency="afterany:$SLURM_ARRAY_JOB_ID" --job-name=locodyn-merge \
        --output="locodyn-merge-%j.log" \
        --wrap="'$LOCODYN' merge $OUT/shard-* --out $OUT/all"
fi

"$LOCODYN" study "$STUDY" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
