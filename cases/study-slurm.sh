#!/bin/bash
# Runs a locodyn study as a Slurm job array: every array task runs every N-th case (its shard)
# into its own folder, and a dependent job merges the shards into one study.
#
#   sbatch cases/study-slurm.sh                      # the `paper` study on 4 tasks
#   STUDY=cases/study-example.toml sbatch --array=0-7 cases/study-slurm.sh
#   LOCODYN=/path/to/locodyn sbatch cases/study-slurm.sh
#   STUDY=speed sbatch --array=0-1 cases/study-slurm.sh --set run.duration_s=2
#
# Arguments after the script's name go to `locodyn study` (e.g. --set, --seeds, --full); give
# the same ones when you resubmit. STUDY (a preset or a study file) and OUT (default
# results/<study name>) are relative to the job's working folder (where sbatch ran, or --chdir).
#
# locodyn reads the shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (and _MIN, _STEP),
# so no --shard flag is needed; keep the --array range contiguous. --resume makes a resubmitted
# array redo only the cases that did not finish. Each case is single-threaded: one CPU per task,
# or give a task several CPUs and --jobs to match.
#
# The binary: $LOCODYN if set, else `locodyn` on PATH, else target/release/locodyn of the
# repository this script lives in (build it with `cargo build --release -p locodyn-cli`).
# Progress: without a terminal locodyn writes one line per finished case ([done/total], wall
# time, real-time factor) to stderr, which lands in the task's log below.
# The merge job's log is locodyn-merge-<job id>.log; it takes the array's partition and account.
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
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_JOB_ID:-}" ]; then
    echo "not a Slurm array task: submit with sbatch (the script asks for --array=0-3;" \
        "an --array range on the command line replaces it)" >&2
    exit 2
fi
echo "task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID: $LOCODYN study $STUDY -> $OUT" >&2

# The first task to start queues the merge, before it runs its own shard, so the merge is
# queued whatever any task's exit status, and even when later tasks are cancelled before they
# start; afterany runs it once every task of the array has ended. `mkdir` is atomic on the shared
# file system, so exactly one task per array job (and not its requeued tries) wins the marker
# folder. A failed sbatch (a site that does not allow submitting from compute nodes) is reported,
# the marker removed so that another task tries again, and the shard still runs.
mkdir -p "$OUT"
marker="$OUT/.merge-queued-$SLURM_ARRAY_JOB_ID"
if mkdir "$marker" 2>/dev/null; then
    printf -v merge_cmd '%q merge %q/shard-* --out %q' "$LOCODYN" "$OUT" "$OUT/all"
    merge_opts=(--dependency="afterany:$SLURM_ARRAY_JOB_ID" --job-name=locodyn-merge
        --output=locodyn-merge-%j.log --ntasks=1 --cpus-per-task=1 --mem=2G --time=00:30:00)
    [ -n "${SLURM_JOB_PARTITION:-}" ] && merge_opts+=(--partition="$SLURM_JOB_PARTITION")
    [ -n "${SLURM_JOB_ACCOUNT:-}" ] && merge_opts+=(--account="$SLURM_JOB_ACCOUNT")
    if merge_id=$(sbatch --parsable "${merge_opts[@]}" --wrap="$merge_cmd"); then
        echo "merge queued as job $merge_id (after the array): $merge_cmd" >&2
    else
        rmdir "$marker"
        echo "warning: could not queue the merge; once the array has ended run: $merge_cmd" >&2
    fi
fi

"$LOCODYN" study "$STUDY" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume "$@"
