"""Study runner: evaluate batches of jobs in-process, in local processes, or on a Dask cluster.

A :class:`Job` is a picklable description (an :class:`EvaluatorSpec`, an overrides mapping and a
seed); :func:`run_job` runs one job anywhere and never raises for a failed design: a diverged
simulation, an exception or a NaN metric gives a :class:`JobResult` with ``status="failed"`` and
the reason, which studies treat as an infeasible design. Bad input (:class:`InputError`, e.g. a
parameter path that does not exist) is fatal and is raised again in the calling process, since
every other design would fail the same way.

Executors follow ``concurrent.futures`` (ARCHITECTURE style rule 9): :meth:`JobRunner.executor`
is a ``concurrent.futures.Executor`` (``InProcessExecutor``, ``ProcessPoolExecutor`` whose
workers are forked by a fork server that has imported the evaluators once,
:func:`process_context`, so numba and threads in the parent are never forked, or
``distributed.Client.get_executor()``). A worker that dies takes its jobs with it: the process
pool is rebuilt and the lost jobs resubmitted (at most ``max_attempts`` times per job); Dask
reschedules tasks of a lost worker itself and raises ``KilledWorker`` after repeated losses,
which is handled the same way. SLURM/PBS users start a scheduler and workers with
``dask scheduler --scheduler-file`` / ``dask worker --scheduler-file`` (see
``examples/slurm/``) or with ``dask-jobqueue`` and pass the address or the scheduler file.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import importlib
import math
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol

from bogie_cli.errors import InputError, SimulationDiverged

ExecutorKind = Literal["inprocess", "processes", "dask"]

#: Dask settings for compute-bound simulation workers. The nanny exports
#: MALLOC_TRIM_THRESHOLD_=65536 to its workers; setting it switches off glibc's dynamic mmap
#: threshold, so every array above 128 kB is a fresh mmap with page faults: measured here, a
#: model-A evaluation ran 33 % slower inside a Dask worker than in a plain process, and at parity
#: without it. The sampling profiler (a 10 ms timer thread) and the GIL monitor are off for the
#: same reason (GIL contention with the simulation). Apply with ``dask.config.set`` before a
#: LocalCluster starts, or as the environment variables of ``examples/slurm/`` for
#: ``dask worker`` processes.
DASK_WORKER_CONFIG = {
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.gil.enabled": False,
}


@dataclass(frozen=True)
class EvaluatorSpec:
    """What evaluates a job, as plain picklable data.

    Attributes
    ----------
    kind : {"scenario", "problem", "callable"}
        ``scenario``: ``bogie_cli.simulation.evaluate_scenario_metrics`` on the scenario file
        ``target``; ``problem``: the built-in analytic problem ``target``; ``callable``: the
        function ``"package.module:function"`` called as ``f(overrides, seed, **options)``.
    target : str
        Scenario path, problem name or ``module:function``.
    options : tuple of (str, Any)
        Scenario-level overrides (``scenario``) or keyword options (``problem``, ``callable``),
        stored as sorted pairs so the spec is hashable.
    """

    kind: Literal["scenario", "problem", "callable"]
    target: str
    options: tuple[tuple[str, Any], ...] = ()

    @classmethod
    def scenario(cls, path: str | Path, overrides: Mapping[str, Any] | None = None
                 ) -> EvaluatorSpec:
        """Spec evaluating the scenario file ``path`` with base ``overrides`` (SI units)."""
        return cls("scenario", str(path), tuple(sorted((overrides or {}).items())))

    @classmethod
    def problem(cls, name: str, **options: Any) -> EvaluatorSpec:
        """Spec evaluating the built-in problem ``name``."""
        return cls("problem", name, tuple(sorted(options.items())))

    @classmethod
    def function(cls, target: str, **options: Any) -> EvaluatorSpec:
        """Spec calling ``"module:function"`` with keyword ``options``."""
        return cls("callable", target, tuple(sorted(options.items())))


@dataclass(frozen=True)
class Job:
    """One evaluation: evaluator, design overrides (SI units) and seed.

    Attributes
    ----------
    evaluator : EvaluatorSpec
        What to run.
    overrides : dict
        Dotted-path parameter values of the design [SI].
    seed : int or None
        Seed of the evaluation (None: the scenario's own) [1].
    """

    evaluator: EvaluatorSpec
    overrides: dict[str, Any]
    seed: int | None = None


@dataclass
class JobResult:
    """Outcome of one job.

    Attributes
    ----------
    status : {"ok", "failed", "error"}
        ``failed`` for a design that diverged, raised or gave NaN; ``error`` for bad input
        (fatal for the study).
    metrics : dict
        Metric values by name (SI units); empty unless ``ok``.
    reason : str
        Why the job failed; empty when ``ok``.
    elapsed : float
        Wall time of the evaluation [s].
    cpu : float
        CPU time of the evaluation in the process that ran it (user + system; unlike the wall
        time, it does not grow with the machine's load) [s].
    attempts : int
        How many times the job was submitted (more than 1 after a worker died) [1].
    """

    status: str
    metrics: dict[str, float] = field(default_factory=dict)
    reason: str = ""
    elapsed: float = 0.0
    attempts: int = 1
    cpu: float = 0.0
    error_file: str | None = None
    error_field: str | None = None

    @property
    def ok(self) -> bool:
        """True when the evaluation succeeded."""
        return self.status == "ok"


def _resolve_callable(target: str) -> Callable[..., Mapping[str, float]]:
    module_name, _, function_name = target.partition(":")
    if not module_name or not function_name:
        raise InputError(f"evaluator '{target}' must have the form package.module:function.")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise InputError(f"cannot import evaluator module '{module_name}' ({error}).") from None
    function = getattr(module, function_name, None)
    if function is None:
        raise InputError(f"module '{module_name}' has no function '{function_name}'.")
    return function


def _evaluate(job: Job) -> Mapping[str, float]:
    spec = job.evaluator
    options = dict(spec.options)
    if spec.kind == "scenario":
        # Imported here so the runner works (and is tested) before the simulation layer exists,
        # and so workers import the engine only when they need it.
        from bogie_cli.simulation import evaluate_scenario_metrics

        return evaluate_scenario_metrics(spec.target, {**options, **job.overrides}, job.seed)
    if spec.kind == "problem":
        from bogie_cli.studies.problems import evaluate_problem

        return evaluate_problem(job.overrides, job.seed, name=spec.target, **options)
    if spec.kind == "callable":
        return _resolve_callable(spec.target)(job.overrides, job.seed, **options)
    raise InputError(f"unknown evaluator kind '{spec.kind}'.")


#: glibc malloc settings of a process that runs study evaluations [bytes]. Every model A
#: evaluation allocates and frees some 20 MB of histories (kernel outputs, their copies); with
#: glibc's dynamic thresholds the freed top of the heap is returned to the system each time
#: (trim threshold twice the largest freed block), so the next evaluation faults it in again:
#: 5000 minor page faults and about 17 ms of system time per 2 km evaluation (10 % of it),
#: measured. Blocks below the mmap threshold come from the heap, which keeps up to the trim
#: threshold of free memory at its top: 56 faults per evaluation.
MALLOC_MMAP_THRESHOLD = 256 * 1024**2
MALLOC_TRIM_THRESHOLD = 512 * 1024**2
_MALLOC_TUNED: bool | None = None


def tune_allocator() -> bool:
    """Keep freed memory in this process for the next evaluation (glibc ``mallopt``), once.

    Called by :func:`run_job` (so in-process, in local workers and on Dask workers alike).
    Skipped where glibc is not the allocator, where the user set ``MALLOC_MMAP_THRESHOLD_``
    or ``MALLOC_TRIM_THRESHOLD_`` (their choice stands) or with ``BOGIE_MALLOC=default``.
    The memory a study process holds then stays near its largest evaluation's instead of
    being returned between evaluations. Returns whether the settings are in force.
    """
    global _MALLOC_TUNED
    if _MALLOC_TUNED is not None:
        return _MALLOC_TUNED
    _MALLOC_TUNED = False
    if (not sys.platform.startswith("linux") or os.environ.get("BOGIE_MALLOC") == "default"
            or "MALLOC_MMAP_THRESHOLD_" in os.environ
            or "MALLOC_TRIM_THRESHOLD_" in os.environ):
        return False
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # not glibc (musl has no mallopt)
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    m_trim_threshold, m_mmap_threshold = -1, -3
    # An older glibc refuses an mmap threshold above 32 MB: the largest it accepts then.
    for threshold in (MALLOC_MMAP_THRESHOLD, 32 * 1024**2):
        if mallopt(m_mmap_threshold, threshold):
            break
    else:
        return False
    _MALLOC_TUNED = bool(mallopt(m_trim_threshold, MALLOC_TRIM_THRESHOLD))
    return _MALLOC_TUNED


def run_job(job: Job) -> JobResult:
    """Run one job and classify its outcome; never raises for a failing design.

    Parameters
    ----------
    job : Job
        The job to run.

    Returns
    -------
    JobResult
        ``ok`` with the metrics, ``failed`` (diverged, exception, NaN or non-numeric metric) with
        the reason, or ``error`` for bad input.
    """
    tune_allocator()
    start = time.perf_counter()
    cpu_start = time.process_time()
    try:
        raw = _evaluate(job)
        metrics = {str(key): float(value) for key, value in dict(raw).items()}
    except InputError as error:
        return JobResult("error", reason=error.message, elapsed=time.perf_counter() - start,
                         error_file=error.file, error_field=error.field)
    except SimulationDiverged as error:
        return JobResult("failed", reason=f"diverged: {error}",
                         elapsed=time.perf_counter() - start)
    except Exception as error:  # noqa: BLE001 - a failing design must not stop the study
        return JobResult("failed", reason=f"{type(error).__name__}: {error}",
                         elapsed=time.perf_counter() - start)
    elapsed = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    bad = sorted(key for key, value in metrics.items() if not math.isfinite(value))
    if bad:
        return JobResult("failed", reason=f"non-finite metrics: {', '.join(bad)}",
                         elapsed=elapsed, cpu=cpu)
    return JobResult("ok", metrics=metrics, elapsed=elapsed, cpu=cpu)


class InProcessExecutor(cf.Executor):
    """``concurrent.futures.Executor`` that runs each call at submission, in this process."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future:
        future: cf.Future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as error:  # noqa: BLE001 - delivered through the future
            future.set_exception(error)
        return future


#: Modules the fork server of the worker processes imports before it forks them.
WORKER_PRELOAD = ("bogie_cli.studies.worker_start",)
#: Environment the fork server of this process was started with (None: not started).
_FORKSERVER_ENVIRONMENT: dict[str, str] | None = None
#: Variables read when the preloaded modules are imported (numba's configuration, the thread
#: pools of numpy's BLAS, bogie's own, the interpreter's): a pool whose environment differs in
#: these from the fork server's cannot use it. Every other variable reaches the workers as it
#: is when the pool is made (:func:`_worker_initializer` applies the parent's environment).
_IMPORT_TIME_VARIABLES = ("NUMBA_", "BOGIE_", "PYTHON", "OMP_", "OPENBLAS_", "MKL_", "HDF5_")


def _import_time_environment() -> dict[str, str]:
    return {key: value for key, value in os.environ.items()
            if key.startswith(_IMPORT_TIME_VARIABLES)}


def process_context() -> multiprocessing.context.BaseContext:
    """Start method of the ``-j N`` worker processes: ``forkserver`` where it can serve.

    A spawned worker imports the evaluators and starts numba itself (about 1 s of CPU before
    its first design, per worker and per study). The fork server is a fresh interpreter that
    does this once (:mod:`bogie_cli.studies.worker_start`) and forks the workers from there;
    it is started at once, so its imports overlap the parent's own preparation. One fork server
    serves a process for its lifetime and keeps the environment it started with (numba, for
    one, reads ``NUMBA_CACHE_DIR`` when the kernels module is imported); a pool made after
    such a variable changed (:data:`_IMPORT_TIME_VARIABLES`; tests do) spawns its workers
    instead, as ``spawn`` is also used where ``forkserver`` does not exist.
    ``BOGIE_WORKER_START=spawn`` forces spawning.
    """
    global _FORKSERVER_ENVIRONMENT
    from multiprocessing import forkserver

    environment = _import_time_environment()
    if (environment.get("BOGIE_WORKER_START") == "spawn"
            or "forkserver" not in multiprocessing.get_all_start_methods()
            or not hasattr(getattr(forkserver, "_forkserver", None), "_forkserver_alive_fd")):
        return multiprocessing.get_context("spawn")
    if _FORKSERVER_ENVIRONMENT is None:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(list(WORKER_PRELOAD))
        forkserver.ensure_running()
        _FORKSERVER_ENVIRONMENT = environment
        return context
    if environment == _FORKSERVER_ENVIRONMENT:
        return multiprocessing.get_context("forkserver")
    return multiprocessing.get_context("spawn")


def _worker_initializer(cache_dir: str | None, parent: int | None = None,
                        forked: bool = False, environment: dict[str, str] | None = None) -> None:
    # A forked worker has the fork server's environment: it takes the study's, as a spawned
    # worker inherits it.
    if environment is not None:
        os.environ.clear()
        os.environ.update(environment)
    # Make sure numba's cache is shared with the parent so kernels compiled once are loaded,
    # not recompiled, by every worker.
    if cache_dir:
        os.environ.setdefault("NUMBA_CACHE_DIR", cache_dir)
    from bogie_cli.interrupts import die_with_parent, ignore_interrupts_in_worker

    # A parent killed outright (SIGKILL, out of memory) cannot stop its workers: the kernel
    # does, instead of leaving them to finish their jobs for nobody. Ctrl-C is the parent's.
    # A forked worker's parent is the fork server, which exits when the write ends of its
    # "alive" pipe are all closed: multiprocessing hands one to every child it forks (so that
    # they could start processes of their own), which would keep the server, and with it this
    # worker, alive after the study's death. A worker starts no processes: it closes its end,
    # and the study's own end is then the last one, so the signal follows the study's death.
    if forked:
        from multiprocessing import forkserver

        server = forkserver._forkserver
        alive = getattr(server, "_forkserver_alive_fd", None)
        if alive is not None:
            with contextlib.suppress(OSError):
                os.close(alive)
            server._forkserver_alive_fd = None
    die_with_parent(None if forked else parent)
    if forked and parent is not None:
        try:
            os.kill(parent, 0)
        except ProcessLookupError:  # the study died before the signal was armed
            os._exit(1)
        except OSError:
            pass
    ignore_interrupts_in_worker()


def _stop_pool(executor: cf.Executor) -> None:
    """Stop a process pool now: cancel its queued jobs and terminate its running workers.

    ``shutdown(wait=True)`` would let every worker finish its current simulation first (half a
    minute of orphaned work after a killed ``optimize -j 2``).
    """
    # Snapshot first: the pool's manager thread drops its table once it sees the shutdown.
    processes = list((getattr(executor, "_processes", None) or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            with contextlib.suppress(OSError, ValueError):
                process.terminate()
    for process in processes:
        with contextlib.suppress(OSError, ValueError, AssertionError):
            process.join(timeout=5.0)
            if process.is_alive():
                process.kill()
                process.join(timeout=5.0)


def _warm_worker(seconds: float) -> int:
    # Import the evaluators (numpy, numba cache) and hold the worker long enough that the pool
    # starts every worker instead of reusing the first one.
    import bogie_cli.studies.problems  # noqa: F401

    time.sleep(seconds)
    return os.getpid()


class JobRunner:
    """Evaluate batches of jobs on one executor, resubmitting jobs lost with a dead worker.

    Parameters
    ----------
    kind : {"inprocess", "processes", "dask"}
        Executor kind.
    workers : int
        Worker processes for ``processes`` [1].
    scheduler : str, optional
        Dask scheduler address (``tcp://host:8786``) for ``dask``.
    scheduler_file : str or Path, optional
        Dask scheduler file (written by ``dask scheduler --scheduler-file``) for ``dask``.
    client : distributed.Client, optional
        An existing Dask client (e.g. on a ``LocalCluster``) for ``dask``; not closed here.
    max_attempts : int
        Submissions of a job before it is recorded as failed because its worker died [1].
    """

    def __init__(
        self,
        kind: ExecutorKind = "inprocess",
        workers: int = 1,
        scheduler: str | None = None,
        scheduler_file: str | Path | None = None,
        client: Any = None,
        max_attempts: int = 3,
    ):
        if kind not in ("inprocess", "processes", "dask"):
            raise InputError(f"executor must be inprocess, processes or dask, got '{kind}'.")
        if workers < 1:
            raise InputError(f"the number of workers must be at least 1, got {workers}.",
                             field="-j")
        self.kind = kind
        self.workers = int(workers)
        self.max_attempts = int(max_attempts)
        self._scheduler = scheduler
        self._scheduler_file = None if scheduler_file is None else str(scheduler_file)
        self._client = client
        self._own_client = False
        self._executor: cf.Executor | None = None
        self._start_method: str | None = None
        self.resubmitted = 0

    @property
    def executor(self) -> cf.Executor:
        """The ``concurrent.futures.Executor`` jobs are submitted to (created on first use)."""
        if self._executor is None:
            self._executor = self._make_executor()
        return self._executor

    def _make_executor(self) -> cf.Executor:
        if self.kind == "inprocess":
            return InProcessExecutor()
        if self.kind == "processes":
            context = process_context()
            self._start_method = context.get_start_method()
            forked = self._start_method == "forkserver"
            return cf.ProcessPoolExecutor(
                max_workers=self.workers,
                mp_context=context,
                initializer=_worker_initializer,
                initargs=(os.environ.get("NUMBA_CACHE_DIR"), os.getpid(), forked,
                          dict(os.environ) if forked else None),
            )
        return self._dask_client().get_executor(pure=False)

    def _dask_client(self) -> Any:
        if self._client is None:
            try:
                from distributed import Client
            except ImportError:  # the cluster stack is the optional extra bogie[cluster]
                raise InputError(
                    "--scheduler/--scheduler-file run on a Dask cluster, which needs the "
                    "optional cluster packages (dask, distributed): install them with "
                    "pip install 'bogie[cluster]' (make setup does), or run on this machine "
                    "with -j N instead.", field="scheduler") from None
            if self._scheduler_file is not None:
                if not Path(self._scheduler_file).exists():
                    raise InputError("the Dask scheduler file does not exist.",
                                     file=self._scheduler_file, field="--scheduler-file")
                self._client = Client(scheduler_file=self._scheduler_file, timeout="30s")
            elif self._scheduler is not None:
                try:
                    self._client = Client(self._scheduler, timeout="30s")
                except OSError as error:
                    raise InputError(
                        f"cannot connect to the Dask scheduler at {self._scheduler} ({error}).",
                        field="--scheduler",
                    ) from None
            else:
                raise InputError("the dask executor needs --scheduler or --scheduler-file.")
            self._own_client = True
        return self._client

    def warm_up(self, seconds: float = 0.5) -> int:
        """Start every worker and import the evaluators; returns how many distinct workers ran.

        Parameters
        ----------
        seconds : float
            Time each warm-up task holds its worker [s].
        """
        count = self.workers
        if self.kind == "dask":
            info = self._dask_client().scheduler_info()
            count = max(1, len(info.get("workers", {})))
        futures = [self.executor.submit(_warm_worker, seconds) for _ in range(count)]
        return len({f.result() for f in futures})

    def describe(self) -> str:
        """One-line description of the executor, for provenance."""
        if self.kind == "processes":
            return f"processes ({self.workers} workers, {self._start_method or 'not started'})"
        if self.kind == "dask":
            where = self._scheduler or self._scheduler_file or "client"
            return f"dask ({where})"
        return "inprocess"

    def evaluate(
        self,
        jobs: Sequence[Job],
        on_result: Callable[[int, JobResult], None] | None = None,
    ) -> list[JobResult]:
        """Evaluate ``jobs``; results come back in job order whatever the completion order.

        Parameters
        ----------
        jobs : sequence of Job
            The batch.
        on_result : callable, optional
            ``on_result(index, result)`` called in this process as each job completes (progress,
            incremental archiving).

        Raises
        ------
        InputError
            If a job reports bad input (fatal: every design would fail the same way).
        """
        if self.kind == "inprocess":
            return self._evaluate(jobs, on_result)
        from bogie_cli.interrupts import cleanup_on_signals

        # The main process only waits here: SIGTERM unwinds at once, and the workers are
        # stopped instead of finishing their jobs (also on a fatal InputError).
        with cleanup_on_signals():
            try:
                return self._evaluate(jobs, on_result)
            except BaseException:
                self.abort()
                raise

    def abort(self) -> None:
        """Stop the workers now (queued jobs cancelled, running ones terminated)."""
        if self._executor is not None and self.kind == "processes":
            executor, self._executor = self._executor, None
            _stop_pool(executor)

    def _evaluate(
        self,
        jobs: Sequence[Job],
        on_result: Callable[[int, JobResult], None] | None,
    ) -> list[JobResult]:
        reporter = _reporter()
        if reporter is not None:
            reporter.add_jobs(len(jobs))
        results: list[JobResult | None] = [None] * len(jobs)
        attempts = [0] * len(jobs)
        pending = list(range(len(jobs)))
        last_error: BaseException | None = None
        while pending:
            futures: dict[cf.Future, int] = {}
            for index in pending:
                attempts[index] += 1
                futures[self.executor.submit(run_job, jobs[index])] = index
            lost: list[int] = []
            for future in cf.as_completed(futures):
                index = futures[future]
                try:
                    result = future.result()
                except (BrokenProcessPool, cf.CancelledError) as error:
                    lost.append(index)
                    last_error = error
                    continue
                except Exception as error:  # noqa: BLE001 - e.g. distributed.KilledWorker
                    if type(error).__name__ != "KilledWorker":
                        raise
                    lost.append(index)
                    last_error = error
                    continue
                result.attempts = attempts[index]
                if result.status == "error":
                    raise InputError(result.reason, file=result.error_file,
                                     field=result.error_field)
                results[index] = result
                if on_result is not None:
                    on_result(index, result)
                if reporter is not None:
                    reporter.job_done(result)
            if lost and self.kind == "processes":
                # A broken pool cannot be reused: shut it down and start a fresh one.
                broken, self._executor = self._executor, None
                if broken is not None:
                    broken.shutdown(wait=True, cancel_futures=True)
            pending = []
            for index in sorted(lost):
                if attempts[index] >= self.max_attempts:
                    result = JobResult(
                        "failed",
                        reason=f"worker died {attempts[index]} times running this job "
                        f"({type(last_error).__name__})",
                        attempts=attempts[index],
                    )
                    results[index] = result
                    if on_result is not None:
                        on_result(index, result)
                    if reporter is not None:
                        reporter.job_done(result)
                else:
                    pending.append(index)
                    self.resubmitted += 1
        return [r for r in results if r is not None]

    def close(self) -> None:
        """Shut the executor down (and the Dask client if this runner created it)."""
        if self._executor is not None and self.kind != "dask":
            self._executor.shutdown(wait=True)
        self._executor = None
        if self._own_client and self._client is not None:
            self._client.close()
            self._client = None
            self._own_client = False

    def __enter__(self) -> JobRunner:
        return self

    def __exit__(self, exc_type: object, *exc: object) -> None:
        if exc_type is not None:
            self.abort()
        self.close()


def make_runner(
    workers: int = 1,
    scheduler: str | None = None,
    scheduler_file: str | Path | None = None,
    client: Any = None,
) -> JobRunner:
    """Runner for the CLI options: ``-j 1`` in-process, ``-j N`` processes, a scheduler -> Dask."""
    if scheduler is not None and scheduler_file is not None:
        raise InputError("give either --scheduler or --scheduler-file, not both.",
                         field="--scheduler")
    if scheduler is not None or scheduler_file is not None or client is not None:
        return JobRunner("dask", scheduler=scheduler, scheduler_file=scheduler_file,
                         client=client)
    if workers > 1:
        return JobRunner("processes", workers=workers)
    return JobRunner("inprocess", workers=1)


class ProgressReporter(Protocol):
    """What :meth:`JobRunner.evaluate` tells a progress display (the CLI's rich bar or plain
    log lines; library code never draws anything itself).

    ``add_jobs(count)`` is called when a batch of ``count`` jobs is submitted, ``job_done(result)``
    in this process as each job of it ends (failed ones included, retried ones once).
    """

    def add_jobs(self, count: int) -> None:
        """A batch of ``count`` more jobs was submitted."""

    def job_done(self, result: JobResult) -> None:
        """One job ended (``result.status`` is "ok" or "failed")."""


_REPORTERS: list[ProgressReporter] = []


@contextlib.contextmanager
def reporting_progress(reporter: ProgressReporter | None) -> Any:
    """Send the progress of every :meth:`JobRunner.evaluate` in this block to ``reporter``.

    A context rather than an argument so that studies which create their runner themselves
    (``gsa_files.run_study``) report too, without a progress parameter in every signature.
    ``None`` reports nothing.
    """
    if reporter is None:
        yield None
        return
    _REPORTERS.append(reporter)
    try:
        yield reporter
    finally:
        _REPORTERS.remove(reporter)


def _reporter() -> ProgressReporter | None:
    return _REPORTERS[-1] if _REPORTERS else None


class ProgressLine:
    """One-line progress display on stderr, redrawn in place; silent when not a TTY.

    Parameters
    ----------
    enabled : bool or None
        Force on/off; None: on when stderr is a terminal.
    """

    def __init__(self, enabled: bool | None = None):
        self.enabled = sys.stderr.isatty() if enabled is None else bool(enabled)
        self._last = 0.0
        self._width = 0

    def update(self, text: str, force: bool = False) -> None:
        """Redraw the line (at most 10 times a second unless ``force``)."""
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.1:
            return
        self._last = now
        padding = max(0, self._width - len(text))
        sys.stderr.write("\r" + text + " " * padding)
        sys.stderr.flush()
        self._width = len(text)

    def close(self) -> None:
        """End the line."""
        if self.enabled and self._width:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self._width = 0
