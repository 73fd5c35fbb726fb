"""Unit tests of M-DRM quadrature, design bookkeeping, warnings and the GSA study schema.

References: REFERENCES.md "M-DRM: Quadrature nodes per input distribution, and cost" (node rules
and run count) and textbook moments of the uniform, normal, lognormal and truncated normal laws.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from bogie_cli.config.gsa import GsaStudy, parse_distribution
from bogie_cli.errors import InputError
from bogie_cli.io.yaml_files import validate_model
from bogie_cli.studies import mdrm
from bogie_cli.studies import test_functions as tf


def _study(inputs, method=None, problem="sudret_product", **extra):
    data = {"kind": "gsa", "problem": problem, "inputs": inputs,
            "method": method or {"name": "mdrm", "points": 5}, **extra}
    return GsaStudy.model_validate(data)


def _moment(dist_text, points, power):
    dist = _study({"x": dist_text}).inputs[0].distribution
    nodes, weights = mdrm.quadrature(dist, points)
    return float(np.sum(weights * nodes**power)), float(np.sum(weights))


def test_quadrature_weights_and_moments():
    # L-point Gauss rules are exact for polynomials of degree 2L-1 (in z); moments are textbook.
    second, total = _moment("uniform(2, 5)", 3, 2)
    assert total == pytest.approx(1.0, abs=1e-14)  # weights are probabilities (rounding only)
    assert second == pytest.approx((5**3 - 2**3) / (3 * 3), rel=1e-13)  # E[X^2] of U(2,5)
    fourth, _ = _moment("normal(0, 2)", 3, 4)
    assert fourth == pytest.approx(3 * 2**4, rel=1e-13)  # E[X^4] = 3 sigma^4, degree 4 <= 5
    mean, _ = _moment("lognormal(0.1, 0.2)", 9, 1)
    # exp(m + s z) is not a polynomial in z: 9 nodes give about 1e-12 relative error.
    assert mean == pytest.approx(math.exp(0.1 + 0.02), rel=1e-10)


def test_truncated_normal_quadrature_converges_to_scipy_moments():
    # Iso-probabilistic map of Gauss-Hermite nodes; reference: scipy.stats.truncnorm moments.
    text = "truncated_normal(1.0, 0.5, 0.2, 2.5)"
    reference = stats.truncnorm((0.2 - 1.0) / 0.5, (2.5 - 1.0) / 0.5, loc=1.0, scale=0.5)
    mean, _ = _moment(text, 21, 1)
    second, _ = _moment(text, 21, 2)
    # The map F^-1(Phi(z)) has kinks in its derivatives near the bounds: 1e-3 is what 21 nodes
    # reach (checked), loose enough for a design-variable distribution.
    assert mean == pytest.approx(reference.mean(), rel=1e-3)
    assert second == pytest.approx(reference.moment(2), rel=1e-3)


def test_run_count_reuses_centre_when_middle_node_is_cut_point():
    # REFERENCES "cost": 1 + n(L-1) when L is odd, the density symmetric and c the mean.
    uniform = _study({f"x{i}": "uniform(0, 1)" for i in range(4)},
                     {"name": "mdrm", "points": 5})
    design = mdrm.mdrm_design(uniform.inputs, uniform.method)
    assert design.runs == 1 + 4 * 4
    even = _study({f"x{i}": "uniform(0, 1)" for i in range(4)}, {"name": "mdrm", "points": 4})
    assert mdrm.mdrm_design(even.inputs, even.method).runs == 1 + 4 * 4
    # Lognormal cut at the mean: the middle node is the median, so no reuse (1 + nL).
    problem = {"name": "lognormal_product", "exponents": [1.0, 2.0]}
    logn = _study({"x1": "lognormal(0, 0.3)", "x2": "lognormal(0, 0.2)"},
                  {"name": "mdrm", "points": 7}, problem=problem)
    assert mdrm.mdrm_design(logn.inputs, logn.method).runs == 1 + 2 * 7
    median = _study({"x1": "lognormal(0, 0.3)", "x2": "lognormal(0, 0.2)"},
                    {"name": "mdrm", "points": 7, "cut_point": "median"}, problem=problem)
    assert mdrm.mdrm_design(median.inputs, median.method).runs == 1 + 2 * 6


def test_given_cut_point_and_every_row_varies_one_input():
    study = _study({"x1": "uniform(0, 1)", "x2": "uniform(0, 1)"},
                   {"name": "mdrm", "points": 3, "cut_point": "given",
                    "cut_values": {"x1": 0.25, "x2": 0.75}})
    design = mdrm.mdrm_design(study.inputs, study.method)
    np.testing.assert_array_equal(design.inputs[0], [0.25, 0.75])
    differs = np.sum(design.inputs[1:] != design.inputs[0], axis=1)
    assert np.all(differs == 1)  # a cut line moves exactly one input
    assert design.runs == 1 + 2 * 3  # no node of a 3-point rule on U(0,1) is 0.25 or 0.75


def test_cut_point_warning_on_ishigami_and_none_on_sudret():
    # REFERENCES "M-DRM behaviour checked numerically": Ishigami is 0 at its mean.
    pi = math.pi
    ishigami = _study({f"x{i}": f"uniform({-pi}, {pi})" for i in range(3)},
                      {"name": "mdrm", "points": 9}, problem="ishigami")
    design = mdrm.mdrm_design(ishigami.inputs, ishigami.method)
    result = mdrm.mdrm_indices(tf.ishigami(design.inputs), design)
    assert any("near zero" in text for text in result["warnings"])
    assert any("changes sign" in text for text in result["warnings"])
    sudret = _study({f"x{i}": "uniform(0, 1)" for i in range(3)})
    design = mdrm.mdrm_design(sudret.inputs, sudret.method)
    assert mdrm.mdrm_indices(tf.sudret_product(design.inputs), design)["warnings"] == []


def test_additive_shift_changes_mdrm_result():
    # REFERENCES: M-DRM is not invariant to an additive shift (Ishigami + 10 vs + 1000, L = 9).
    pi = math.pi
    study = _study({f"x{i}": f"uniform({-pi}, {pi})" for i in range(3)},
                   {"name": "mdrm", "points": 9}, problem="ishigami")
    design = mdrm.mdrm_design(study.inputs, study.method)
    ten = mdrm.mdrm_indices(tf.ishigami(design.inputs, shift=10.0), design)["first_order"]
    thousand = mdrm.mdrm_indices(tf.ishigami(design.inputs, shift=1000.0), design)["first_order"]
    # Published table values rounded to 3 digits, hence 2e-3.
    np.testing.assert_allclose(ten, [0.128, 0.868, 0.0], atol=2e-3)
    np.testing.assert_allclose(thousand, [0.076, 0.925, 0.0], atol=2e-3)


def test_parse_distribution_forms():
    assert parse_distribution("normal(1e3, 50)") == {"type": "normal", "mean": 1e3, "std": 50.0}
    with pytest.raises(ValueError, match="takes 2 numbers"):
        parse_distribution("uniform(1)")
    with pytest.raises(ValueError, match="unknown distribution"):
        parse_distribution("beta(1, 2)")
    moments = _study({"x": {"type": "lognormal", "mean": 2.0, "cov": 0.1}}).inputs[0]
    assert mdrm.distribution_mean(moments.distribution) == pytest.approx(2.0, rel=1e-14)
    assert mdrm.distribution_std(moments.distribution) == pytest.approx(0.2, rel=1e-12)


@pytest.mark.parametrize(
    ("data", "field_part"),
    [
        ({"inputs": {"x": "uniform(2, 1)"}}, "inputs"),
        ({"inputs": {"x": "uniform(0, 1)"}, "method": {"name": "mdrm", "pointz": 3}}, "pointz"),
        ({"inputs": {"x": "uniform(0, 1)"}, "method": "annealing"}, "method"),
        ({"inputs": {"x": "uniform(0, 1)"}, "problem": "ishigami"}, ""),
    ],
)
def test_invalid_studies_raise_input_error(data, field_part):
    document = {"kind": "gsa", "problem": "sudret_product", **data}
    with pytest.raises(InputError) as caught:
        validate_model(GsaStudy, document, file="study.yaml")
    assert "study.yaml" in str(caught.value)
    assert field_part in str(caught.value)


def test_validation_runs_flag_interactions_the_cut_lines_miss():
    # Ishigami + 10 cut at 0: M-DRM misses the x1-x3 interaction without any other warning
    # (REFERENCES "checked numerically"); the random validation runs must expose it, while the
    # Sudret product (exactly multiplicative) is reproduced by the surrogate to rounding.
    pi = math.pi
    method = {"name": "mdrm", "points": 5, "validation_runs": 50, "validation_seed": 3}
    ishigami = _study({f"x{i}": f"uniform({-pi}, {pi})" for i in range(3)}, method,
                      problem={"name": "ishigami", "shift": 10.0})
    design = mdrm.mdrm_design(ishigami.inputs, ishigami.method)
    assert design.runs == 1 + 3 * 4 + 50 and design.validation_start == 13
    result = mdrm.mdrm_indices(tf.ishigami(design.inputs, shift=10.0), design)
    assert result["surrogate_r2"] < 0.8
    assert any("surrogate explains only" in text for text in result["warnings"])
    sudret = _study({f"x{i}": "uniform(0, 1)" for i in range(3)}, method)
    design = mdrm.mdrm_design(sudret.inputs, sudret.method)
    result = mdrm.mdrm_indices(tf.sudret_product(design.inputs), design)
    # Degree-4 polynomial through 5 nodes reproduces each quadratic factor exactly.
    assert result["surrogate_r2"] == pytest.approx(1.0, abs=1e-10)
    assert result["warnings"] == []
    # Validation rows never change the indices themselves (they are not cut runs).
    np.testing.assert_allclose(result["first_order"], [25 / 91] * 3, atol=1e-12)
