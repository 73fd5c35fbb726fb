"""Alignment: clothoid geometry against analytic results, cant sign, cant deficiency."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid
from scipy.special import fresnel

from bogie_cli.errors import InputError
from bogie_cli.track.alignment import (
    balancing_speed,
    cant_deficiency,
    curve,
    equilibrium_cant,
    resolve_alignment,
    tangent,
    track_plane_lateral_acceleration,
    transition,
)
from bogie_cli.track.build import build_tables

R = 1200.0  # [m]
L = 100.0  # [m] clothoid length


def _entry_alignment(radius=R, length=L, cant=0.0, direction="left"):
    return resolve_alignment([tangent(50.0), transition(length),
                              curve(radius, 300.0, cant, direction)])


def test_clothoid_curvature_is_linear_and_continuous():
    a = _entry_alignment()
    s = np.linspace(50.0, 150.0, 1001)
    kappa = a.curvature(s)
    # Analytic: kappa(s) = (s - 50) / (R L) on the clothoid; exact up to round-off.
    np.testing.assert_allclose(kappa, (s - 50.0) / (R * L), rtol=0, atol=1e-15)
    # Continuity at both ends of the transition (tangent -> clothoid -> curve).
    eps = 1e-9
    for s_joint, expected in ((50.0, 0.0), (150.0, 1.0 / R)):
        left, right = a.curvature(np.array([s_joint - eps, s_joint + eps]))
        assert abs(left - expected) < 1e-12 and abs(right - expected) < 1e-12
    theta = a.heading(np.array([150.0 - eps, 150.0 + eps]))
    # Heading continuous: the jump over 2 eps is kappa * 2 eps = 1.7e-12 rad.
    assert abs(theta[1] - theta[0]) < 2.0 * eps / R * 1.001


def test_clothoid_end_offset_small_angle_is_L2_over_6R():
    a = _entry_alignment()
    # Analytic: y'' = kappa = s/(R L) integrated twice from a tangent gives L^2/(6R) at s = L.
    # The implementation integrates the piecewise-linear curvature in closed form, so 1e-6
    # relative (the brief's tolerance) is far above its round-off.
    y = a.lateral_offset_small_angle(np.array([50.0 + L]))[0]
    assert y == pytest.approx(L**2 / (6.0 * R), rel=1e-6)


def test_sampled_track_tables_give_L2_over_6R():
    # Same check through the engine's tables: double trapezoid integration of the sampled
    # curvature. Trapezoid error of the second integral is h^2/12 * (1/R) -> relative
    # h^2 / (2 L^2) = 1.25e-7 for h = 0.05 m, below the 1e-6 tolerance of the brief.
    h = 0.05
    t = build_tables([tangent(50.0), transition(L), curve(R, 300.0)], length=200.0, step=h,
                     seed=0)
    s = t.distance
    theta = cumulative_trapezoid(t.curvature, s, initial=0.0)
    y = cumulative_trapezoid(theta, s, initial=0.0)
    y_end = np.interp(50.0 + L, s, y)
    assert y_end == pytest.approx(L**2 / (6.0 * R), rel=1e-6)


def test_clothoid_exact_plan_coordinates_match_fresnel_integrals():
    # Exact clothoid with A^2 = R L: x = A sqrt(pi) C(u), y = A sqrt(pi) S(u),
    # u = s / (A sqrt(pi)) (scipy.special.fresnel, an independent implementation).
    # Tolerance 1e-9 relative: both sides are accurate to ~1e-13; margin for round-off.
    for radius, length in ((1200.0, 100.0), (150.0, 80.0)):
        a = resolve_alignment([transition(length), curve(radius, 10.0)])
        aa = np.sqrt(radius * length)
        s = np.linspace(1.0, length, 7)
        sfr, cfr = fresnel(s / (aa * np.sqrt(np.pi)))
        x, y = a.plan_coordinates(s)
        np.testing.assert_allclose(x, aa * np.sqrt(np.pi) * cfr, rtol=1e-9)
        np.testing.assert_allclose(y, aa * np.sqrt(np.pi) * sfr, rtol=1e-9)
        # Series of the clothoid, y(L) = L^2/(6R) (1 - L^2/(56 R^2) + ...); the next term is
        # (L/R)^4 / 7040 relative, below 1e-6 for these cases except the sharp one (3e-4).
        tol = 1e-6 if length / radius < 0.1 else 1e-3
        y_end = a.plan_coordinates(np.array([length]))[1][0]
        assert y_end == pytest.approx(length**2 / (6 * radius)
                                      * (1 - length**2 / (56 * radius**2)), rel=tol)


def test_circular_curve_plan_coordinates_are_an_arc():
    # After the entry clothoid, every point of the curve lies at distance R from one centre.
    a = _entry_alignment()
    s = np.linspace(150.0, 450.0, 50)
    x, y = a.plan_coordinates(s)
    theta = a.heading(s)
    cx, cy = x - R * np.sin(theta), y + R * np.cos(theta)
    np.testing.assert_allclose(cx, cx[0], atol=1e-8)  # geometric identity, round-off only
    np.testing.assert_allclose(cy, cy[0], atol=1e-8)
    np.testing.assert_allclose(np.hypot(x - cx[0], y - cy[0]), R, rtol=1e-12)


def test_cant_sign_convention_and_linear_ramp():
    # CONVENTIONS: left curve with normal cant -> cant_angle < 0 (right rail up); right curve
    # -> cant_angle > 0. cant_angle = arcsin(cant / b), b = 1.5 m.
    cant = 0.150
    for direction, sign in (("left", -1.0), ("right", 1.0)):
        a = _entry_alignment(cant=cant, direction=direction)
        phi_curve = a.cant_angle(np.array([300.0]))[0]
        assert phi_curve == pytest.approx(sign * np.arcsin(cant / 1.5), rel=1e-14)
        assert np.sign(a.curvature(np.array([300.0]))[0]) == -sign
        # Linear superelevation ramp on the clothoid, exact.
        s = np.linspace(50.0, 150.0, 11)
        np.testing.assert_allclose(a.superelevation(s), sign * cant * (s - 50.0) / L,
                                   atol=1e-15)


def test_s_curve_reverses_curvature_and_cant_through_zero():
    a = resolve_alignment([tangent(100.0), transition(50.0), curve(800.0, 100.0, 0.1, "left"),
                           transition(200.0), curve(600.0, 100.0, 0.12, "right"),
                           transition(50.0), tangent(100.0)])
    mid = np.array([250.0, 450.0])  # start and end of the reverse transition
    np.testing.assert_allclose(a.curvature(mid), [1 / 800.0, -1 / 600.0], rtol=1e-14)
    np.testing.assert_allclose(a.superelevation(mid), [-0.1, 0.12], rtol=1e-14)
    # Linear reverse clothoid: curvature zero where the straight line between them crosses 0.
    s0 = 250.0 + 200.0 * (1 / 800.0) / (1 / 800.0 + 1 / 600.0)
    assert abs(a.curvature(np.array([s0]))[0]) < 1e-15


def test_track_continues_as_tangent_only_from_tangent_or_transition():
    # Ends with a transition back to tangent: continuing is allowed and gives zero curvature.
    t = build_tables([tangent(10.0), transition(20.0), curve(500.0, 30.0, 0.05),
                      transition(20.0)], length=200.0, step=0.5, seed=0, start=-20.0)
    assert t.curvature[-1] == 0.0 and t.cant_angle[-1] == 0.0
    assert t.curvature[0] == 0.0
    with pytest.raises(InputError) as info:
        build_tables([tangent(10.0), transition(20.0), curve(500.0, 30.0, 0.05)],
                     length=200.0, step=0.5, seed=0)
    assert info.value.field == "sections"


def test_bad_sections_raise_input_error():
    with pytest.raises(InputError) as info:
        curve(-300.0, 100.0)
    assert info.value.field == "radius"
    with pytest.raises(InputError):
        tangent(0.0)
    with pytest.raises(InputError):
        curve(300.0, 100.0, direction="up")
    with pytest.raises(InputError) as info:
        resolve_alignment([tangent(10.0), transition(10.0), transition(10.0)])
    assert info.value.field == "sections.1"
    with pytest.raises(InputError) as info:
        resolve_alignment([curve(300.0, 10.0, cant=1.6)])
    assert info.value.field == "sections.0.cant"


def test_cant_deficiency_matches_en13803_practice_formula():
    # Railway practice (EN 13803): equilibrium cant h = 11.8 V^2 / R, V [km/h], R [m], h [mm],
    # for 1500 mm rail-centre distance. 11.8 is 1500 / (3.6^2 g) = 11.797 rounded to 3
    # significant digits, hence the 0.1 % tolerance.
    v_kmh, radius, cant = 160.0, 1200.0, 0.150
    expected = 11.8 * v_kmh**2 / radius * 1e-3 - cant
    assert cant_deficiency(v_kmh / 3.6, radius, cant) == pytest.approx(expected, rel=1e-3)
    assert equilibrium_cant(200 / 3.6, 1200.0) == pytest.approx(11.8 * 200**2 / 1200 * 1e-3,
                                                               rel=1e-3)
    vb = balancing_speed(radius, cant)
    assert abs(cant_deficiency(vb, radius, cant)) < 1e-12  # inverse of each other, exact


def test_track_plane_acceleration_is_zero_at_exact_balance():
    # Exact balance in the conventions' formula: V^2 / R = g tan(phi) (analytic), with the
    # sign of CONVENTIONS (left curve, cant_angle < 0).
    radius, phi = 1200.0, -np.arcsin(0.15 / 1.5)
    v = np.sqrt(9.81 * radius * np.tan(-phi))
    a = track_plane_lateral_acceleration(v, 1 / radius, phi)
    assert abs(a) < 1e-12
    # Faster than balance: outward (negative, to the right) in a left curve.
    assert track_plane_lateral_acceleration(1.2 * v, 1 / radius, phi) < 0.0
    # Small-angle practice vs exact: a_y ~ -g I / b at speed V (I cant deficiency); the two
    # differ by O(phi^2) ~ 1 %, which bounds the tolerance.
    v2 = 160 / 3.6
    a2 = track_plane_lateral_acceleration(v2, 1 / radius, phi)
    assert a2 == pytest.approx(-9.81 * cant_deficiency(v2, radius, 0.15) / 1.5, rel=0.02)
