"""Real-time factor of models A, B and C side by side (issue 9 performance target).

2 km of tangent track with ERRI B176 low-level irregularities at 250 km/h (model B, which has no
yaw dampers and hunts at that speed, runs the same track at 180 km/h as well), one core, the
automatic time step; the contact tables are built once before timing. Also the ratio of each to
model A in the same run, and a batch of 16 model C designs through ``run_batch`` in one and in
two processes (throughput ratio), beside the same ratio of a compute-only loop (the machine's
own two-process scaling, the ceiling of the batch's). Never asserts.

Real-time factors are printed from wall time and from CPU time (process time of the timed
run, which a loaded machine disturbs less: wall time includes waiting for a core).

Run: NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/model_speed.py
Before/after: the same script on another checkout, e.g. ``git worktree add /tmp/base HEAD``
and ``PYTHONPATH=/tmp/base NUMBA_CACHE_DIR=/tmp/base/.numba_cache .venv/bin/python
bench/model_speed.py`` (the package on PYTHONPATH is used; the scenarios are this checkout's).
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
if not os.environ.get("PYTHONPATH"):
    sys.path.insert(0, str(REPO))

CASES = (
    ("model A", "scenarios/default.yaml", 69.444),
    ("model B (180 km/h)", "scenarios/tangent_180_model_b.yaml", 50.0),
    ("model B (250 km/h)", "scenarios/tangent_180_model_b.yaml", 69.444),
    ("model C", "scenarios/tangent_250_model_c.yaml", 69.444),
)


def _one(path: str, speed: float) -> tuple[float, float, float, str, int, float]:
    from bogie_cli.config.scenario import load_scenario
    from bogie_cli.engine.simulate import run_simulation
    from bogie_cli.simulation import build_model, shortest_wavelength

    loaded = load_scenario(REPO / path, overrides={"speed": speed, "distance": 2000.0})
    config = loaded.config
    model, _ = build_model(loaded)
    args = dict(start_distance=0.0, on_divergence="return",
                shortest_wavelength=shortest_wavelength(config.track))
    run_simulation(model, config.speed, 0.05, config.solver, **args)  # compile / cache load
    start = time.perf_counter()
    cpu = time.process_time()
    out = run_simulation(model, config.speed, config.run_duration, config.solver, **args)
    cpu = time.process_time() - cpu
    wall = time.perf_counter() - start
    from bogie_cli.engine.simulate import _solver_values

    step = _solver_values(config.solver, model, config.speed, args["shortest_wavelength"])[0]
    return config.run_duration, wall, cpu, out.status, model.ndof, step


def _batch(count: int, start_at: float = 0.0) -> tuple[float, float, float]:
    """Run ``count`` model C designs in one ``run_batch``; (start, end) wall-clock times and
    the CPU time of the run [s].

    The scenario is loaded and the model built before the clock starts; with ``start_at``
    (a ``time.time()`` instant) the run waits for it, so that the workers of the two-process
    case start together and their set-up is not timed (the one-process case does not time it
    either).
    """
    from bogie_cli.config.scenario import load_scenario
    from bogie_cli.engine.simulate import run_batch
    from bogie_cli.simulation import build_model

    loaded = load_scenario(REPO / "scenarios/tangent_250_model_c.yaml",
                           overrides={"distance": 500.0})
    model, _ = build_model(loaded)
    models = [model] * count
    while time.time() < start_at:
        time.sleep(0.001)
    start = time.time()
    cpu = time.process_time()
    run_batch(models, loaded.config.speed, loaded.config.run_duration, loaded.config.solver,
              start_distance=0.0)
    return start, time.time(), time.process_time() - cpu


def _compute_only(iterations: int, start_at: float = 0.0) -> tuple[float, float, float]:
    """A compiled loop with no memory traffic (a dependent chain of sqrt and divisions), timed
    as ``_batch``: its two-process ratio is the machine's own scaling (shared physical cores,
    clock boost with one core busy), the ceiling for the batch's ratio."""
    import math

    from numba import njit

    @njit(cache=False)
    def chain(n):
        s = 0.0
        x = 1.0
        for _ in range(n):
            x = x * 1.0000001 + 1e-9
            s += math.sqrt(x) / (1.0 + x)
        return s

    chain(10)
    while time.time() < start_at:
        time.sleep(0.001)
    start = time.time()
    cpu = time.process_time()
    chain(iterations)
    return start, time.time(), time.process_time() - cpu


def _two_process_ratio(fn, count: int, warm: int) -> tuple[float, float, float, float]:
    """Wall times of ``fn(count)`` in one process and of ``fn(count // 2)`` in each of two at
    once, and the CPU times: the one process's and the larger worker's. The CPU ratio is what
    two free cores would give (wall times include waiting for a core on a loaded machine)."""
    fn(warm)
    begin, end, cpu_one = fn(count)
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(fn, [warm, warm]))  # warm both workers
        # Both workers set up, then start at the same instant, 2 s from now.
        spans = list(pool.map(fn, [count // 2] * 2, [time.time() + 2.0] * 2))
    two = max(e for _, e, _ in spans) - min(b for b, _, _ in spans)
    return end - begin, two, cpu_one, max(c for _, _, c in spans)


def main() -> None:
    os.environ.setdefault("NUMBA_CACHE_DIR", str(REPO / ".numba_cache"))
    import bogie_cli

    print(f"package {Path(bogie_cli.__file__).parent}; load average {os.getloadavg()[0]:.1f} "
          f"on {os.cpu_count()} cores")
    base = None
    for label, path, speed in CASES:
        simulated, wall, cpu, status, ndof, step = _one(path, speed)
        rtf = simulated / wall
        base = rtf if base is None else base
        print(f"{label:20s} {ndof:3d} DOF, step {step * 1e3:.3g} ms: {simulated:5.1f} s simulated "
              f"in {wall:6.2f} s "
              f"(CPU {cpu:6.2f} s), real-time factor {rtf:7.1f} (CPU {simulated / cpu:7.1f}; "
              f"{rtf / base:5.2f} x model A), status {status}")
    for label, fn, count, warm in (
            ("batch of 16 model C designs, 500 m", _batch, 16, 1),
            ("compute-only loop (no memory traffic: the machine's own scaling)", _compute_only,
             400_000_000, 1000)):
        one, two, cpu_one, cpu_two = _two_process_ratio(fn, count, warm)
        print(f"{label}: one process {one:.2f} s, two processes {two:.2f} s, throughput ratio "
              f"{one / two:.2f} (CPU: one {cpu_one:.2f} s, slower worker {cpu_two:.2f} s, ratio "
              f"{cpu_one / cpu_two:.2f}); load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
