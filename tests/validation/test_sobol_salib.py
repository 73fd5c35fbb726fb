"""Sobol' indices via SALib (Saltelli sampling) against the analytic Ishigami and G values.

References: REFERENCES.md 2.1 Ishigami (S = [0.3139, 0.4424, 0], ST = [0.5576, 0.4424, 0.2437])
and 2.2 Sobol' G (closed form).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bogie_cli.config.gsa import GsaStudy
from bogie_cli.studies import test_functions as tf
from bogie_cli.studies.gsa import analyze_design, build_design, problem_function


def _analyse(data):
    study = GsaStudy.model_validate(data)
    design = build_design(study)
    values = problem_function(study)(design.inputs).reshape(-1, 1, 1)
    return design, analyze_design(study, design, values, ["y"])["y"]


def test_ishigami_sobol_salib_n_2_13():
    pi = math.pi
    design, result = _analyse({
        "kind": "gsa", "problem": "ishigami",
        "inputs": {f"x{i + 1}": f"uniform({-pi}, {pi})" for i in range(3)},
        "method": {"name": "sobol", "samples": 2**13, "seed": 1},
    })
    exact = tf.ishigami_indices()
    assert design.runs == 2**13 * (3 + 2)  # Saltelli without second order: N(n + 2)
    # Saltelli/Jansen estimators at N = 8192 have a standard error of about 0.01 on Ishigami;
    # 0.02 (the brief's tolerance) is two standard errors.
    np.testing.assert_allclose(result["first_order"], exact["first_order"], atol=0.02)
    np.testing.assert_allclose(result["total_order"], exact["total_order"], atol=0.02)
    # The bootstrap confidence half-widths must cover that error size, not be degenerate.
    assert np.all(result["first_order_confidence"] > 0.0)
    assert np.all(result["total_order_confidence"] < 0.05)
    assert exact["first_order"][0] == pytest.approx(0.313905, abs=1e-6)  # REFERENCES value
    assert result["ranking"][0] == "x1"


def test_sobol_g_salib_agrees_with_mdrm_ranking():
    a = [78, 12, 0.5, 2, 97, 33]
    inputs = {f"x{i + 1}": "uniform(0, 1)" for i in range(6)}
    _, sobol_result = _analyse({"kind": "gsa", "problem": {"name": "sobol_g", "a": a},
                                "inputs": inputs,
                                "method": {"name": "sobol", "samples": 2**12, "seed": 3}})
    exact = tf.sobol_g_indices(a)
    # N = 4096: standard error about 0.01-0.015 for the dominant x3; 0.03 is two of them.
    np.testing.assert_allclose(sobol_result["total_order"], exact["total_order"], atol=0.03)
    _, mdrm_result = _analyse({"kind": "gsa", "problem": {"name": "sobol_g", "a": a},
                               "inputs": inputs, "method": {"name": "mdrm", "points": 5}})
    # The three clearly separated inputs (ST 0.80, 0.22, 0.012) rank identically.
    assert sobol_result["ranking"][:3] == mdrm_result["ranking"][:3] == ["x3", "x4", "x2"]


def test_morris_screening_ranks_g_function():
    a = [78, 12, 0.5, 2, 97, 33]
    _, result = _analyse({"kind": "gsa", "problem": {"name": "sobol_g", "a": a},
                          "inputs": {f"x{i + 1}": "uniform(0, 1)" for i in range(6)},
                          "method": {"name": "morris", "trajectories": 40, "levels": 4,
                                     "seed": 2}})
    # mu* of G is proportional to 1/(1+a_i) (analytic for |4x-2| on a 4-level grid):
    # x3 (a=0.5) and x4 (a=2) must lead; Morris is a screening, so only the order is checked.
    assert result["ranking"][:2] == ["x3", "x4"]
    assert result["mu_star"][2] > 3 * result["mu_star"][1]
