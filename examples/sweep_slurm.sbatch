#!/bin/bash
# A sweep as a SLURM job array (docs/sweeps.md).
#
# Each array task runs every K-th point (`--shard I/K`, I = task id, K = number of tasks) into
# the same output directory; the merge job starts when all tasks have finished and writes
# results.csv and results.json. A task that is killed (time limit, pre-emption) is simply
# resubmitted: finished points are kept, and the sweep resumes where it stopped.
#
# Submit with the wrapper below (the merge depends on the array job id):
#
#   ARRAY=$(sbatch --parsable examples/sweep_slurm.sbatch examples/sweep_design_space.toml)
#   sbatch --dependency=afterok:$ARRAY --job-name=sweep-merge --ntasks=1 --cpus-per-task=1 \
#          --time=00:10:00 --wrap "flagella merge out/sweep/design_space"
#
# or run this script with MERGE=1 outside SLURM to do both submissions at once:
#
#   MERGE=1 bash examples/sweep_slurm.sbatch examples/sweep_design_space.toml
#
#SBATCH --job-name=flagella-sweep
#SBATCH --array=0-7                # K = 8 tasks, ids 0..7 (the shards are 0/8 .. 7/8)
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4          # threads per task (flagella reads SLURM_CPUS_PER_TASK)
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail
SWEEP=${1:?usage: sbatch sweep_slurm.sbatch SWEEP.toml [OUT_DIR]}
NAME=$(sed -n 's/^name *= *"\(.*\)".*/\1/p' "$SWEEP" | head -n 1)
OUT=${2:-out/sweep/$NAME}

if [[ "${MERGE:-0}" == "1" && -z "${SLURM_JOB_ID:-}" ]]; then
    # Submitter mode: the array, then the dependent merge.
    ARRAY=$(sbatch --parsable "$0" "$SWEEP" "$OUT")
    sbatch --dependency=afterok:"$ARRAY" --job-name=flagella-merge --ntasks=1 --cpus-per-task=1 \
        --time=00:10:00 --output=slurm-merge-%j.out --wrap "flagella merge $OUT"
    echo "submitted array $ARRAY and its merge into $OUT"
    exit 0
fi

# Array task. --shard could be omitted (it defaults from SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT); it is spelled out here for clarity. Likewise --threads.
flagella sweep "$SWEEP" --out "$OUT" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --threads "${SLURM_CPUS_PER_TASK:-1}"
