"""Throughput of the study runner: 1 worker vs 2 local processes vs a 2-worker Dask cluster.

Prints figures and ratios measured in the same run; asserts nothing (CONVENTIONS, Tests).

Targets (brief): 1000 model-A evaluations of 2 km in under 3 minutes on 2 cores; throughput
with 2 workers >= 1.7 x one worker; Dask overhead over local processes < 15 %.

The evaluator is ``bogie_cli.simulation.evaluate_scenario_metrics`` on ``scenarios/default.yaml``
when it runs; otherwise (or with ``--synthetic``) a compiled busy loop of fixed cost per
evaluation stands in for it, and every line says SYNTHETIC.

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/study_throughput.py \
        --evaluations 1000 --distance 2000
    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/study_throughput.py --synthetic \
        --evaluations 400 --synthetic-seconds 0.05

Issue 10 item 4 figures (model A only; each with its baseline from the same run):

* per-evaluation overhead outside the kernel (everything but ``kernels.integrate``), with the
  worker's reuse switched off (every design reads its files, synthesises its track and designs
  its filters, as before) and on (target: outside the kernel < 15 % of an evaluation);
* glibc's allocator in a study process: CPU, system time and minor page faults per
  evaluation with ``runner.tune_allocator`` (freed histories kept for the next evaluation) and
  without it (``BOGIE_MALLOC=default``, the baseline), fresh processes alternating;
* ``engine.simulate.run_batch`` (one compiled call for designs of one topology) against the same
  designs one by one, at one fixed time step (a batch shares its step), and whether the outputs
  are identical;
* study start-up: whole-process ``bogie sweep`` of a few short designs with 1 worker and with 2,
  start-up = wall time - designs x steady evaluation time / workers, contact cache cold (a fresh
  ``$BOGIE_CACHE_DIR``) and warm (target: < 1.5 s warm); with 2 workers both ways: spawned
  (``BOGIE_WORKER_START=spawn``, each worker imports and starts numba itself: the baseline) and
  forked by the fork server (``studies.runner.process_context``). CPU of the whole process tree
  (this process adopts the fork server as its subreaper to count it);
* the 2-worker speed-up from wall times and, since the machine is shared, from the median CPU
  time per evaluation in-process and in the workers (``JobResult.cpu``), with the load average.

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/study_throughput.py --evaluations 40 \
        --distance 2000 --no-dask   # quick
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bogie_cli.studies.runner import (  # noqa: E402
    DASK_WORKER_CONFIG,
    EvaluatorSpec,
    Job,
    JobRunner,
    run_job,
)


def _scenario_jobs(count: int, distance: float, seed: int) -> list[Job]:
    rng = np.random.default_rng(seed)
    # Lateral primary and secondary damping spread log-uniformly over the Paper A bounds.
    primary = 10 ** rng.uniform(np.log10(5e2), np.log10(5e4), count)
    secondary = 10 ** rng.uniform(np.log10(5e3), np.log10(1e5), count)
    spec = EvaluatorSpec.scenario(ROOT / "scenarios" / "default.yaml", {"distance": distance})
    return [Job(spec, {"vehicle.primary.lateral.damping": float(p),
                       "vehicle.secondary.lateral.damping": float(s)})
            for p, s in zip(primary, secondary, strict=True)]


def _synthetic_jobs(count: int, seconds: float, seed: int) -> list[Job]:
    from bogie_cli.studies.problems import _busy_loop

    _busy_loop(1000, 0.5)  # compile (or load from the cache) before timing
    start = time.perf_counter()
    _busy_loop(2_000_000, 0.5)
    per_iteration = (time.perf_counter() - start) / 2_000_000
    iterations = max(1000, int(seconds / per_iteration))
    rng = np.random.default_rng(seed)
    spec = EvaluatorSpec.function("bogie_cli.studies.problems:synthetic_workload",
                                  iterations=iterations)
    return [Job(spec, {"x1": float(a), "x2": float(b)}) for a, b in rng.random((count, 2))]


def _forget_reuse() -> None:
    """Clear what a worker keeps between designs (documents, tracks, filter designs)."""
    from bogie_cli import simulation
    from bogie_cli.post import filters
    from bogie_cli.studies import evaluate

    evaluate.clear()
    simulation._TRACKS.clear()
    filters._DESIGNS.clear()


def overhead_figures(jobs: list[Job], count: int) -> None:
    """Per-evaluation wall time and its part outside the compiled kernel, reuse off and on.

    Reuse off and on alternate design by design so that both see the same machine load.
    """
    from bogie_cli.engine import kernels

    kernel_time = [0.0]
    integrate = kernels.integrate

    def timed_integrate(*args, **kwargs):
        start = time.perf_counter()
        try:
            return integrate(*args, **kwargs)
        finally:
            kernel_time[0] += time.perf_counter() - start

    kernels.integrate = timed_integrate
    try:
        run_job(jobs[0])  # warm: numba cache, documents, track
        totals = {"off": [0.0, 0.0], "on": [0.0, 0.0]}
        same = True
        for job in jobs[1:count + 1]:
            results = {}
            for mode in ("off", "on"):
                if mode == "off":
                    _forget_reuse()
                kernel_time[0] = 0.0
                start = time.perf_counter()
                results[mode] = run_job(job)
                totals[mode][0] += time.perf_counter() - start
                totals[mode][1] += kernel_time[0]
            same = same and results["off"].metrics == results["on"].metrics
    finally:
        kernels.integrate = integrate
    n = max(1, min(count, len(jobs) - 1))
    print(f"per-evaluation cost in one process ({n} designs, reuse off/on alternating; reuse = "
          "scenario document, track and filter designs kept by the worker)")
    for mode, label in (("off", "reuse off (baseline)"), ("on", "reuse on")):
        total, kernel = totals[mode][0] / n, totals[mode][1] / n
        print(f"  {label:22s} {total:.3f} s per evaluation, kernel {kernel:.3f} s, outside the "
              f"kernel {total - kernel:.3f} s = {100 * (1 - kernel / total):.1f} % "
              f"(target < 15 %)")
    off, on = totals["off"][0], totals["on"][0]
    outside_off = totals["off"][0] - totals["off"][1]
    outside_on = totals["on"][0] - totals["on"][1]
    print(f"  reuse on / off: evaluation x{on / off:.3f}, outside the kernel "
          f"x{outside_on / outside_off:.3f}; metrics identical: {same}")


_ALLOCATOR_CHILD = """
import json, os, resource, sys, time
sys.path.insert(0, {root!r})
import numpy as np
sys.argv = ["bench"]
from bench.study_throughput import _scenario_jobs
from bogie_cli.studies.runner import run_job, tune_allocator
jobs = _scenario_jobs({count} + 2, {distance!r}, 3)
run_job(jobs[0]); run_job(jobs[1])
before = resource.getrusage(resource.RUSAGE_SELF)
cpu = [run_job(job).cpu for job in jobs[2:]]
after = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({{"cpu": float(np.median(cpu)), "tuned": tune_allocator(),
                  "sys": (after.ru_stime - before.ru_stime) / {count},
                  "faults": (after.ru_minflt - before.ru_minflt) / {count}}}))
