#!/bin/bash
# Run a bogie optimisation study on a SLURM allocation with a Dask cluster.
#
#   sbatch examples/slurm/optimize_dask.sbatch scenarios/studies/paper_a_dampers.yaml paper_a.h5
#
# One task runs the Dask scheduler, every other task a single-threaded Dask worker (the
# simulations are compiled numba kernels: one process per core, one thread per process), and the
# study driver runs on the first node and talks to the scheduler through the scheduler file.
# Re-submitting the same command after a time-out continues the study (--resume).
#SBATCH --job-name=bogie-optimize
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=bogie-optimize-%j.log

set -euo pipefail

STUDY=${1:?usage: sbatch optimize_dask.sbatch STUDY.yaml OUTPUT.h5}
OUTPUT=${2:?usage: sbatch optimize_dask.sbatch STUDY.yaml OUTPUT.h5}
# Activate the environment that has bogie installed (edit for your site).
source "${BOGIE_VENV:-$HOME/bogie/.venv}/bin/activate"

export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$SLURM_SUBMIT_DIR/.numba_cache}
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
# Compute-bound workers (bogie_cli.studies.runner.DASK_WORKER_CONFIG): the nanny's default
# MALLOC_TRIM_THRESHOLD_ makes every large numpy array a fresh mmap (a third slower here), and
# the sampling profiler competes for the GIL.
export DASK_CONFIG=${DASK_CONFIG:-$SLURM_SUBMIT_DIR/examples/slurm/dask}
SCHEDULER_FILE=$SLURM_SUBMIT_DIR/dask-scheduler-$SLURM_JOB_ID.json
rm -f "$SCHEDULER_FILE"

# Scheduler: one task on the first node.
srun --nodes=1 --ntasks=1 --cpus-per-task=1 --exclusive \
    dask scheduler --scheduler-file "$SCHEDULER_FILE" --no-dashboard &
while [ ! -s "$SCHEDULER_FILE" ]; do sleep 1; done

# Workers: every remaining task, one single-threaded worker each; they leave when the job ends.
NWORKERS=$((SLURM_NTASKS - 2))
srun --ntasks="$NWORKERS" --cpus-per-task=1 --exclusive \
    dask worker --scheduler-file "$SCHEDULER_FILE" --nthreads 1 --nworkers 1 \
    --memory-limit 3GB --local-directory "${TMPDIR:-/tmp}" --no-dashboard &

# Driver (light: pymoo and the HDF5 checkpoint); it waits for the workers as it submits.
RESUME=""
[ -f "$OUTPUT" ] && RESUME="--resume"
set +e
bogie optimize "$STUDY" -o "$OUTPUT" --scheduler-file "$SCHEDULER_FILE" --quiet $RESUME
status=$?
set -e

kill %1 %2 2>/dev/null || true
rm -f "$SCHEDULER_FILE"
exit $status
