"""Cost of semi-active (MR) primary dampers in the engine, and the projected Paper C study time.

1. Model A on the default tangent (500 m at 200 km/h, fixed step 1 ms) with the eight vertical
   primary dampers replaced by modified Bouc-Wen MR dampers under skyhook, against the passive
   run of the same vehicle at the same step, built once, best of seven kernel runs each, the
   cases taken in turn (``run_simulation`` only; post-processing is the same for both),
   process CPU time (the kernel runs in one thread; wall time on the shared machine follows
   the other jobs); model B best of five.
   Target ratio <= 2.
   The same on model B (scenarios/tangent_180_model_b.yaml cut to 500 m, 180 km/h, at model B's
   automatic step of 1 ms, where the MR dampers are stable since their states are advanced to
   each RK4 stage's time), for the vertical, lateral and longitudinal directions in turn.
2. Projected wall time of scenarios/studies/paper_c_control.yaml (6 scenarios x (the
   reference optimisation's population x generations passive runs + 1 reference + 18 laws x 3
   directions)): one skyhook run (z) and one reference run per scenario at full length through
   ``evaluate_case`` (simulation + post-processing), times the run counts, over the worker
   count (2 on this machine). Target < 30 min. Also measures the CI variant end to end through
   ``run_control_study``. The machine is shared: the figures hold for an otherwise idle
   machine only.

Never asserts; run as

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/control_overhead.py [--no-projection]
        [--model-b-only]
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
WORKERS = 2


def _scenario(tmp: Path, semi_active: list | None, distance: float) -> Path:
    vehicle = yaml.safe_load((REPO / "scenarios/vehicles/manchester_passenger.yaml").read_text())
    vehicle = vehicle["vehicle"]
    if semi_active:
        vehicle["semi_active"] = semi_active
    document = {"name": "bench", "vehicle": vehicle,
                "track": str(REPO / "scenarios/tracks/tangent_erri_low.yaml"),
                "speed": 55.556, "distance": distance, "seed": 1,
                "solver": {"time_step": 1.0e-3}, "post": {"settle_distance": 50.0}}
    path = tmp / ("mr.yaml" if semi_active else "passive.yaml")
    path.write_text(yaml.safe_dump(document))
    return path


def _model_b(semi_active: dict | None, distance: float, time_step: float):
    # built as the control study builds a case (studies.control), so that the vehicle's
    # profile paths resolve against the shipped scenario
    from bogie_cli.studies.control import _case_document

    return _case_document(str(REPO / "scenarios/tangent_180_model_b.yaml"),
                          {"distance": distance},
                          {"time_step": time_step, "seed": 1, "semi_active": semi_active})


def _load() -> str:
    # the machine is shared: every figure is printed with the load it was measured at
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} / {five:.2f}"


def _kernel_times(cases: list, repeats: int = 7) -> list[float]:
    """Best of ``repeats`` kernel runs of each case [s] of process CPU time (less disturbed by
    other jobs on a shared machine than wall time; the kernel runs in one thread). The cases
    are built first and run in turn, round after round, so a change of the machine's load
    falls on all of them alike (three runs of one case after the other gave model A ratios of
    2.31 and 2.44 for the same code in two invocations at load 1-7)."""
    from bogie_cli.config.scenario import load_scenario
    from bogie_cli.engine.simulate import run_simulation
    from bogie_cli.simulation import build_model

    runs = []
    for path in cases:
        loaded = load_scenario(path) if isinstance(path, Path) else path
        model, _ = build_model(loaded)
        c = loaded.config
        run_simulation(model, c.speed, 0.05, c.solver, start_distance=0.0)  # compile
        runs.append((model, c))
    best = [float("inf")] * len(runs)
    for _ in range(repeats):
        for k, (model, c) in enumerate(runs):
            start = time.process_time()
            run_simulation(model, c.speed, c.run_duration, c.solver, start_distance=0.0)
            best[k] = min(best[k], time.process_time() - start)
    return best


def overhead() -> None:
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        passive, mr = _kernel_times([
            _scenario(tmp, None, 500.0),
            _scenario(tmp, [{"directions": ["z"], "law": "skyhook",
                             "damper_model": "bouc_wen"}], 500.0)])
    print(f"model A, 500 m at 200 km/h, h = 1 ms, CPU time: passive {passive:.3f} s, eight "
          f"Bouc-Wen MR dampers under skyhook {mr:.3f} s, ratio {mr / passive:.2f} "
          f"(target <= 2; {_load()})")


def overhead_model_b(time_step: float = 1.0e-3) -> None:
    directions = ("z", "y", "x")
    times = _kernel_times([_model_b(None, 500.0, time_step)] + [
        _model_b({"directions": [d], "law": "skyhook", "damper_model": "bouc_wen"}, 500.0,
                 time_step) for d in directions], repeats=5)
    passive = times[0]
    for direction, mr in zip(directions, times[1:], strict=True):
        print(f"model B, 500 m at 180 km/h, h = {time_step * 1e3:g} ms, CPU time: passive "
              f"{passive:.3f} s, eight Bouc-Wen MR dampers ({direction}) under skyhook "
              f"{mr:.3f} s, ratio {mr / passive:.2f} (target <= 2; {_load()})")


def projection() -> None:
    from bogie_cli.config.control import load_control_study
    from bogie_cli.studies.control import REFERENCE, ControlCase, _Control, evaluate_case

    study_path = REPO / "scenarios/studies/paper_c_control.yaml"
    study, document = load_control_study(study_path)
    scenarios = [(study_path.parent / s).resolve() for s in study.scenarios]
    state = _Control(study, "", "", scenarios, {})
    n_cases = len(state.laws) * len(state.directions)
    # the reference optimisation: population x generations passive runs of every scenario
    from bogie_cli.studies.optimize import load_optimize_study

    optimize = load_optimize_study(study_path.parent / study.reference.optimize)
    n_reference = optimize.algorithm.population * optimize.algorithm.generations
    total = 0.0
    for s, path in enumerate(scenarios):
        times = {}
        for law in (REFERENCE, "skyhook"):
            case = state.case_json(ControlCase(s, law, "z"), study_path.parent)
            start = time.perf_counter()
            evaluate_case({}, study.seed, scenario=str(path), case=case)
            times[law] = time.perf_counter() - start
        total += (1 + n_reference) * times[REFERENCE] + n_cases * times["skyhook"]
        print(f"  {path.stem}: reference {times[REFERENCE]:.2f} s, skyhook (z) "
              f"{times['skyhook']:.2f} s per run")
    print(f"Paper C projected: {len(scenarios)} x ({n_reference} reference optimisation + 1 "
          f"reference + {n_cases}) runs, {total / 60:.1f} min on 1 worker, "
          f"{total / WORKERS / 60:.1f} min on {WORKERS} (target < 30 min)")
    from bogie_cli.studies.control import run_control_study

    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        summary = run_control_study(REPO / "scenarios/studies/paper_c_control_ci.yaml",
                                    Path(folder) / "ci.h5")
        elapsed = time.perf_counter() - start
    print(f"CI variant measured: {summary['cases']} cases in {elapsed:.1f} s in process "
          f"({json.dumps({k: summary[k] for k in ('ok', 'failed')})})")


if __name__ == "__main__":
    if "--model-b-only" not in sys.argv:
        overhead()
    overhead_model_b()
    if "--no-projection" not in sys.argv:
        projection()
