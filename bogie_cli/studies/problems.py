"""Built-in analytic multiobjective test problems (the ``problem:`` form of an optimisation study).

They stand in for a scenario so that the whole study path (schema, runner, NSGA-II, checkpoint,
results file) can be exercised and validated against known Pareto fronts (ARCHITECTURE style
rule 7). Definitions follow Zitzler, Deb & Thiele (2000) for ZDT and Deb (2001) for BNH and TNK,
as implemented in pymoo and DEAP (REFERENCES "Multiobjective benchmark fronts").

- ZDT1: f1 = x1, g = 1 + 9 sum(x2..xn)/(n - 1), f2 = g (1 - sqrt(f1/g)); front f2 = 1 - sqrt(f1).
- ZDT2: f2 = g (1 - (f1/g)^2); front f2 = 1 - f1^2 (non-convex).
- ZDT3: f2 = g (1 - sqrt(f1/g) - (f1/g) sin(10 pi f1)); disconnected front.
- BNH: f1 = 4 x1^2 + 4 x2^2, f2 = (x1 - 5)^2 + (x2 - 5)^2, x1 in [0, 5], x2 in [0, 3];
  c1 = (x1 - 5)^2 + x2^2 <= 25, c2 = (x1 - 8)^2 + (x2 + 3)^2 >= 7.7.
- TNK: f1 = x1, f2 = x2, x in [0, pi]^2; c1 = x1^2 + x2^2 - 1 - 0.1 cos(16 atan(x1/x2)) >= 0,
  c2 = (x1 - 0.5)^2 + (x2 - 0.5)^2 <= 0.5.
- DTLZ2 (Deb, Thiele, Laumanns & Zitzler 2002), M objectives, g = sum over the last k variables
  of (x - 0.5)^2, f_1 = (1 + g) prod cos(x_i pi/2), ..., f_M = (1 + g) sin(x_1 pi/2); the front is
  the unit sphere sum f_i^2 = 1 in the positive orthant.

Every evaluator here takes ``(overrides, seed, **options)`` and returns a metric mapping, like
``bogie_cli.simulation.evaluate_scenario_metrics`` does for a scenario.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from bogie_cli.errors import InputError, SimulationDiverged


@dataclass(frozen=True)
class ProblemDefinition:
    """Variables, objectives, thresholds and hypervolume reference of a built-in problem.

    Attributes
    ----------
    variables : list of (name, lower, upper)
        Variable names and bounds [1].
    objectives : list of str
        Metric names minimised [1].
    thresholds : list of (metric, kind, limit)
        Constraints, ``kind`` is ``"max"`` (metric <= limit) or ``"min"`` (metric >= limit) [1].
    reference_point : tuple of float
        Hypervolume reference point in objective space [1].
    """

    variables: list[tuple[str, float, float]]
    objectives: list[str]
    thresholds: list[tuple[str, str, float]] = field(default_factory=list)
    reference_point: tuple[float, ...] = ()


def problem_definition(name: str, n_var: int | None = None, n_obj: int | None = None
                       ) -> ProblemDefinition:
    """Definition of the built-in problem ``name`` (``zdt1``, ``zdt2``, ``zdt3``, ``bnh``, ``tnk``).

    Parameters
    ----------
    name : str
        Problem name [1].
    n_var : int, optional
        Number of variables of a ZDT (default 30) or DTLZ2 (default n_obj + 9) problem [1].
    n_obj : int, optional
        Number of objectives of DTLZ2 (default 3) [1].
    """
    if name == "dtlz2":
        m = 3 if n_obj is None else int(n_obj)
        n = m + 9 if n_var is None else int(n_var)
        if n < m:
            raise InputError(f"DTLZ2 needs n_var >= n_obj ({m}), got {n}.", field="problem.n_var")
        variables = [(f"x{i + 1}", 0.0, 1.0) for i in range(n)]
        return ProblemDefinition(variables, [f"f{i + 1}" for i in range(m)], [], (1.1,) * m)
    if n_obj is not None:
        raise InputError(f"'n_obj' applies to dtlz2 only, not to '{name}'.",
                         field="problem.n_obj")
    if name in ("zdt1", "zdt2", "zdt3"):
        n = 30 if n_var is None else int(n_var)
        variables = [(f"x{i + 1}", 0.0, 1.0) for i in range(n)]
        # (1.1, 1.1) is the customary ZDT reference point (REFERENCES: exact HV 0.87667 for ZDT1).
        return ProblemDefinition(variables, ["f1", "f2"], [], (1.1, 1.1))
    if n_var is not None:
        raise InputError(f"'n_var' applies to the ZDT problems only, not to '{name}'.",
                         field="problem.n_var")
    if name == "bnh":
        return ProblemDefinition(
            [("x1", 0.0, 5.0), ("x2", 0.0, 3.0)],
            ["f1", "f2"],
            [("c1", "max", 25.0), ("c2", "min", 7.7)],
            (140.0, 55.0),
        )
    if name == "tnk":
        return ProblemDefinition(
            [("x1", 0.0, math.pi), ("x2", 0.0, math.pi)],
            ["f1", "f2"],
            [("c1", "min", 0.0), ("c2", "max", 0.5)],
            (1.2, 1.2),
        )
    raise InputError(
        f"unknown problem '{name}'; expected one of zdt1, zdt2, zdt3, bnh, tnk, dtlz2.",
        field="problem",
    )


def problem_metrics(name: str, x: np.ndarray, n_obj: int | None = None) -> dict[str, float]:
    """Metrics (objectives ``f1``, ``f2``... and constraint functions ``c1``, ``c2``) of a design.

    Parameters
    ----------
    name : str
        Problem name [1].
    x : ndarray, shape (n_var,)
        Design variables in problem order [1].
    n_obj : int, optional
        Number of objectives of DTLZ2 (default 3) [1].
    """
    x = np.asarray(x, dtype=float)
    if name == "dtlz2":
        m = 3 if n_obj is None else int(n_obj)
        g = float(np.sum((x[m - 1:] - 0.5) ** 2))
        angles = x[: m - 1] * (math.pi / 2.0)
        values = {}
        for i in range(m):
            # f_{i+1} = (1 + g) cos(a_1) ... cos(a_{m-1-i}) [sin(a_{m-i}) for i > 0]
            f = (1.0 + g) * float(np.prod(np.cos(angles[: m - 1 - i])))
            if i > 0:
                f *= math.sin(angles[m - 1 - i])
            values[f"f{i + 1}"] = f
        return values
    if name in ("zdt1", "zdt2", "zdt3"):
        f1 = float(x[0])
        g = 1.0 + 9.0 * float(np.sum(x[1:])) / (len(x) - 1)
        ratio = f1 / g
        if name == "zdt1":
            f2 = g * (1.0 - math.sqrt(ratio))
        elif name == "zdt2":
            f2 = g * (1.0 - ratio**2)
        else:
            f2 = g * (1.0 - math.sqrt(ratio) - ratio * math.sin(10.0 * math.pi * f1))
        return {"f1": f1, "f2": f2}
    x1, x2 = float(x[0]), float(x[1])
    if name == "bnh":
        return {
            "f1": 4.0 * x1**2 + 4.0 * x2**2,
            "f2": (x1 - 5.0) ** 2 + (x2 - 5.0) ** 2,
            "c1": (x1 - 5.0) ** 2 + x2**2,
            "c2": (x1 - 8.0) ** 2 + (x2 + 3.0) ** 2,
        }
    if name == "tnk":
        # atan2 handles x2 = 0 (atan(x1/x2) -> pi/2) the way the limit does.
        return {
            "f1": x1,
            "f2": x2,
            "c1": x1**2 + x2**2 - 1.0 - 0.1 * math.cos(16.0 * math.atan2(x1, x2)),
            "c2": (x1 - 0.5) ** 2 + (x2 - 0.5) ** 2,
        }
    raise InputError(f"unknown problem '{name}'.", field="problem")


def _inside(values: Mapping[str, float], box: Mapping[str, Any] | None) -> bool:
    if not box:
        return False
    return all(lo <= float(values[name]) <= hi for name, (lo, hi) in box.items())


def evaluate_problem(
    overrides: Mapping[str, float],
    seed: int | None = None,
    *,
    name: str,
    n_var: int | None = None,
    n_obj: int | None = None,
    diverge_box: Mapping[str, Any] | None = None,
    nan_box: Mapping[str, Any] | None = None,
    delay: float = 0.0,
) -> dict[str, float]:
    """Evaluate a built-in problem for one design given as ``{"x1": ..., "x2": ...}``.

    Parameters
    ----------
    overrides : Mapping
        Variable values by name [1].
    seed : int, optional
        Unused (the problems are deterministic); accepted for the evaluator contract [1].
    name : str
        Problem name [1].
    n_var : int, optional
        Number of variables of a ZDT or DTLZ2 problem [1].
    n_obj : int, optional
        Number of objectives of DTLZ2 [1].
    diverge_box, nan_box : Mapping, optional
        ``{variable: (lower, upper)}``: inside the box the evaluator raises
        :class:`SimulationDiverged`, or returns NaN metrics (fault injection for tests) [1].
    delay : float
        Time the evaluation sleeps, to mimic the cost of a simulation (testing aid) [s].

    Raises
    ------
    SimulationDiverged
        Inside ``diverge_box``.
    """
    definition = problem_definition(name, n_var, n_obj)
    names = [v[0] for v in definition.variables]
    missing = [n for n in names if n not in overrides]
    if missing:
        raise InputError(f"problem '{name}' needs values for {', '.join(missing)}.",
                         field="variables")
    if delay > 0:
        time.sleep(delay)
    if _inside(overrides, diverge_box):
        raise SimulationDiverged("design inside the problem's diverge_box (fault injection)", 0.0)
    metrics = problem_metrics(name, np.array([float(overrides[n]) for n in names]), n_obj)
    if _inside(overrides, nan_box):
        metrics = {key: float("nan") for key in metrics}
    return metrics


@njit(cache=True)
def _busy_loop(iterations: int, seed: float) -> float:
    # A fixed amount of floating-point work standing in for a simulation's time loop.
    state = seed
    total = 0.0
    for i in range(iterations):
        state = state * 0.999999 + math.sin(state + i * 1e-6)
        total += state * state
    return total


def synthetic_workload(
    overrides: Mapping[str, float], seed: int | None = None, *, iterations: int = 2_000_000
) -> dict[str, float]:
    """Synthetic evaluator of fixed cost (a compiled loop), for the throughput benchmark.

    Returns two smooth metrics of the design so results can be compared between executors.

    Parameters
    ----------
    overrides : Mapping
        Parameter values [SI].
    seed : int, optional
        Seed mixed into the work [1].
    iterations : int
        Loop iterations (about 10 ns each) [1].
    """
    values = np.array([float(v) for v in overrides.values()], dtype=float)
    work = _busy_loop(int(iterations), float(seed or 0) * 1e-3 + 0.5)
    return {
        "synthetic.sum_squares": float(np.sum(values**2)),
        "synthetic.sum": float(np.sum(values)),
        "synthetic.work": float(work),
    }


def crash_once(
    overrides: Mapping[str, float], seed: int | None = None, *, marker: str, kill_value: float
) -> dict[str, float]:
    """Kill the worker process the first time a design with ``x1 == kill_value`` is run.

    Test aid for the runner's resubmission of jobs lost with a dead worker: the first call for
    that design creates ``marker`` and ends the process with ``os._exit``; later calls evaluate
    normally (sum of squares of the values).
    """
    if float(overrides.get("x1", float("nan"))) == kill_value and not os.path.exists(marker):
        with open(marker, "w", encoding="utf-8") as handle:
            handle.write(str(os.getpid()))
        os._exit(17)
    return {"f1": float(sum(float(v) ** 2 for v in overrides.values()))}


def sleep_evaluator(
    overrides: Mapping[str, float], seed: int | None = None, *, seconds: float = 0.01
) -> dict[str, float]:
    """Sleep for a fixed time and return the sum of the values (test aid for concurrency)."""
    time.sleep(seconds)
    return {"f1": float(sum(float(v) for v in overrides.values()))}
