"""Rigid 2-D contact geometry against analytic cases and the Manchester benchmark A-2.2."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from bogie_cli.contact.geometry import contact_geometry, flange_jump, parse_inclination
from bogie_cli.contact.profiles import Profile
from bogie_cli.errors import InputError
from bogie_cli.io.profile_files import read_profile

PROFILES = Path(__file__).resolve().parents[2] / "profiles"

CONE_SLOPE = 0.05
CROWN_RADIUS = 0.3
WHEEL_RADIUS = 0.46


def _cone_wheel():
    s = np.linspace(-0.04, 0.05, 901)
    return Profile(s, -CONE_SLOPE * s, kind="wheel", name="cone 1:20")


def _circle_rail():
    # Crown of radius 0.3 m over |q| <= 25.5 mm, then side faces at slope 10 (cut from the fitted
    # range, used only for the gauge point).
    q = np.linspace(-0.0255, 0.0255, 511)
    h = np.sqrt(CROWN_RADIUS**2 - q**2) - CROWN_RADIUS
    side = np.linspace(0.0256, 0.0275, 20)
    hs = h[-1] - 10.0 * (side - 0.0255)
    return Profile(
        np.concatenate([-side[::-1], q, side]),
        np.concatenate([hs[::-1], h, hs]),
        kind="rail",
        name="R300 crown",
    )


@pytest.fixture(scope="module")
def manchester():
    wheel = read_profile(PROFILES / "s1002_wheel_mbench_v3.prw")
    rail = read_profile(PROFILES / "uic60_rail_mbench_v3_canted_1in40.prr")
    # Manchester Contact Benchmark A-2.2 (REFERENCES): gauge 1435 mm, flange-back 1360 mm,
    # r0 = 460 mm, rail file already canted 1:40 (inclination none).
    return contact_geometry(
        wheel,
        rail,
        gauge=1.435,
        back_to_back=1.360,
        wheel_radius=0.460,
        inclination=0.0,
        y_max=0.010,
        points=401,
    )


def test_cone_on_crown_without_roll_is_exact():
    # Analytic: a cone of slope lambda touches a circular crown where the crown slope equals
    # lambda; with the roll held at zero the contact on the rail does not move and
    # Delta r = 2 lambda y exactly. Tolerance 1e-9 m: the sampled-grid search plus parabolic
    # refinement is exact for a straight wheel generator up to rounding.
    y = np.linspace(-0.004, 0.004, 17)
    g = contact_geometry(
        _cone_wheel(), _circle_rail(), inclination=0.0, lateral_displacement=y,
        wheelset_roll=False, wheel_radius=WHEEL_RADIUS,
    )
    assert np.allclose(g.table.rolling_radius_difference, 2 * CONE_SLOPE * y, atol=1e-9, rtol=0)
    # Contact angle = cone angle on both sides; curvature sums: rolling direction
    # cos(gamma)/(2 r) (Meusnier), lateral 1/(2 R_rail) (cone straight).
    assert np.allclose(g.table.contact_angle, math.atan(CONE_SLOPE), atol=1e-6)
    A = 0.5 * math.cos(math.atan(CONE_SLOPE)) / g.table.rolling_radius
    assert np.allclose(g.table.curvature_longitudinal, A, rtol=1e-9)
    # Lateral curvature sum from the spline of the crown: 0.5 % (spline fit, see test_profiles).
    assert np.allclose(g.table.curvature_lateral, 0.5 / CROWN_RADIUS, rtol=5e-3)


def test_cone_on_crown_with_rigid_roll_first_order():
    # Analytic (first order in the angles): with the rigid roll phi the contact slides on the
    # crown by R phi and the wheel bottom swings by r0 phi, so
    # Delta r = 2 lambda (y + (R + r0) phi) and phi ~ Delta r / (2 b_c), hence
    # Delta r = 2 lambda y / (1 - lambda (R + r0) / b_c), b_c = half the contact-point spacing.
    # The 5 % roll effect is reproduced to 0.2 % (the neglected terms are O(lambda^2)).
    y = np.linspace(-0.003, 0.003, 13)
    g = contact_geometry(
        _cone_wheel(), _circle_rail(), inclination=0.0, lateral_displacement=y,
        wheel_radius=WHEEL_RADIUS,
    )
    t = g.table
    b_c = 0.5 * np.abs(t.rail_contact_lateral[:, 0] - t.rail_contact_lateral[:, 1])
    expected = 2 * CONE_SLOPE * y / (1 - CONE_SLOPE * (CROWN_RADIUS + WHEEL_RADIUS) / b_c)
    nonzero = y != 0
    rel = np.abs(t.rolling_radius_difference[nonzero] / expected[nonzero] - 1)
    assert np.max(rel) < 2e-3
    assert np.all(np.sign(t.wheelset_roll[nonzero]) == np.sign(y[nonzero]))  # left up for y > 0


def test_rigid_solution_touches_without_penetration(manchester):
    # Definition of rigid contact, checked independently of the kernel: at the solved (y, phi)
    # the smallest vertical gaps of the two wheels are equal (one z closes both, so both touch
    # and neither penetrates), on a fine numpy resampling of the profiles (10 um, linear rail
    # interpolation). 2 um = the interpolation error at the R13 gauge corner plus refinement.
    wheel = read_profile(PROFILES / "s1002_wheel_mbench_v3.prw")
    t = manchester.table
    s, rho = wheel.sample(1e-5)
    for k in range(0, t.lateral_displacement.size, 10):
        y, phi = t.lateral_displacement[k], t.wheelset_roll[k]
        minima = []
        for side, sigma in ((0, 1.0), (1, -1.0)):
            Y = sigma * (0.5 * 1.360 + wheel.flange_back_offset + s)
            Z = -(0.460 + rho)
            u, H = manchester.placed_rails[side].sample(1e-5)
            yt = y + Y * np.cos(phi) - Z * np.sin(phi)
            gap = Y * np.sin(phi) + Z * np.cos(phi) - np.interp(sigma * yt, u, H, np.nan, np.nan)
            i = int(np.nanargmin(gap))
            minima.append(gap[i])
            # the minimum lies at the tabulated contact point (0.2 mm; no near-ties on S1002)
            assert s[i] == pytest.approx(manchester.wheel_profile_coordinate[k, side], abs=2e-4)
        assert abs(minima[0] - minima[1]) < 2e-6, (y, minima)
    # The table's wheel-slope contact angle agrees with the rail slope at the contact point
    # (tangency): 1e-3 rad (rail sampled at 20 um, spline slopes).
    assert np.nanmax(np.abs(t.contact_angle - manchester.contact_angle_rail)) < 1e-3


def test_manchester_a22_flange_jump_between_6_and_6p5_mm(manchester):
    # Manchester Contact Benchmark A-2.2 (Shackleton & Iwnicki 2008, REFERENCES): "the contact
    # jumps to the flange between y = 6.0 and 6.5 mm". Our criterion: the largest step of the
    # left contact angle between neighbouring y (0.05 mm grid) lies inside that interval, the
    # contact is on the tread/root (< 25 deg) up to 6.0 mm and on the flange (> 50 deg; the
    # rigid wheelset climbs and the angle falls from 70 deg) from 6.5 mm to 8 mm.
    t = manchester.table
    y = t.lateral_displacement
    angle = t.contact_angle[:, 0]
    k = int(np.argmax(np.diff(angle)))
    assert 0.0060 <= y[k] and y[k + 1] <= 0.0065
    assert np.all(angle[(y >= 0) & (y <= 0.0060 + 1e-12)] < math.radians(25))
    assert np.all(angle[(y >= 0.0065 - 1e-12) & (y <= 0.0080)] > math.radians(50))
    jump = flange_jump(t)
    assert jump is not None and 0.0060 <= jump[0] and jump[1] <= 0.0065
    # mirrored for the right wheel at negative y
    jump_right = flange_jump(t, side=1)
    assert jump_right is not None and -0.0065 <= jump_right[0] and jump_right[1] <= -0.0060


def test_symmetric_pair_is_odd(manchester):
    # Symmetry: for identical left/right profiles, Delta r(-y) = -Delta r(y), the roll is odd
    # and the vertical displacement even. The grid is symmetric; tolerance 1e-9 m (the same
    # numbers are computed in mirrored order; only rounding and the parabolic refinement differ).
    t = manchester.table
    dr = t.rolling_radius_difference
    assert np.allclose(dr, -dr[::-1], atol=1e-9)
    assert np.allclose(t.wheelset_roll, -t.wheelset_roll[::-1], atol=1e-11)
    assert np.allclose(t.wheelset_vertical, t.wheelset_vertical[::-1], atol=1e-9)
    assert np.allclose(t.contact_angle[:, 0], t.contact_angle[::-1, 1], atol=1e-8)
    assert abs(t.wheelset_vertical[200]) < 1e-12  # y = 0 is the reference of the vertical
    assert t.nominal_rolling_radius == pytest.approx(t.rolling_radius[200, 0], abs=1e-12)


def test_two_point_contact_before_a_contact_jump():
    # EN 15302 wheel H on rail A (no roll, as in test_conicity_en15302) has a genuine jump of
    # the left contact from the tread (s ~ +8 mm) to the flange root (s ~ -19 mm) near
    # y = 2.48 mm. Self-consistency of the two-point detection: shortly before the jump the
    # second contact (within 0.1 mm) must be flagged and lie where the contact lands after the
    # jump (within 0.5 mm along the wheel); on the centred wheelset there is a single contact.
    wheel = read_profile(PROFILES / "en15302_wheel_profile_H.dat", kind="wheel")
    rail = read_profile(PROFILES / "en15302_rail_profile_A.dat", kind="rail")
    y = np.array([0.0, 2.40e-3, 2.46e-3, 2.50e-3, 2.56e-3])
    g = contact_geometry(
        wheel, rail, gauge=1.43516, inclination=0.0, lateral_displacement=y,
        wheelset_roll=False,
    )
    t = g.table
    s = g.wheel_profile_coordinate[:, 0]
    assert s[1] > 0 and s[2] > 0 and s[3] < -0.015  # the jump lies between 2.46 and 2.50 mm
    assert t.two_point_contact[2, 0]
    assert g.second_wheel_profile_coordinate[2, 0] == pytest.approx(s[3], abs=5e-4)
    assert t.two_point_contact[3, 0]  # just after: the tread contact is the second one
    assert g.second_wheel_profile_coordinate[3, 0] == pytest.approx(s[2], abs=5e-4)
    assert not np.any(t.two_point_contact[0])


def test_hertz_ellipse_per_unit_load(manchester):
    # Semi-axes scale as N^(1/3): at 10 kN (A-2.2 wheel load) the tread contact ellipse of S1002
    # on UIC60 is a few mm (Hertz, REFERENCES 3.2 check of hertz_contact): between 2 and 10 mm.
    a10 = manchester.ellipse_semi_axis_x_unit_load[200] * 1e4 ** (1 / 3)
    b10 = manchester.ellipse_semi_axis_y_unit_load[200] * 1e4 ** (1 / 3)
    assert np.all((a10 > 2e-3) & (a10 < 10e-3))
    assert np.all((b10 > 1e-3) & (b10 < 10e-3))


def test_parse_inclination_and_bad_input():
    assert parse_inclination("1:40") == pytest.approx(math.atan(1 / 40))
    assert parse_inclination("1:20") == pytest.approx(math.atan(1 / 20))
    assert parse_inclination("none") == 0.0
    for bad in ("1:0", "abc", "2:1"):
        with pytest.raises(InputError):
            parse_inclination(bad)
    with pytest.raises(InputError):
        contact_geometry(_cone_wheel(), _circle_rail(), gauge=-1.0)
    with pytest.raises(InputError):
        contact_geometry(_circle_rail(), _circle_rail())  # a rail given as the wheel


def test_different_left_and_right_wheels_and_rails():
    # Analytic: cones of slopes l1 (left) and l2 (right) with tape-circle radii r1, r2, zero
    # roll: the contact on each crown stays where the crown slope equals the cone slope, so the
    # wheel contact moves by -y (left) and +y (right) along the cone: r_i = r0_i - l_i s_i and
    # d(Delta r)/dy = l1 + l2 exactly (1e-12 m on the radii: same formula, rounding only).
    s = np.linspace(-0.04, 0.05, 901)
    left = Profile(s, -0.05 * s, kind="wheel", name="cone 1:20")
    right = Profile(s, -0.025 * s, kind="wheel", name="cone 1:40")
    y = np.linspace(-0.003, 0.003, 7)
    g = contact_geometry(left, _circle_rail(), wheel_right=right, rail_right=_circle_rail(),
                         wheel_radius=0.46, wheel_radius_right=0.455, inclination=0.0,
                         lateral_displacement=y, wheelset_roll=False)
    t = g.table
    sl, sr = g.wheel_profile_coordinate[:, 0], g.wheel_profile_coordinate[:, 1]
    assert np.allclose(t.rolling_radius[:, 0], 0.46 - 0.05 * sl, atol=1e-12)
    assert np.allclose(t.rolling_radius[:, 1], 0.455 - 0.025 * sr, atol=1e-12)
    # and Delta r grows with slope l1 + l2 (each wheel's contact moves by y along its cone)
    slope = np.polyfit(y, t.rolling_radius_difference, 1)[0]
    assert slope == pytest.approx(0.05 + 0.025, rel=1e-6)
    assert t.rolling_radius_difference[3] == pytest.approx(
        0.46 - 0.455 - 0.05 * sl[3] + 0.025 * sr[3], abs=1e-12)


def test_placed_rail_gauge_point_and_top():
    # Placement contract shared with contact.ecfa: gauge point at gauge/2 (1e-9 m), top at 0.
    from bogie_cli.contact.geometry import place_rail

    rail = read_profile(PROFILES / "en15302_rail_profile_A.dat", kind="rail")
    for incl in (0.0, math.atan(1 / 40), math.atan(1 / 20)):
        placed = place_rail(rail, 1.435, incl)
        assert placed.gauge_point() == pytest.approx(0.7175, abs=1e-9)
        assert placed.rail_top()[1] == pytest.approx(0.0, abs=1e-12)


def test_wheel_running_off_its_profile_gives_nan_rows():
    # The cone is defined for s in [-40, 50] mm and its contact moves by -y: at y = 45 mm the
    # contact would be past the wheel's edge, so that row is NaN and the others are finite.
    y = np.array([0.0, 0.002, 0.045])
    g = contact_geometry(_cone_wheel(), _circle_rail(), inclination=0.0, lateral_displacement=y,
                         wheelset_roll=False)
    assert np.all(np.isfinite(g.table.rolling_radius[:2]))
    assert np.all(np.isnan(g.table.rolling_radius[2]))
    assert np.isnan(g.table.wheelset_roll[2])
