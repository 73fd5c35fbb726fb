"""Cost of M-DRM against Sobol'/Saltelli (SALib) for the same index accuracy, 20 inputs.

Test function: the 20-input Sobol' G function (product form, so M-DRM is exact up to
quadrature error; REFERENCES.md 2.2) with the coefficients below. M-DRM runs with L = 5
Gauss-Legendre points (1 + 20 * 4 = 81 runs). No a_i is 0: G would be 0 at the cut point
x = 0.5 and M-DRM undefined (it then warns). Its error against the analytic indices (max over
S_i and S_Ti) sets the accuracy target; Saltelli sampling then doubles N until the Sobol' estimate
is at least as accurate for three seeds in a row. Prints runs, wall time and the run ratio.

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/gsa_cost.py

The wall time here is that of a function costing microseconds; with a model A run of about
0.5 s (bench/study_throughput.py) the run ratio is the wall-time ratio.
"""

from __future__ import annotations

import time

import numpy as np

from bogie_cli.config.gsa import GsaStudy
from bogie_cli.studies import test_functions as tf
from bogie_cli.studies.gsa import analyze_design, build_design, problem_function

A = [0.25, 0.5, 1.0, 2.0, 3.0, 4.5, 6.0, 9.0, 12.0, 15.0,
     20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 99.0, 99.0]
SECONDS_PER_MODEL_A_RUN = 0.5  # order of magnitude of a 600 m model A run on this machine [s]


def study(method: dict) -> GsaStudy:
    return GsaStudy.model_validate({
        "kind": "gsa", "problem": {"name": "sobol_g", "a": A},
        "inputs": {f"x{i + 1}": "uniform(0, 1)" for i in range(len(A))}, "method": method,
    })


def run(method: dict) -> tuple[int, float, float]:
    """Runs, wall time [s] and max abs index error of one analysis."""
    start = time.perf_counter()
    s = study(method)
    design = build_design(s)
    values = problem_function(s)(design.inputs).reshape(-1, 1, 1)
    result = analyze_design(s, design, values, ["y"])["y"]
    wall = time.perf_counter() - start
    exact = tf.sobol_g_indices(A)
    error = max(np.max(np.abs(result["first_order"] - exact["first_order"])),
                np.max(np.abs(result["total_order"] - exact["total_order"])))
    return design.runs, wall, float(error)


def main() -> None:
    mdrm_runs, mdrm_wall, mdrm_error = run({"name": "mdrm", "points": 5})
    print(f"M-DRM  L=5      : {mdrm_runs:8d} runs, {mdrm_wall:7.3f} s, "
          f"max |error| {mdrm_error:.4f}")
    target = mdrm_error
    n = 256
    while True:
        rows = [run({"name": "sobol", "samples": n, "seed": seed, "resamples": 10})
                for seed in (1, 2, 3)]
        errors = [r[2] for r in rows]
        print(f"Sobol' N={n:6d} : {rows[0][0]:8d} runs, {rows[0][1]:7.3f} s, max |error| "
              f"{max(errors):.4f} (3 seeds)")
        if max(errors) <= target or n >= 2**16:
            break
        n *= 2
    sobol_runs, sobol_wall = rows[0][0], rows[0][1]
    reached = "reached" if max(errors) <= target else "NOT reached (N capped at 2^16)"
    print(f"accuracy target {target:.4f} {reached}")
    print(f"run ratio Sobol'/M-DRM: {sobol_runs / mdrm_runs:.0f}x (required >= 50x)")
    print(f"wall ratio (this cheap function): {sobol_wall / mdrm_wall:.0f}x")
    print(f"projected with model A at {SECONDS_PER_MODEL_A_RUN} s/run: M-DRM "
          f"{mdrm_runs * SECONDS_PER_MODEL_A_RUN / 60:.1f} min, Sobol' "
          f"{sobol_runs * SECONDS_PER_MODEL_A_RUN / 3600:.1f} h")


if __name__ == "__main__":
    main()
