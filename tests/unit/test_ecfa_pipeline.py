"""Wear pipeline (thesis Fig. 6): search -> Hertz -> creepage -> FASTSIM -> Eq. 14, checked on a
cylinder-on-crown wheelset where every step has a closed form."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.contact import ecfa
from bogie_cli.contact.hertz import hertz_contact
from bogie_cli.contact.kalker import creep_coefficients
from bogie_cli.contact.wear_pipeline import (
    WearSettings,
    rigid_contact_states,
    run_wear_pipeline,
)
from bogie_cli.errors import InputError
from bogie_cli.wear_postprocessor import wear_metrics_from_arrays

R0 = 0.46
CROWN = 0.3
V = 30.0
G = 82.0e9
NU = 0.28


def _setup():
    s = np.linspace(-0.07, 0.07, 141)
    wheel = ecfa.ProfileSpline.from_points(s, np.full_like(s, R0))
    u = np.linspace(-0.03, 0.03, 601)
    rail = ecfa.ProfileSpline.from_points(u, np.sqrt(CROWN**2 - u**2) - CROWN)
    return wheel, rail, ecfa.TrackGeometry(0.75, 0.75, -R0, 0.0, R0)


def _run(lateral_velocity, penetration=1.0e-4, n=50, speed=V):
    wheel, rail, track = _setup()
    t = np.arange(n) * 1.0e-3
    states = np.zeros((1, n, 12))
    states[0, :, 2] = -penetration
    states[0, :, 7] = lateral_velocity
    result = run_wear_pipeline(t, speed, states, np.zeros((1, n, 6)), wheel, rail, track,
                               WearSettings(shear_modulus=G, poisson_ratio=NU, grid=(40, 40)))
    return t, result


def test_normal_force_is_hertz_of_the_penetration():
    # Cylinder r0 on a crown of radius R pressed delta = 0.1 mm: gap A x^2 + B y^2 with
    # A = 1/(2 r0), B = 1/(2 R) (cylinder straight laterally; Johnson 1985, Sect. 4.2). The
    # force N must be the one whose Hertz approach
    # is delta (contact.hertz, E* = G/(1-nu) for identical steels). Tolerance 1e-7 relative:
    # the pipeline takes the curvature sums from the fitted profile splines, which reproduce
    # 1/(2 r0) and 1/(2 R) only to about 1e-8 (the numba and scipy Hertz kernels themselves
    # agree to 1e-9, tests/unit/test_hertz_kernels.py).
    t, result = _run(0.0)
    a = {k: v[0][:, 0] for k, v in result.arrays.items() if v[0].ndim == 4}
    normal = a["normal_force"]
    assert np.all(a["in_contact"][:, :, 0])
    n_force = normal[0, 0, 0]
    approach = hertz_contact(0.5 / R0, 0.5 / CROWN, n_force, G / (1.0 - NU))[2]
    assert approach == pytest.approx(1.0e-4, rel=1e-7)
    np.testing.assert_allclose(normal[:, :, 0], n_force, rtol=1e-12)  # both wheels, all t
    assert np.all(normal[:, :, 1] == 0.0)  # convex pair: a single contact per wheel


def test_small_lateral_creepage_gives_kalker_linear_force():
    # nu_eta = y'/V = 1e-5 (no yaw), far below saturation (mu N / f22 ~ 1e-3): FASTSIM's
    # flexibility is chosen so that its small-creepage force equals Kalker's linear theory,
    # F_eta = -f22 nu_eta with f22 = G a b C22 (contact.kalker). Tolerance 2 % for the 40 x 40
    # discretisation. Dissipation (Eq. 14) = -F nu = f22 nu^2 > 0.
    nu = 1.0e-5
    t, result = _run(nu * V)
    a = {k: v[0][:, 0] for k, v in result.arrays.items() if v[0].ndim == 4}
    eta = a["creepage_lateral"][:, :, 0]
    np.testing.assert_allclose(eta, nu, rtol=1e-9)  # thesis Eq. 15: (y'/V) exactly here
    np.testing.assert_allclose(a["creepage_longitudinal"][:, :, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(a["creepage_spin"][:, :, 0], 0.0, atol=1e-12)
    semi_a = a["semi_axis_x"][0, 0, 0]
    semi_b = a["semi_axis_y"][0, 0, 0]
    f11, f22, f23 = creep_coefficients(semi_a, semi_b, G, NU)
    fy = a["creep_force_lateral"][:, :, 0]
    np.testing.assert_allclose(fy, -f22 * nu, rtol=0.02)
    np.testing.assert_allclose(a["energy_dissipation"][:, :, 0], f22 * nu**2, rtol=0.02)
    metrics = wear_metrics_from_arrays(t, V, result.arrays, WearSettings())
    # Gamma_w (Eq. 16) of a constant wear number is that number; per wheel, max over wheels.
    assert metrics["energy_rms"][0] == pytest.approx(f22 * nu**2, rel=0.02)
    assert metrics["energy_rms_total"][0] == pytest.approx(2 * f22 * nu**2, rel=0.02)


def test_large_lateral_creepage_saturates_at_coulomb():
    # nu_eta = 0.05 saturates the contact fully: |F| = mu N (Coulomb bound of FASTSIM), to
    # 1 % (the parabolic bound integrates to N exactly in the limit).
    t, result = _run(0.05 * V)
    a = {k: v[0][:, 0] for k, v in result.arrays.items() if v[0].ndim == 4}
    fy = a["creep_force_lateral"][:, :, 0]
    n_force = a["normal_force"][:, :, 0]
    np.testing.assert_allclose(np.abs(fy), 0.3 * n_force, rtol=0.01)


def test_bad_arrays_are_input_errors():
    wheel, rail, track = _setup()
    with pytest.raises(InputError, match="states"):
        run_wear_pipeline(np.arange(3.0), V, np.zeros((1, 3, 5)), np.zeros((1, 3, 6)), wheel,
                          rail, track)
    with pytest.raises(InputError, match="time"):
        run_wear_pipeline(np.zeros(3), V, np.zeros((1, 3, 12)), np.zeros((1, 3, 6)), wheel,
                          rail, track)
    with pytest.raises(InputError, match="speed"):
        run_wear_pipeline(np.arange(3.0), -1.0, np.zeros((1, 3, 12)), np.zeros((1, 3, 6)),
                          wheel, rail, track)
    with pytest.raises(InputError, match="grid"):
        run_wear_pipeline(np.arange(3.0), V, np.zeros((1, 3, 12)), np.zeros((1, 3, 6)), wheel,
                          rail, track, WearSettings(grid=(1, 500)))


def test_stored_normal_force_replaces_hertz():
    # Thesis Sect. 3.3.4: the normal force "can either be obtained using the SIMPACK output, or
    # using the Hertzian contact theory". With stored wheel forces, a single contact carries the
    # stored force exactly, and the Hertz ellipse is that of this force (a ~ N^(1/3)).
    wheel, rail, track = _setup()
    n = 20
    t = np.arange(n) * 1.0e-3
    states = np.zeros((1, n, 12))
    states[0, :, 2] = -1.0e-4
    stored = np.full((1, n, 2), 50.0e3)
    result = run_wear_pipeline(t, V, states, np.zeros((1, n, 6)), wheel, rail, track,
                               WearSettings(shear_modulus=G, poisson_ratio=NU),
                               stored_normal_force=stored)
    normal = result.arrays["normal_force"][0][:, 0, :, 0]
    np.testing.assert_allclose(normal, 50.0e3, rtol=1e-12)
    a_semi = result.arrays["semi_axis_x"][0][0, 0, 0, 0]
    expected = hertz_contact(0.5 / R0, 0.5 / CROWN, 50.0e3, G / (1.0 - NU))[0]
    # Tolerance 1e-7: the pipeline's curvature sums come from the fitted profile splines
    # (about 1e-8 from the analytic 1/(2 r0), 1/(2 R)); the Hertz kernels agree to 1e-9.
    assert a_semi == pytest.approx(float(expected), rel=1e-7)


def test_right_wheel_of_its_own_radius():
    # Per-side profiles through the pipeline: a right cylinder of radius 0.45 m (left 0.46 m),
    # each on its own crown placed to touch at z = 0, pressed 0.1 mm. Each wheel's Hertz force
    # is that of its own radius (A = 1/(2 r), as test_normal_force_is_hertz_of_the_penetration,
    # 1e-7), and with the nominal spin V / r_m of the mean radius r_m the longitudinal
    # creepages are those of pure rolling, 1 - r / r_m (test_ecfa_creepage's linear formula
    # -(r - r0)/r0 with r0 = r_m; exact kinematics here: 1e-12).
    wheel, rail, track = _setup()
    radius_right = 0.45
    s = np.linspace(-0.07, 0.07, 141)
    wheel_right = ecfa.ProfileSpline.from_points(s, np.full_like(s, radius_right))
    track_right = ecfa.TrackGeometry(0.75, 0.75, -radius_right, 0.0, radius_right)
    n = 10
    t = np.arange(n) * 1.0e-3
    states = np.zeros((1, n, 12))
    states[0, :, 2] = -1.0e-4
    result = run_wear_pipeline(t, V, states, np.zeros((1, n, 6)), wheel, rail, track,
                               WearSettings(shear_modulus=G, poisson_ratio=NU),
                               right=(wheel_right, rail, track_right))
    normal = result.arrays["normal_force"][0][0, 0, :, 0]
    for side, radius in ((0, R0), (1, radius_right)):
        approach = hertz_contact(0.5 / radius, 0.5 / CROWN, normal[side], G / (1.0 - NU))[2]
        assert approach == pytest.approx(1.0e-4, rel=1e-7)
    mean = 0.5 * (R0 + radius_right)
    xi = result.arrays["creepage_longitudinal"][0][:, 0, :, 0]
    np.testing.assert_allclose(xi[:, 0], 1.0 - R0 / mean, atol=1e-12)
    np.testing.assert_allclose(xi[:, 1], 1.0 - radius_right / mean, atol=1e-12)


def test_rigid_placement_matches_the_independent_rigid_pose():
    # On nominal rails the Newton placement (analytic rigid-body Jacobian, all samples at once)
    # must land where ecfa.rigid_contact_pose (finite-difference Newton, one pose at a time)
    # puts the wheelset 1 um deep: S1002/UIC60, tread and flange-root positions, yawed.
    # 1e-9 m / 1e-9 rad: both converge to 1e-11 m in penetration; the Jacobians differ, the
    # solution may not.
    from pathlib import Path

    from bogie_cli.io.profile_files import read_profile

    profiles = Path(__file__).resolve().parents[2] / "profiles"
    wheel, rail, track = ecfa.contact_setup(
        read_profile(profiles / "s1002_wheel_mbench_v3.prw"),
        read_profile(profiles / "uic60_rail_mbench_v3_canted_1in40.prr"), 1.435, 1.360, 0.460,
        inclination=0.0)
    ys = np.array([0.0, 2.0e-3, -3.5e-3, 5.0e-3, -6.0e-3])
    yaws = np.array([0.0, 1.0e-3, -2.0e-3, 0.5e-3, 0.0])
    states = np.zeros((ys.size, 12))
    states[:, 1] = ys
    states[:, 3] = yaws
    time = np.arange(ys.size) * 1.0e-3
    placed, residual = rigid_contact_states(time, states, np.zeros((ys.size, 6)), wheel, rail,
                                            track, depth=1.0e-6, iterations=12)
    assert residual < 1e-10
    for k in range(ys.size):
        z, roll = ecfa.rigid_contact_pose(ys[k], yaws[k], wheel, rail, track, penetration=1e-6)
        assert placed[k, 2] == pytest.approx(z, abs=1e-9)
        assert placed[k, 4] == pytest.approx(roll, abs=1e-9)
    np.testing.assert_allclose(placed[:, 8], np.gradient(placed[:, 2], time))


def test_hertz_of_the_pipeline_is_that_of_contact_hertz_bit_for_bit():
    # The pipeline computes each contact's Hertz stiffness and semi-axes from one bisection
    # of the axis ratio (wear_pipeline._hertz_shape_nb); the reference is contact.hertz itself
    # (hertz_stiffness_nb, hertz_contact_nb), whose arithmetic it repeats: any difference, even
    # of one unit in the last place, would change bogie wear's stored numbers.
    from bogie_cli.contact.hertz import hertz_contact_nb, hertz_stiffness_nb
    from bogie_cli.contact.wear_pipeline import _hertz_from_shape_nb, _hertz_shape_nb

    rng = np.random.default_rng(3)
    modulus = 82.0e9 / (1.0 - 0.28)
    # Curvature sums of wheel/rail patches (tread 0.5-5 1/m, flange up to 40 1/m), equal
    # ones (circular patch, k = 1) and both orders of A and B.
    pairs = [(1.0, 1.0), (3.0, 0.5), (0.5, 3.0)] + [tuple(v) for v in
                                                    10.0 ** rng.uniform(-0.5, 1.6, (200, 2))]
    for cx, cy in pairs:
        force = float(rng.uniform(1.0e3, 1.2e5))
        shape = _hertz_shape_nb(cx, cy)
        a, b, delta = _hertz_from_shape_nb(cx, cy, force, modulus, *shape)
        ref = hertz_contact_nb(cx, cy, force, modulus)
        assert (a, b, delta) == ref[:3]
        stiffness = _hertz_from_shape_nb(cx, cy, 1.0, modulus, *shape)[2] ** -1.5
        assert stiffness == hertz_stiffness_nb(cx, cy, modulus)
