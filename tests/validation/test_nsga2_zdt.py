"""NSGA-II through the whole `bogie optimize` path on analytic benchmark problems.

References (REFERENCES.md, "Multiobjective benchmark fronts (pymoo / DEAP conventions)"):
- ZDT1 true front f2 = 1 - sqrt(f1); exact hypervolume for reference point (1.1, 1.1) is
  0.1 * 1.1 + integral_0^1 (1.1 - 1 + sqrt f1) df1 = 0.11 + 0.1 + 2/3 = 0.87667.
- ZDT2 true front f2 = 1 - f1^2; by the same integral its exact hypervolume for (1.1, 1.1) is
  0.11 + 0.1 + 1/3 = 0.54333. (The brief's "0.85 for ZDT1 and ZDT2" cannot hold for ZDT2, whose
  maximum is 0.5433. NSGA-II converges more slowly on the non-convex ZDT2 front: with 10 000
  evaluations pymoo's NSGA-II reaches 0.514-0.518 (seeds 1, 2; 95 %), so ZDT2 is asked for
  92 % of its exact value, 0.50.)
- The problem definitions are checked against pymoo's own implementations (code we did not
  write), and the constrained BNH problem against pymoo's normalised constraints.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from bogie_cli.cli.main import app
from bogie_cli.studies.problems import problem_metrics

ZDT1_EXACT_HV = 0.11 + 0.1 + 2.0 / 3.0  # 0.87667 (REFERENCES, reference point (1.1, 1.1))
ZDT2_EXACT_HV = 0.11 + 0.1 + 1.0 / 3.0  # 0.54333 (same integral with f2 = 1 - f1^2)


def _run_study(tmp_path, problem: str, population: int, generations: int, seed: int = 1):
    study = tmp_path / f"{problem}.yaml"
    study.write_text(
        f"kind: optimize\nproblem: {problem}\nalgorithm:\n  population: {population}\n"
        f"  generations: {generations}\n  seed: {seed}\n",
        encoding="utf-8",
    )
    output = tmp_path / f"{problem}.h5"
    result = CliRunner().invoke(app, ["optimize", str(study), "-o", str(output), "--quiet"])
    assert result.exit_code == 0, result.output
    with h5py.File(output, "r") as h5:
        return {
            "hv": h5["history/hypervolume"][()],
            "designs": h5["pareto/designs"][()],
            "objectives": h5["pareto/objectives"][()],
            "constraints": h5["pareto/constraints"][()],
            "evaluations": len(h5["archive/designs"]),
            "status": h5.attrs["status"],
        }


@pytest.mark.parametrize("name", ["zdt1", "zdt2", "zdt3", "bnh", "tnk"])
def test_problem_definitions_match_pymoo(name):
    """Our analytic problems equal pymoo's independent implementations at random points."""
    from pymoo.problems import get_problem

    reference = get_problem(name)
    rng = np.random.default_rng(3)
    x = reference.xl + rng.random((50, reference.n_var)) * (reference.xu - reference.xl)
    values = reference.evaluate(x, return_values_of=["F", "G"] if reference.n_ieq_constr
                                else ["F"])
    F = values[0] if isinstance(values, tuple) else values
    ours = [problem_metrics(name, row) for row in x]
    f = np.array([[m["f1"], m["f2"]] for m in ours])
    # Same formulas evaluated in a different order of operations: agreement to round-off.
    np.testing.assert_allclose(f, F, rtol=1e-12, atol=1e-12)
    if name == "bnh":
        # pymoo normalises like thesis Eq. 27 thresholds: g1 = (c1 - 25)/25, g2 = (7.7 - c2)/7.7.
        G = values[1]
        g = np.array([[(m["c1"] - 25.0) / 25.0, (7.7 - m["c2"]) / 7.7] for m in ours])
        np.testing.assert_allclose(g, G, rtol=1e-12, atol=1e-12)


def test_zdt1_front_analytic():
    """On x2..xn = 0 the ZDT1/ZDT2 objectives lie on their analytic fronts (Zitzler et al. 2000)."""
    for f1 in (0.0, 0.25, 0.81, 1.0):
        x = np.zeros(30)
        x[0] = f1
        assert problem_metrics("zdt1", x)["f2"] == pytest.approx(1 - np.sqrt(f1), abs=1e-15)
        assert problem_metrics("zdt2", x)["f2"] == pytest.approx(1 - f1**2, abs=1e-15)


