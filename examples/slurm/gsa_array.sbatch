#!/bin/bash
# Run a bogie GSA study as a plain SLURM job array: no scheduler service, only files.
#
#   bogie gsa plan scenarios/studies/paper_d_suspension.yaml -o gsa_work/plan.h5
#   sbatch --array=0-31 examples/slurm/gsa_array.sbatch gsa_work 32   # 32 shards
#   # when every array task has finished (or use --dependency=afterok:<jobid> on a second job):
#   bogie gsa merge gsa_work/part_*.h5 -o gsa_work/runs.h5 --plan gsa_work/plan.h5
#   bogie gsa analyze gsa_work/runs.h5 -o paper_d.h5
#   bogie gsa top paper_d.h5 --k 5
#
# Array task I evaluates the plan rows with index % N == I (N = the second argument) into
# part_I.h5, rewriting that file atomically after every row. A task that is preempted or hits
# its time limit loses at most the row it was running: resubmit the same array (or only the
# missing indices with the same N, e.g. --array=3,17 ... gsa_work 32) and each task skips the
# rows already in its part file. N is an argument, not SLURM_ARRAY_TASK_COUNT, for that reason.
# `bogie gsa merge` refuses an incomplete set (it names the missing rows) and a set mixing plans.
# Set BOGIE_MAX_ROWS to time-box each task (it stops after that many new rows and can be rerun).
#SBATCH --job-name=bogie-gsa
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=bogie-gsa-%A_%a.log
#SBATCH --requeue

set -euo pipefail

WORK=${1:?usage: sbatch --array=0-(N-1) gsa_array.sbatch WORK_DIR N   (WORK_DIR/plan.h5 must exist)}
COUNT=${2:?usage: sbatch --array=0-(N-1) gsa_array.sbatch WORK_DIR N}
# Activate the environment that has bogie installed (edit for your site).
source "${BOGIE_VENV:-$HOME/bogie/.venv}/bin/activate"

export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$SLURM_SUBMIT_DIR/.numba_cache}
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

INDEX=${SLURM_ARRAY_TASK_ID:?submit with --array=0-(N-1)}
EXTRA=()
if [ -n "${BOGIE_MAX_ROWS:-}" ]; then
    EXTRA+=(--max-rows "$BOGIE_MAX_ROWS")
fi

bogie gsa run "$WORK/plan.h5" --shard "$INDEX/$COUNT" -o "$WORK/part_$INDEX.h5" "${EXTRA[@]}"
