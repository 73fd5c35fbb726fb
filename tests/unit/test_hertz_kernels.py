"""Unit checks of the Hertz kernels: numba against numpy/scipy, symmetry, penetration law."""

import math

import numpy as np
import pytest
from scipy import special

from bogie_cli.contact.hertz import (
    approach_from_normal_force,
    combined_modulus,
    elliptic_integrals_nb,
    hertz_contact,
    hertz_contact_nb,
    hertz_stiffness,
    hertz_stiffness_nb,
    normal_force_from_approach,
    normal_force_from_approach_nb,
)

E_STAR = 82.0e9 / (1.0 - 0.28)  # G/(1-nu) for two identical steel bodies [Pa]


@pytest.mark.parametrize("k", [1.0, 0.9, 0.5, 0.1, 1.0e-3])
def test_agm_elliptic_integrals_match_scipy(k):
    big_k, big_e, k_minus_e = elliptic_integrals_nb(k)
    m = 1.0 - k * k
    # scipy's Cephes routines are accurate to ~1e-15; the AGM converges quadratically.
    assert big_k == pytest.approx(special.ellipkm1(k * k), rel=1e-13)
    assert big_e == pytest.approx(special.ellipe(m), rel=1e-13)
    assert k_minus_e == pytest.approx(special.ellipkm1(k * k) - special.ellipe(m), rel=1e-11,
                                      abs=1e-15)


@pytest.mark.parametrize("curvatures", [(0.8464, 2.406), (0.8, 0.2814), (1.0, 1.0), (0.01, 30.0)])
def test_numba_and_numpy_agree(curvatures):
    a, b, delta, p0 = hertz_contact(*curvatures, 80.0e3, E_STAR)
    a2, b2, delta2, p02 = hertz_contact_nb(*curvatures, 80.0e3, E_STAR)
    # both solve the same equations by bisection to ~1e-13 in log(b/a)
    for x, y in ((a, a2), (b, b2), (delta, delta2), (p0, p02)):
        assert float(x) == pytest.approx(y, rel=1e-9)


def test_swapping_curvatures_swaps_axes():
    a, b, delta, p0 = hertz_contact(0.8464, 2.406, 82.0e3, E_STAR)
    a2, b2, delta2, p02 = hertz_contact(2.406, 0.8464, 82.0e3, E_STAR)
    assert float(a) == pytest.approx(float(b2), rel=1e-12)
    assert float(b) == pytest.approx(float(a2), rel=1e-12)
    assert float(delta) == pytest.approx(float(delta2), rel=1e-12)


def test_sphere_limit_is_the_classical_circle():
    # Hertz circle: a^3 = 3 N R / (4 E*), delta = a^2 / R with R = 1/(2A) (Johnson 1985, Eq. 4.22)
    radius = 0.5
    a, b, delta, _ = hertz_contact(1.0 / (2 * radius), 1.0 / (2 * radius), 1.0e4, E_STAR)
    expected = (3 * 1.0e4 * radius / (4 * E_STAR)) ** (1 / 3)
    assert float(a) == pytest.approx(expected, rel=1e-12)
    assert float(b) == pytest.approx(expected, rel=1e-12)
    assert float(delta) == pytest.approx(expected**2 / radius, rel=1e-10)


def test_penetration_law_round_trip_and_scaling():
    geometry = (0.8464, 2.406)
    delta = approach_from_normal_force(*geometry, 82.0e3, E_STAR)
    # N = K delta^1.5 exactly reproduces the load that produced delta
    assert float(normal_force_from_approach(*geometry, delta, E_STAR)) == pytest.approx(
        82.0e3, rel=1e-10)
    k_np = float(hertz_stiffness(*geometry, E_STAR))
    k_nb = hertz_stiffness_nb(*geometry, E_STAR)
    assert k_nb == pytest.approx(k_np, rel=1e-9)
    assert normal_force_from_approach_nb(float(delta), k_nb) == pytest.approx(82.0e3, rel=1e-8)
    assert normal_force_from_approach_nb(-1e-6, k_nb) == 0.0
    # delta ~ N^(2/3): doubling the load multiplies the approach by 2^(2/3)
    delta2 = approach_from_normal_force(*geometry, 164.0e3, E_STAR)
    assert float(delta2 / delta) == pytest.approx(2.0 ** (2.0 / 3.0), rel=1e-10)


def test_vectorised_over_loads_and_zero_load():
    loads = np.array([0.0, 1.0e3, 1.0e5])
    a, b, delta, p0 = hertz_contact(0.8, 0.2814, loads, E_STAR)
    assert a.shape == (3,)
    assert a[0] == 0.0 and delta[0] == 0.0 and p0[0] == 0.0
    assert np.all(np.diff(a) > 0)


def test_combined_modulus_identical_bodies():
    # 1/E* = 2 (1 - nu^2)/E and E = 2 G (1 + nu)  =>  E* = G/(1 - nu)
    g, nu = 82.0e9, 0.28
    assert combined_modulus(2 * g * (1 + nu), nu) == pytest.approx(g / (1 - nu), rel=1e-14)
    assert math.isfinite(combined_modulus(210e9, 0.3, 200e9, 0.25))
