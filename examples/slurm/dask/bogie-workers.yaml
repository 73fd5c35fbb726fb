# Dask settings for compute-bound bogie workers (same as bogie_cli.studies.runner.DASK_WORKER_CONFIG).
# The nanny's default MALLOC_TRIM_THRESHOLD_=65536 switches off glibc's dynamic mmap threshold:
# every numpy array above 128 kB becomes a fresh mmap, and a model-A evaluation ran a third slower
# inside a worker than in a plain process. The sampling profiler competes for the GIL.
# Used by optimize_dask.sbatch through DASK_CONFIG (environment variables cannot spell the
# upper-case key: Dask lower-cases them).
distributed:
  nanny:
    pre-spawn-environ:
      MALLOC_TRIM_THRESHOLD_: null
  worker:
    profile:
      enabled: false
