"""`bogie stability` on the shipped restrained-wheelset benchmark against the closed form.

Reference: REFERENCES.md 2.2, "Critical speed of an elastically restrained single wheelset"
(Routh-Hurwitz on the 4th-order linear model, checked by eigenvalues; tag [D]). Tolerance 0.5 %
as the foundation issue states: the eigenvalue root search converges to 1e-4 relative, so any
larger error is a modelling difference, not numerics.
"""

from __future__ import annotations

import json

import pytest

from tests.cli.conftest import SCENARIOS

BENCHMARK = SCENARIOS / "benchmarks" / "restrained_wheelset.yaml"

ROWS = [  # k_y [N/m], k_psi [N m/rad], lambda [1], V_c [m/s], f [Hz]
    (1e6, 1e6, 0.20, 35.499, 4.3007),
    (5e6, 5e6, 0.20, 79.813, 9.6167),
    (1e6, 1e6, 0.05, 71.046, 4.3007),
]


@pytest.mark.parametrize(("k_y", "k_psi", "conicity", "v_c", "frequency"), ROWS)
def test_critical_speed_matches_closed_form(bogie, k_y, k_psi, conicity, v_c, frequency):
    code, out, err = bogie(
        "stability", BENCHMARK, "--json", "--speed-min", "5", "--speed-max", "150",
        "--set", f"lateral_stiffness={k_y}", "--set", f"yaw_stiffness={k_psi}",
        "--set", f"conicity={conicity}",
    )
    assert code == 0, err
    result = json.loads(out)
    assert result["critical_speed"] == pytest.approx(v_c, rel=5e-3)
    assert result["hunting_frequency"] == pytest.approx(frequency, rel=5e-3)


def test_leaf_names_of_the_benchmark_are_settable(bogie):
    # Every parameter of the closed form is reachable by its leaf name (foundation issue item 9).
    for name, value in [("mass", 1813.0), ("yaw_inertia", 1120.0),
                        ("half_contact_distance", 0.75), ("rolling_radius", 0.46),
                        ("creep_coefficient_longitudinal", 1e7),
                        ("creep_coefficient_lateral", 1e7), ("lateral_stiffness", 1e6),
                        ("yaw_stiffness", 1e6), ("conicity", 0.2)]:
        code, _, err = bogie("validate", BENCHMARK, "--set", f"{name}={value}")
        assert code == 0, (name, err)


def test_stable_model_reports_no_critical_speed(bogie):
    # REFERENCES 2.2: with the Manchester primary stiffnesses used directly (k_y = 2 x 3884 kN/m,
    # k_psi = 2 x 1.0^2 x 31391 kN m/rad) the closed form's denominator is negative, so the
    # model has no Hopf point: the eigenvalue search must find none either.
    code, out, err = bogie("stability", BENCHMARK, "--json", "--speed-min", "5",
                           "--speed-max", "150", "--set", "lateral_stiffness=7.768e6",
                           "--set", "yaw_stiffness=6.2782e7")
    assert code == 0, err
    result = json.loads(out)
    assert result["stable_in_range"] is True
    assert result["critical_speed"] is None


def test_free_wheelset_is_unstable_from_the_lowest_speed(bogie):
    # A free conical wheelset with linear creep has no restoring springs: its kinematic mode is
    # (weakly) unstable at any speed, so there is no critical speed to report in the range.
    code, out, err = bogie("stability", SCENARIOS / "benchmarks" / "free_wheelset.yaml", "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["unstable_at_lowest_speed"] is True
    assert result["critical_speed"] is None and result["stable_in_range"] is False
