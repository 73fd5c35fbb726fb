"""The second Hertz patch of the elastic real-profile contact (two-point contact, issue 9).

``engine.kernels._second_patch`` on a hand-made table row: Hertz's normal force of the patch
with its hand-over once the two interpenetration regions join, its own longitudinal creepage
from its own rolling radius, and, saturated, Nadal's ratio for its contact angle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bogie_cli.contact.kalker import KALKER_TABLE_E3
from bogie_cli.engine.kernels import _second_patch
from bogie_cli.vehicle.codes import (
    C_CN,
    C_G,
    C_KA,
    C_KS,
    C_MU,
    C_NU,
    C_PA,
    C_PB,
    CT2_A_L,
    CT2_B_L,
    CT2_C11_L,
    CT2_C22_L,
    CT2_C23_L,
    CT2_C33_L,
    CT2_D_L,
    CT2_H_L,
    CT2_K_L,
    CT2_R_L,
    CT2_W_L,
    CT2_Y_L,
    FLAG_SPIN,
    LAW_LINEAR,
    LAW_POLACH,
    N_CONTACT_PARAMS,
    N_CT_ROWS,
)

R0 = 0.46  # nominal rolling radius [m]
SPEED = 20.0  # [m/s]
#: A flange patch: S1002's flank (70 deg), 12 mm above the tape circle radius, Hertz constant
#: and unit-load ellipse of the order of the table's flank values [rad, m, N/m^1.5, m].
ANGLE, RADIUS, STIFFNESS, A1, B1 = math.radians(70.0), R0 + 0.012, 8.0e10, 1.2e-4, 3.0e-5
C11, C22, C23, C33 = 4.5, 3.9, 1.6, 1.0
REACH = 4.0e-5  # approach range before the two interpenetration regions join [m]


def _table(side=0):
    ctab = np.zeros((N_CT_ROWS, 2))
    for row, value in ((CT2_W_L, REACH), (CT2_R_L, RADIUS), (CT2_D_L, ANGLE),
                       (CT2_Y_L, 0.72 * (1 - 2 * side)), (CT2_K_L, STIFFNESS), (CT2_A_L, A1),
                       (CT2_B_L, B1), (CT2_C11_L, C11), (CT2_C22_L, C22), (CT2_C23_L, C23),
                       (CT2_C33_L, C33), (CT2_H_L, 0.0)):
        ctab[row + side] = value
    return ctab, np.array([-1.0, 2.0])


def _params(friction=0.3):
    p = np.zeros(N_CONTACT_PARAMS)
    p[C_G], p[C_NU], p[C_MU] = 8.2e10, 0.28, friction
    p[C_KA], p[C_KS], p[C_PA], p[C_PB] = 1.0, 1.0, 1.0, 0.0  # Polach 2000, constant friction
    p[C_CN] = 0.0
    return p


def _patch(approach, law=LAW_LINEAR, side=0, vy=0.0, vth=0.0, flags=0, radius=None):
    ctab, ctg = _table(side)
    if radius is not None:
        ctab[CT2_R_L + side] = radius
    # Lateral velocity vy [m/s] and pitch rate relative to rolling vth [rad/s]; no yaw, no
    # vertical motion, tangent track.
    return _second_patch(ctab, ctg, KALKER_TABLE_E3, law, flags, _params(), side, 0, 0.5,
                         0.0, vy, 0.0, 0.0, vth, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, SPEED, R0,
                         approach)


def test_normal_force_is_hertz_of_the_patch_handed_over_when_the_regions_join():
    # Reference: Hertz, N = K delta^1.5 with delta the normal approach (vertical approach x
    # cos(contact angle)); times the hand-over weight 1 - approach / W (W: the ridge between
    # the gap minima above the branch's gap), 0 once the regions join. Exact to round-off.
    for approach in (1e-6, 1e-5, 3e-5):
        _, _, q, _, normal, angle, normal_approach = _patch(approach)
        expected = (1 - approach / REACH) * STIFFNESS * (approach * math.cos(ANGLE)) ** 1.5
        assert normal == pytest.approx(expected, rel=1e-12)
        assert normal_approach == pytest.approx(approach * math.cos(ANGLE), rel=1e-14)
        assert angle == ANGLE
        assert q > 0.0
    assert _patch(REACH)[4] == 0.0
    assert _patch(2 * REACH)[4] == 0.0


def test_longitudinal_creepage_of_the_flange_patch_is_its_radius_difference():
    # Reference: Kalker's linear theory (thesis Eq. 15) at the patch's own rolling radius:
    # xi = -(r2 - r0)/r0 for a wheelset rolling at r0, Fx = -f11 xi, f11 = G ab C11 with the
    # ellipse of the patch's own load (a, b = unit-load semi-axes x N^(1/3)). Exact.
    fx, _, _, _, normal, _, _ = _patch(1e-5)
    c = math.sqrt(A1 * B1) * normal ** (1.0 / 3.0)
    f11 = 8.2e10 * c * c * C11
    xi = -(RADIUS - R0) / R0
    assert fx == pytest.approx(-f11 * xi, rel=1e-12)
    # The same patch at the nominal radius has no longitudinal creep.
    assert _patch(1e-5, radius=R0)[0] == 0.0


@pytest.mark.parametrize("side", [0, 1])
def test_saturated_lateral_creep_gives_nadal_for_the_patch_angle(side):
    # Reference: Nadal's limit (REFERENCES 2.3), Y/Q = (tan d - mu)/(1 + mu tan d): the patch's
    # normal force and its saturated creep force mu N projected on the track axes (1.3416 at
    # 70 deg, mu 0.3). Nadal's case is the flange sliding down the rail's gauge face (what a
    # positive angle of attack does to the leading outer wheel), so the friction on the wheel
    # points up the flank; sliding up instead (the wheel climbing) gives the other bound,
    # (tan d + mu)/(1 - mu tan d) = 17.34. No longitudinal creep (the patch at r0), no spin.
    # Polach (2000, constant friction) saturates as F/(mu N) = (2/pi)[eps/(1+eps^2) +
    # atan(eps)] = 1 - O(1/eps^2); at a lateral creepage of 0.5 eps is ~1e4 here, so F is
    # mu N to 1e-6 and both ratios hold to 1e-5.
    sigma = 1.0 - 2.0 * side
    tan_d = math.tan(ANGLE)
    nadal = (tan_d - 0.3) / (1 + 0.3 * tan_d)
    assert nadal == pytest.approx(1.3416, abs=1e-4)
    # Sliding down the flank: the wheel moves away from its flange (left wheel: -y).
    _, lateral, vertical, _, _, _, _ = _patch(1e-5, LAW_POLACH, side, vy=-0.5 * SPEED * sigma,
                                              radius=R0)
    assert -sigma * lateral / vertical == pytest.approx(nadal, rel=1e-5)
    _, lateral, vertical, _, _, _, _ = _patch(1e-5, LAW_POLACH, side, vy=0.5 * SPEED * sigma,
                                              radius=R0)
    assert -sigma * lateral / vertical == pytest.approx((tan_d + 0.3) / (1 - 0.3 * tan_d),
                                                        rel=1e-5)


def test_spin_of_the_flange_patch_follows_its_contact_angle():
    # Reference: thesis Eq. 15, spin creepage -sigma sin(delta)/r0 of a wheel rolling on a
    # contact at angle delta (no yaw rate, tangent track): with spin the linear lateral force
    # gains -f23 phi, f23 = G c^3 C23. Exact.
    _, y0, q0, _, normal, _, _ = _patch(1e-5, LAW_LINEAR, 0, radius=R0)
    _, y1, q1, _, _, _, _ = _patch(1e-5, LAW_LINEAR, 0, radius=R0, flags=FLAG_SPIN)
    c = math.sqrt(A1 * B1) * normal ** (1.0 / 3.0)
    spin = -math.sin(ANGLE) / R0
    fy = -8.2e10 * c**3 * C23 * spin
    assert y1 - y0 == pytest.approx(fy * math.cos(ANGLE), rel=1e-10)
    assert q1 - q0 == pytest.approx(fy * math.sin(ANGLE), rel=1e-10)


def test_wear_outputs_of_the_patch_are_its_creep_forces_and_creepages():
    # Reference: thesis Eq. 14 with Kalker's linear theory on the patch's own ellipse. With no
    # lateral motion and no spin only the longitudinal creepage of its radius is left, xi =
    # -(r2 - r0)/r0, so T gamma = |F_xi xi| = f11 xi^2 (f11 = G c^2 C11, c = sqrt(ab) of the
    # patch's load). Exact to round-off (the same expressions in another order).
    from bogie_cli.engine.kernels import _second_patch_full

    ctab, ctg = _table(0)
    r = _second_patch_full(ctab, ctg, KALKER_TABLE_E3, LAW_LINEAR, 0, _params(), 0, 0, 0.5,
                           0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, SPEED, R0,
                           1e-5)
    fx, normal = r[0], r[4]
    fy, mz, xi, eta, spin = r[7:]
    c = math.sqrt(A1 * B1) * normal ** (1.0 / 3.0)
    f11 = 8.2e10 * c * c * C11
    assert xi == pytest.approx(-(RADIUS - R0) / R0, rel=1e-14)
    assert (eta, spin, fy, mz) == (0.0, 0.0, 0.0, 0.0)
    assert abs(fx * xi) + abs(fy * eta) + abs(mz * spin) == pytest.approx(
        f11 * xi * xi, rel=1e-12)
    # A patch that carries no load (regions joined) reports no creepage either.
    assert _second_patch_full(ctab, ctg, KALKER_TABLE_E3, LAW_LINEAR, 0, _params(), 0, 0, 0.5,
                              0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, SPEED,
                              R0, 2 * REACH)[7:] == (0.0,) * 5