def test_zdt1_quick_tier(tmp_path):
    """ZDT1, population 40 x 100 generations (4000 evaluations), full command path."""
    run = _run_study(tmp_path, "zdt1", population=40, generations=100)
    assert run["status"] == "complete"
    assert run["evaluations"] == 4000
    # With 40 % of the budget NSGA-II is still converging (seed 1 gives 0.759); 0.70 (80 % of
    # the exact 0.8767) separates a working optimiser from a broken one (random designs of the
    # 30-variable ZDT1 have g ~ 5.5, so random search gives 0: no point reaches f2 < 1.1).
    assert run["hv"][-1] >= 0.70
    assert run["hv"][-1] <= ZDT1_EXACT_HV  # cannot beat the true front
    # Hypervolume of the population front is not guaranteed monotone, but it must have grown.
    assert run["hv"][-1] > run["hv"][len(run["hv"]) // 2] > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("name, exact, bound", [("zdt1", ZDT1_EXACT_HV, 0.85),
                                               ("zdt2", ZDT2_EXACT_HV, 0.50)])
def test_zdt_10000_evaluations(tmp_path, name, exact, bound):
    """10 000 evaluations (population 50 x 200 generations) reach 0.85 on ZDT1, 0.50 on ZDT2."""
    run = _run_study(tmp_path, name, population=50, generations=200)
    assert run["evaluations"] == 10_000
    # Brief: HV >= 0.85 with reference (1.1, 1.1) on ZDT1 (97 % of the exact 0.8767; seed 1
    # gives 0.8566); ZDT2 >= 0.50 (92 % of the exact 0.5433; see the module docstring).
    assert run["hv"][-1] >= bound
    assert run["hv"][-1] <= exact + 1e-12
    # Every front point near the analytic front (x2..xn -> 0 gives g -> 1): f2 within 0.05.
    f1, f2 = run["objectives"][:, 0], run["objectives"][:, 1]
    analytic = 1 - np.sqrt(f1) if name == "zdt1" else 1 - f1**2
    assert np.max(f2 - analytic) < 0.05
    assert np.all(f2 >= analytic - 1e-12)  # nothing beats the true front


def test_bnh_constrained_front_feasible(tmp_path):
    """BNH (Deb 2001): every Pareto point meets both thresholds; front close to pymoo's."""
    from pymoo.indicators.hv import HV
    from pymoo.problems import get_problem

    run = _run_study(tmp_path, "bnh", population=40, generations=40)
    designs = run["designs"]
    assert len(designs) >= 20
    # Recompute the constraints with pymoo's implementation: all g <= 0 (feasible).
    _, G = get_problem("bnh").evaluate(designs, return_values_of=["F", "G"])
    assert np.all(G <= 0.0)
    assert np.all(run["constraints"] <= 0.0)
    # Hypervolume against pymoo's 100-point analytic BNH front, reference (140, 55): a
    # 40-point front after 1600 evaluations reaches at least 97 % of it (it sits on the same
    # curve; the loss is discretisation with fewer points).
    reference = np.array([140.0, 55.0])
    exact = HV(ref_point=reference)(get_problem("bnh").pareto_front())
    assert HV(ref_point=reference)(run["objectives"]) >= 0.97 * exact


def test_dtlz2_matches_pymoo():
    """DTLZ2 (Deb et al. 2002) equals pymoo's implementation at random points (3, 5 objectives)."""
    from pymoo.problems import get_problem

    rng = np.random.default_rng(5)
    for n_obj in (3, 5):
        x = rng.random((20, n_obj + 9))
        reference = get_problem("dtlz2", n_var=n_obj + 9, n_obj=n_obj).evaluate(x)
        ours = np.array([[problem_metrics("dtlz2", row, n_obj)[f"f{i + 1}"]
                          for i in range(n_obj)] for row in x])
        np.testing.assert_allclose(ours, reference, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("n_obj, population, generations", [(3, 36, 60), (4, 35, 80)])
def test_nsga3_dtlz2_front_on_unit_sphere(tmp_path, n_obj, population, generations):
    """NSGA-III on DTLZ2: the analytic front is the unit sphere sum f_i^2 = 1 (Deb et al. 2002)."""
    study = tmp_path / "dtlz2.yaml"
    study.write_text(
        f"kind: optimize\nproblem: {{name: dtlz2, n_obj: {n_obj}}}\n"
        f"algorithm: {{name: nsga3, population: {population}, generations: {generations}}}\n")
    output = tmp_path / "dtlz2.h5"
    result = CliRunner().invoke(app, ["optimize", str(study), "-o", str(output), "--quiet"])
    assert result.exit_code == 0, result.output
    with h5py.File(output, "r") as h5:
        front = h5["pareto/objectives"][()]
    radius = np.linalg.norm(front, axis=1)
    assert front.shape[1] == n_obj and len(front) >= population // 2
    # Nothing can lie inside the sphere (g >= 0); after 2000-2800 evaluations the front is within
    # a few per cent of it (seed 1: mean 1.021 for 3 objectives, 1.030 for 4), so mean < 1.05 and
    # max < 1.15 separate convergence from a broken many-objective path.
    assert np.all(radius >= 1.0 - 1e-12)
    assert radius.mean() < 1.05 and radius.max() < 1.15
