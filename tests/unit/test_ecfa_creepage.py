"""Creepages of thesis Eq. 15, 24 and 26 against the linear (Wickens/Kalker) formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bogie_cli.contact.creepage import creepages

R0 = 0.46
A = 0.75  # half the contact-point distance [m]
V = 30.0


def _contact(side, contact_angle=0.0, yaw=0.0, roll=0.0):
    """Contact point under a wheel of radius r0 and the rail normal (leaning inwards)."""
    sign = 1.0 if side == 0 else -1.0
    c = np.array([0.0, sign * A, -R0])
    n = np.array([0.0, -sign * math.sin(contact_angle), math.cos(contact_angle)])
    return c, n


@pytest.mark.parametrize("side", [0, 1])
def test_pure_lateral_and_yaw_motion_gives_linear_lateral_creepage(side):
    # Kalker/Wickens linear creepages of a wheelset (e.g. Wickens, Fundamentals of Rail Vehicle
    # Dynamics, 2003, Ch. 2; thesis Eq. 15): nu_eta = y'/V - psi. Small angles (psi = 1 mrad):
    # the exact kinematics differ by O(psi^2) = 1e-6 relative; tolerance 1e-8 absolute on a
    # creepage of ~1e-3.
    c, n = _contact(side)
    y_dot, psi = 0.02, 1.0e-3
    # The contact point of a yawed wheelset: rotate the arm about z.
    arm = np.array([c[0], c[1], c[2]])
    rot = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0],
                    [0, 0, 1]])
    point = rot @ arm
    xi, eta, spin = creepages(point, n, np.zeros(3), [0.0, y_dot, 0.0], psi, 0.0, 0.0, 0.0,
                              V / R0, V)
    assert eta == pytest.approx(y_dot / V - psi, abs=1e-8)
    # Longitudinal: the yaw puts the contact point a*psi behind/ahead; pure rolling at r0 gives
    # nu_xi = 1 - cos(psi) ~ 5e-7 (second order).
    assert abs(xi) < 1e-6
    # Spin with zero contact angle: only the yaw rate contributes (none here).
    assert spin == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("side", [0, 1])
def test_yaw_rate_and_rolling_radius_give_linear_longitudinal_creepage(side):
    # Linear formula: nu_xi = -(r_k - r0)/r0 -/+ a psi'/V (left/right wheel at +/- a); with the
    # contact at radius r_k = r0 + dr. Exact kinematics at zero yaw angle: tolerance 1e-12.
    sign = 1.0 if side == 0 else -1.0
    dr = 2.0e-4
    point = np.array([0.0, sign * A, -(R0 + dr)])
    n = np.array([0.0, 0.0, 1.0])
    psi_dot = 0.05
    xi, eta, spin = creepages(point, n, np.zeros(3), np.zeros(3), 0.0, 0.0, psi_dot, 0.0,
                              V / R0, V)
    assert xi == pytest.approx(-dr / R0 - sign * A * psi_dot / V, abs=1e-12)
    assert eta == pytest.approx(0.0, abs=1e-12)
    # Spin, thesis Eq. 26 at zero contact angle: psi'/V.
    assert spin == pytest.approx(psi_dot / V, abs=1e-12)


@pytest.mark.parametrize("side", [0, 1])
@pytest.mark.parametrize("roll", [0.0, 2.0e-3, -5.0e-3])
def test_spin_matches_thesis_eq26(side, roll):
    # Thesis Eq. 26: phi_L = (1/V){-(theta' + psi' sin phi) sin delta_L + psi' cos phi cos
    # delta_L}, phi_R with +sin delta_R, where delta_k is the contact angle in the (rolled)
    # wheelset frame: a rail normal leaning by delta in the track frame has delta_L = delta -
    # phi and delta_R = delta + phi there. With that, Eq. 26 and our omega . n / V (Eq. 15)
    # are the same expression: tolerance 1e-12 (round-off).
    delta = 0.4
    c, n = _contact(side, delta)
    theta_dot = V / R0
    psi_dot = 0.08
    _, _, spin = creepages(c, n, np.zeros(3), np.zeros(3), 0.0, roll, psi_dot, 0.0, theta_dot,
                           V)
    if side == 0:
        d = delta - roll
        eq26 = (-(theta_dot + psi_dot * math.sin(roll)) * math.sin(d)
                + psi_dot * math.cos(roll) * math.cos(d)) / V
    else:
        d = delta + roll
        eq26 = ((theta_dot + psi_dot * math.sin(roll)) * math.sin(d)
                + psi_dot * math.cos(roll) * math.cos(d)) / V
    assert spin == pytest.approx(eq26, abs=1e-12)


def test_radial_wheelset_in_a_curve_has_curving_creepages():
    # A centred, radial (zero yaw relative to the track frame) wheelset of cylindrical wheels in
    # a curve of radius R = 1/kappa: the inner (left) wheel runs a path shorter by a/R, so
    # nu_xi = -kappa a on the left and +kappa a on the right (Wickens 2003, curving); the
    # track frame's rotation adds the spin kappa cos(delta). Exact kinematics: 1e-12.
    kappa = 1.0 / 600.0
    for side, expected in ((0, -kappa * A), (1, kappa * A)):
        c, n = _contact(side)
        xi, eta, spin = creepages(c, n, np.zeros(3), np.zeros(3), 0.0, 0.0, 0.0, 0.0, V / R0,
                                  V, kappa)
        assert xi == pytest.approx(expected, abs=1e-12)
        assert eta == pytest.approx(0.0, abs=1e-12)
        assert spin == pytest.approx(kappa, abs=1e-12)


def test_mirror_symmetry_of_creepages():
    # Mirroring a motion in the x-z plane (y, psi, phi and their rates change sign) swaps the
    # wheels: longitudinal creepage unchanged, lateral and spin change sign. Exact: 1e-15.
    args = dict(yaw=2e-3, roll=1e-3, yaw_rate=0.03, roll_rate=0.01, spin_rate=V / R0 + 0.2)
    c0, n0 = _contact(0, 0.3)
    c1, n1 = _contact(1, 0.3)
    left = creepages(c0, n0, [0, 1e-3, 0], [0.1, 0.02, 0.001], args["yaw"], args["roll"],
                     args["yaw_rate"], args["roll_rate"], args["spin_rate"], V)
    right = creepages(c1, n1, [0, -1e-3, 0], [0.1, -0.02, 0.001], -args["yaw"], -args["roll"],
                      -args["yaw_rate"], -args["roll_rate"], args["spin_rate"], V)
    assert right[0] == pytest.approx(left[0], abs=1e-15)
    assert right[1] == pytest.approx(-left[1], abs=1e-15)
    assert right[2] == pytest.approx(-left[2], abs=1e-15)
