"""Cost of the Paper D study on model C: runs, seconds per run, runs/s per worker, projected wall.

For ``scenarios/studies/paper_d_model_c_stiff.yaml`` (or ``--study``) the script builds the
study's own design table (M-DRM, L = 5, plus the seeded validation runs), evaluates a few of its
rows (``--designs``, seeded choice, the centre first) scenario by scenario in this process, as a
study worker does (``simulation.evaluate_scenario_metrics`` with the row's overrides), and
prints per scenario the seconds per run and runs/s per worker, then the projected wall time of
the whole study on ``--workers`` workers (rows x scenarios, assuming the workers scale: measure
the scaling with ``bench/study_throughput.py``) against the issue's 10-minute budget. The
baseline in the same process is one run of ``scenarios/default.yaml`` (model A, 2 km at
200 km/h); each scenario's cost is also printed as a ratio of it.

Each scenario is also timed with ``post.wear_ecfa: false`` on the same rows, and its ECF-A
share printed: the in-run post-processor's CPU time over the run's own (``bogie_cli.
wear_in_run``; the issue's budget needs it at most ~0.6), with the projection without it.
CPU time of this process is printed beside the wall time (the comparable figure on a shared
machine).

``--run`` also runs the whole study with ``bogie gsa -j WORKERS`` and prints the measured wall
time and runs/s per worker beside the projection.

Usage::

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/paper_d.py [--designs 3] [--workers 2]
        [--study scenarios/studies/paper_d_model_c_soft.yaml] [--run]

Absolute times depend on the machine's load (shared 2 cores); ratios to the baseline carry over.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

BASELINE = ROOT / "scenarios" / "default.yaml"
DEFAULT_STUDY = ROOT / "scenarios" / "studies" / "paper_d_model_c_stiff.yaml"
sys.path.insert(0, str(ROOT / "bench"))



def _time_run(path: Path, overrides: dict) -> tuple[float, float]:
    """Wall and CPU seconds of one study run (a diverged design costs its run all the same)."""
    from bogie_cli.errors import SimulationDiverged
    from bogie_cli.simulation import evaluate_scenario_metrics

    wall, cpu = time.perf_counter(), time.process_time()
    try:
        evaluate_scenario_metrics(path, overrides)
    except SimulationDiverged:
        pass
    return time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    from bogie_cli.studies.gsa import build_design, load_gsa_study, row_overrides

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", type=Path, default=DEFAULT_STUDY)
    parser.add_argument("--designs", type=int, default=3, help="rows timed per scenario")
    parser.add_argument("--workers", type=int, default=2, help="workers of the projection")
    parser.add_argument("--seed", type=int, default=1, help="seed of the timed rows")
    parser.add_argument("--run", action="store_true", help="also run the whole study")
    args = parser.parse_args()

    study = load_gsa_study(args.study)
    design = build_design(study)
    rows = design.runs
    entries = study.scenario_entries(args.study.parent)
    rng = np.random.default_rng(args.seed)
    timed = [0, *rng.choice(np.arange(1, rows), size=max(0, args.designs - 1), replace=False)]

    _time_run(BASELINE, {})  # warm-up: compiled kernels from the cache, imports
    baseline = float(np.median([_time_run(BASELINE, {})[0] for _ in range(3)]))
    load = os.getloadavg()[0]
    print(f"baseline: scenarios/default.yaml (model A, 2 km at 200 km/h) {baseline:.3f} s/run "
          f"(load average {load:.1f})")
    print(f"{args.study.name}: {len(study.inputs)} inputs, {rows} rows (M-DRM L = "
          f"{study.method.points} + validation) x {len(entries)} scenarios = "
          f"{rows * len(entries)} runs")
    per_row = per_row_plain = 0.0
    cpu_with = cpu_plain = 0.0
    for name, path, overrides in entries:
        plain_overrides = {**overrides, "post.wear_ecfa": False}
        _time_run(path, {**overrides, **row_overrides(study, design.inputs[0])})  # tables
        times = [_time_run(path, {**overrides, **row_overrides(study, design.inputs[i])})
                 for i in timed]
        plain = [_time_run(path, {**plain_overrides, **row_overrides(study, design.inputs[i])})
                 for i in timed]
        seconds = float(np.median([t[0] for t in times]))
        seconds_plain = float(np.median([t[0] for t in plain]))
        cpu = float(np.median([t[1] for t in times]))
        cpu_p = float(np.median([t[1] for t in plain]))
        per_row += seconds
        per_row_plain += seconds_plain
        cpu_with += cpu
        cpu_plain += cpu_p
        share = (cpu - cpu_p) / cpu_p if overrides.get("post.wear_ecfa") else 0.0
        print(f"  {name:8s} {seconds:6.2f} s/run  {1.0 / seconds:5.2f} runs/s per worker  "
              f"ratio to baseline {seconds / baseline:5.2f}  CPU {cpu:5.2f} s, without ECF-A "
              f"{cpu_p:5.2f} s: ECF-A share {share:4.2f}")
    projected = rows * per_row / args.workers
    print(f"projected full study on {args.workers} workers: {projected:.0f} s = "
          f"{projected / 60.0:.1f} min (budget 10 min: {'met' if projected <= 600 else 'NOT met'})")
    print(f"  without ECF-A: {rows * per_row_plain / args.workers / 60.0:.1f} min; ECF-A share "
          f"of all runs (CPU) {(cpu_with - cpu_plain) / cpu_plain:.2f}; projection from CPU "
          f"time {rows * cpu_with / args.workers / 60.0:.1f} min (load average "
          f"{os.getloadavg()[0]:.1f})")
    if args.run:
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            command = [str(Path(sys.executable).parent / "bogie"), "gsa", str(args.study),
                       "-o", str(Path(folder) / "paper_d.h5"), "-j", str(args.workers), "--quiet"]
            subprocess.run(command, check=True)
            wall = time.perf_counter() - start
        runs = rows * len(entries)
        print(f"measured: {runs} runs in {wall:.0f} s = {wall / 60.0:.1f} min on {args.workers} "
              f"workers, {runs / wall / args.workers:.2f} runs/s per worker")


if __name__ == "__main__":
    main()