"""


def allocator_figures(distance: float, count: int, rounds: int = 2) -> None:
    """Per-evaluation CPU with and without runner.tune_allocator, fresh processes alternating."""
    import json
    import os
    import subprocess

    code = _ALLOCATOR_CHILD.format(root=str(ROOT), count=count, distance=distance)
    found: dict[str, list[dict]] = {"default": [], "tuned": []}
    for _ in range(rounds):
        for label in ("default", "tuned"):
            environment = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
            environment.pop("BOGIE_MALLOC", None)
            if label == "default":
                environment["BOGIE_MALLOC"] = "default"
            done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                  env=environment, cwd=ROOT, check=True)
            found[label].append(json.loads(done.stdout.strip().splitlines()[-1]))
    print(f"allocator of a study process ({count} designs of {distance:g} m per process, "
          f"{rounds} fresh processes each, alternating; load average {_load()})")
    for label, text in (("default", "glibc defaults (baseline)"),
                        ("tuned", "runner.tune_allocator")):
        runs = found[label]
        print(f"  {text:26s} median CPU per evaluation "
              f"{1e3 * np.median([r['cpu'] for r in runs]):.1f} ms, system time "
              f"{1e3 * np.median([r['sys'] for r in runs]):.1f} ms, minor page faults "
              f"{np.median([r['faults'] for r in runs]):.0f} (settings in force: "
              f"{all(r['tuned'] for r in runs)})")
    ratio = (np.median([r["cpu"] for r in found["tuned"]])
             / np.median([r["cpu"] for r in found["default"]]))
    print(f"  tuned / default CPU per evaluation: x{ratio:.3f}")


def batch_figures(distance: float, count: int) -> None:
    """run_batch (one compiled call) against the same designs run one by one."""
    from bogie_cli import simulation
    from bogie_cli.engine.simulate import run_batch, run_simulation
    from bogie_cli.engine.step_size import automatic_time_step
    from bogie_cli.studies.evaluate import load_design

    scenario = ROOT / "scenarios" / "default.yaml"
    nominal = load_design(scenario, {"distance": distance})
    model, _ = simulation.build_model(nominal)
    config = nominal.config
    # One step for every design (a batch shares its step): the nominal design's automatic one.
    step = automatic_time_step(model, float(config.speed), float(config.solver.output_rate),
                               simulation.shortest_wavelength(config.track))
    rng = np.random.default_rng(2)
    loaded = [load_design(scenario, {"distance": distance, "solver.time_step": step,
                                     "vehicle.primary.lateral.damping": float(p)})
              for p in 10 ** rng.uniform(np.log10(5e2), np.log10(5e4), count)]
    models = [simulation.build_model(item)[0] for item in loaded]
    solver = loaded[0].config.solver

    def one_by_one():
        return [run_simulation(m, config.speed, config.run_duration, solver, start_distance=0.0,
                               on_divergence="return",
                               shortest_wavelength=simulation.shortest_wavelength(config.track))
                for m in models]

    def batch():
        return run_batch(models, config.speed, config.run_duration, solver, start_distance=0.0,
                         shortest_wavelength=simulation.shortest_wavelength(config.track))

    one_by_one(), batch()  # load the numba cache of both
    walls = {}
    outputs = {}
    for label, call in (("one by one", one_by_one), ("run_batch", batch)):
        start = time.perf_counter()
        outputs[label] = call()
        walls[label] = time.perf_counter() - start
    same = all(a.displacement.tobytes() == b.displacement.tobytes()
               and a.lateral_force.tobytes() == b.lateral_force.tobytes()
               for a, b in zip(outputs["one by one"], outputs["run_batch"], strict=True))
    print(f"engine.simulate.run_batch vs one run_simulation per design ({count} designs, "
          f"{distance:g} m, fixed step {step:.3g} s)")
    print(f"  one by one {walls['one by one']:.3f} s, run_batch {walls['run_batch']:.3f} s "
          f"(x{walls['run_batch'] / walls['one by one']:.3f}); outputs identical: {same}")


def _adopt_orphans() -> None:
    """Make this process the reaper of its orphaned descendants (Linux ``PR_SET_CHILD_SUBREAPER``).

    The fork server of ``-j N`` workers outlives the study process by a moment (it exits when
    the study's "alive" pipe closes) and is then nobody's child, so its CPU and its workers'
    would be missing from ``RUSAGE_CHILDREN``; as the subreaper this process reaps it and
    counts them (:func:`_reap_orphans`).
    """
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        pass


def _reap_orphans() -> None:
    import os

    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def startup_figures(designs: int, distance: float) -> None:
    """Whole-process bogie sweep: start-up = wall - designs x steady evaluation / workers."""
    import os
    import resource
    import subprocess
    import tempfile

    import h5py

    python = sys.executable
    _adopt_orphans()
    print(f"study start-up: whole-process `bogie sweep` of {designs} designs of {distance:g} m "
          "(start-up = wall - designs x median evaluation of -j 1 / workers; CPU of the process "
          "tree, fork server and workers included); -j 2 spawn = every worker imports and "
          "starts numba itself (BOGIE_WORKER_START=spawn, the baseline), -j 2 = workers forked "
          "by the fork server (studies.runner.process_context)")
    with tempfile.TemporaryDirectory() as folder:
        values = ",".join(f"{1000.0 * (i + 1):g}" for i in range(designs))
        for cache in ("cold", "warm"):
            environment = dict(os.environ)
            environment["BOGIE_CACHE_DIR"] = str(Path(folder) / "cache")
            environment.pop("BOGIE_WORKER_START", None)
            for workers in (1, "2 spawn", 2):
                run_environment = dict(environment)
                if workers == "2 spawn":
                    run_environment["BOGIE_WORKER_START"] = "spawn"
                label, workers = workers, int(str(workers).split()[0])
                out = Path(folder) / f"sweep_{cache}_{label}.h5".replace(" ", "_")
                command = [python, "-m", "bogie_cli.cli.main", "sweep",
                           str(ROOT / "scenarios" / "default.yaml"),
                           "--set", f"vehicle.primary.lateral.damping={values}",
                           "--set", f"distance={distance:g}", "-o", str(out), "-q",
                           "-j", str(workers)]
                if cache == "cold":
                    import shutil

                    shutil.rmtree(Path(folder) / "cache", ignore_errors=True)
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                start = time.perf_counter()
                subprocess.run(command, check=True, cwd=ROOT, env=run_environment,
                               capture_output=True)
                wall = time.perf_counter() - start
                _reap_orphans()
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
                with h5py.File(out, "r") as h5:
                    elapsed = np.sort(np.asarray(h5["designs/elapsed"][()], dtype=float))
                if workers == 1:
                    # The steady cost of a design: the median of one worker (in the 2-worker
                    # run each worker's first design carries that worker's own start).
                    steady = float(np.median(elapsed))
                startup = wall - designs * steady / workers
                goal = "  target < 1.5 s" if cache == "warm" else ""
                print(f"  contact cache {cache}, -j {label}: wall {wall:.2f} s, CPU {cpu:.2f} s, "
                      f"median evaluation {float(np.median(elapsed)):.3f} s, slowest "
                      f"{elapsed[-1]:.2f} s -> "
                      f"start-up {startup:.2f} s{goal}")


def _load() -> str:
    import os

    return " ".join(f"{value:.1f}" for value in os.getloadavg())


def _timed(runner: JobRunner, jobs: list[Job]) -> tuple[float, list]:
    runner.warm_up()  # start every worker and import the evaluators before timing
    runner.evaluate(jobs[: max(2, runner.workers)])  # load the numba cache in each worker
    start = time.perf_counter()
    results = runner.evaluate(jobs)
    return time.perf_counter() - start, results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--evaluations", type=int, default=1000,
                        help="Evaluations per parallel executor [1].")
    parser.add_argument("--baseline-evaluations", type=int, default=None,
                        help="Evaluations of the 1-worker baseline (default: a quarter) [1].")
    parser.add_argument("--distance", type=float, default=2000.0,
                        help="Run length of each model-A evaluation [m].")
    parser.add_argument("--synthetic", action="store_true",
                        help="Use the synthetic evaluator even if the simulation runs.")
    parser.add_argument("--synthetic-seconds", type=float, default=0.05,
                        help="Cost of one synthetic evaluation on one core [s].")
    parser.add_argument("--no-dask", action="store_true", help="Skip the Dask LocalCluster.")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--overhead-designs", type=int, default=6,
                        help="Designs of the reuse off/on overhead comparison [1].")
    parser.add_argument("--allocator-designs", type=int, default=6,
                        help="Designs per process of the allocator comparison (0: skip) [1].")
    parser.add_argument("--batch-designs", type=int, default=4,
                        help="Designs of the run_batch comparison (0: skip) [1].")
    parser.add_argument("--startup-designs", type=int, default=6,
                        help="Designs of the whole-process start-up runs (0: skip) [1].")
    args = parser.parse_args()

    label = "model A"
    jobs: list[Job] = []
    if not args.synthetic:
        jobs = _scenario_jobs(args.evaluations, args.distance, args.seed)
        probe = run_job(jobs[0]) if jobs else None
        if probe is None or not probe.ok:
            reason = "no jobs" if probe is None else probe.reason
            print(f"model-A evaluator unavailable ({reason}); using the SYNTHETIC evaluator")
            args.synthetic = True
        else:
            print(f"model-A evaluation ({args.distance:g} m): {probe.elapsed:.3f} s (probe)")
            overhead_figures(jobs, args.overhead_designs)
            if args.allocator_designs:
                allocator_figures(args.distance, args.allocator_designs)
            if args.batch_designs:
                batch_figures(args.distance, args.batch_designs)
            if args.startup_designs:
                startup_figures(args.startup_designs, 300.0)
    if args.synthetic:
        label = f"SYNTHETIC ({args.synthetic_seconds:g} s busy loop)"
        jobs = _synthetic_jobs(args.evaluations, args.synthetic_seconds, args.seed)
    baseline_count = args.baseline_evaluations or max(4, len(jobs) // 4)

    with JobRunner("inprocess") as runner:
        t1, r1 = _timed(runner, jobs[:baseline_count])
    rate1 = baseline_count / t1
    cpu1 = float(np.median([r.cpu for r in r1]))
    print(f"[{label}] 1 worker (in-process): {baseline_count} evaluations in {t1:.2f} s, "
          f"{rate1:.2f} evaluations/s, median CPU per evaluation {cpu1:.3f} s "
          f"(load average {_load()})")

    with JobRunner("processes", workers=2) as runner:
        t2, r2 = _timed(runner, jobs)
    rate2 = len(jobs) / t2
    failed2 = [r.reason for r in r2 if not r.ok]
    cpu2 = float(np.median([r.cpu for r in r2]))
    print(f"[{label}] 2 processes: {len(jobs)} evaluations in {t2:.2f} s, "
          f"{rate2:.2f} evaluations/s ({len(failed2)} failed"
          f"{': ' + failed2[0] if failed2 else ''}), median CPU per evaluation {cpu2:.3f} s "
          f"(load average {_load()})")
    print(f"[{label}] speed-up 2 processes / 1 worker: {rate2 / rate1:.2f} (target >= 1.8); "
          f"from the CPU per evaluation (what 2 free cores would give): "
          f"{2.0 * cpu1 / cpu2:.2f}")
    per_1000 = 1000 / rate2
    print(f"[{label}] projected time for 1000 evaluations on 2 processes: {per_1000:.1f} s "
          f"(target < 180 s for model A, 2 km)")
    if r1 and r2:
        same = all(a.metrics == b.metrics for a, b in zip(r1, r2[:baseline_count], strict=True))
        print(f"[{label}] results identical in-process vs processes: {same}")

    if not args.no_dask:
        import dask
        from distributed import Client, LocalCluster

        # Compute-bound workers (runner.DASK_WORKER_CONFIG): no MALLOC_TRIM_THRESHOLD_ from the
        # nanny, no sampling profiler; the SLURM recipe does the same for real clusters.
        dask.config.set(DASK_WORKER_CONFIG)

        with LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                          host="127.0.0.1", dashboard_address=None) as cluster, \
                Client(cluster) as client:
            with JobRunner("dask", client=client) as runner:
                t3, r3 = _timed(runner, jobs)
        rate3 = len(jobs) / t3
        overhead = rate2 / rate3 - 1.0
        failed3 = [r.reason for r in r3 if not r.ok]
        print(f"[{label}] Dask LocalCluster (2 workers): {len(jobs)} evaluations in {t3:.2f} s, "
              f"{rate3:.2f} evaluations/s ({len(failed3)} failed"
              f"{': ' + failed3[0] if failed3 else ''})")
        print(f"[{label}] Dask overhead over local processes: {100 * overhead:.1f} % "
              f"(target < 15 %)")
        differ = [i for i, (a, b) in enumerate(zip(r2, r3, strict=True))
                  if a.metrics != b.metrics]
        print(f"[{label}] results identical processes vs Dask: {not differ}"
              f"{f' ({len(differ)} differ, e.g. job {differ[0]})' if differ else ''}")


if __name__ == "__main__":
    main()
