"""Hertz normal contact of two elastic bodies with an elliptic contact patch.

The undeformed gap between the bodies near the initial contact point is ``A x^2 + B y^2`` with
``x`` the rolling direction. Hertz's solution gives an elliptic patch with semi-axes ``a`` (along
x) and ``b`` (along y), the pressure ``p0 sqrt(1 - x^2/a^2 - y^2/b^2)`` and the mutual approach
``delta`` of distant points. With the surface displacement of the half-space under that pressure
written as ``(L - M x^2 - N y^2) / E*`` (Johnson, *Contact Mechanics*, 1985, Sect. 3.6 and 4.2),
and the eccentricity ``e^2 = 1 - (short/long)^2`` of the ellipse,

    L = p0 b K(e),   M = p0 b (K - E) / (e^2 a^2),   N = p0 b ((a/b)^2 E - K) / (e^2 a^2)

(written here for a >= b), contact requires ``A = M / E*``, ``B = N / E*``, ``delta = L / E*``
and the load is ``N = (2/3) pi a b p0``. The ratio ``B/A`` fixes the eccentricity (solved here by
bisection), then the size follows from the load. ``E*`` is the combined modulus
``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2``; for two identical bodies ``E* = G/(1 - nu)``.

Two implementations: numpy/scipy (vectorised, ``scipy.special.ellipk/ellipe``) for tables and
post-processing, and numba kernels (``*_nb``) using the arithmetic-geometric mean for the time
loop. The thesis uses Hertz theory for the normal problem in the wear post-processor (thesis
Sect. 3.3 and Sect. 4.2).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy import special

__all__ = [
    "combined_modulus",
    "hertz_contact",
    "hertz_coefficients_mn",
    "hertz_stiffness",
    "normal_force_from_approach",
    "approach_from_normal_force",
    "elliptic_integrals_nb",
    "hertz_contact_nb",
    "hertz_stiffness_nb",
    "normal_force_from_approach_nb",
]

#: Number of bisection steps on log(b/a); 2^-64 relative bracket, far below double precision needs.
_BISECTION_STEPS = 64
#: Smallest axis ratio searched (ratio of curvatures about 1e7); beyond this Hertz is meaningless.
_MIN_AXIS_RATIO = 1.0e-5


def combined_modulus(
    young_modulus_1, poisson_ratio_1, young_modulus_2=None, poisson_ratio_2=None
):
    """Combined (contact) modulus ``E*`` of two elastic bodies.

    Parameters
    ----------
    young_modulus_1 : float or array_like
        Young's modulus of body 1 (wheel) [Pa].
    poisson_ratio_1 : float or array_like
        Poisson's ratio of body 1 [-].
    young_modulus_2 : float or array_like, optional
        Young's modulus of body 2 (rail); body 1's value if omitted [Pa].
    poisson_ratio_2 : float or array_like, optional
        Poisson's ratio of body 2; body 1's value if omitted [-].

    Returns
    -------
    float or ndarray
        ``E*`` with ``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2`` [Pa].
    """
    if young_modulus_2 is None:
        young_modulus_2 = young_modulus_1
    if poisson_ratio_2 is None:
        poisson_ratio_2 = poisson_ratio_1
    return 1.0 / (
        (1.0 - np.square(poisson_ratio_1)) / young_modulus_1
        + (1.0 - np.square(poisson_ratio_2)) / young_modulus_2
    )


def _k_minus_e_over_m(m):
    """(K(m) - E(m)) / m, accurate also for small parameter m (numpy)."""
    m = np.asarray(m, dtype=float)
    small = m < 1.0e-6
    safe = np.where(small, 0.5, m)
    exact = (special.ellipk(safe) - special.ellipe(safe)) / safe
    # Series K - E = (pi/4) m (1 + 3m/8 + ...), from the hypergeometric series of K and E.
    series = 0.25 * np.pi * (1.0 + 0.375 * m)
    return np.where(small, series, exact)


def _shape_numpy(ratio_short_over_long_curvature):
    """Axis ratio k = short/long and (K-E)/e^2 and K for the curvature ratio r = A_l/A_s <= 1.

    With k the axis ratio and m = e^2 = 1 - k^2, the curvature ratio is
    A_s/A_l = ((1/k^2) E - K) / (K - E), a decreasing function of k that is 1 at k = 1.
    """
    r = np.asarray(ratio_short_over_long_curvature, dtype=float)
    target = 1.0 / r  # A_s / A_l >= 1
    lo = np.full(r.shape, math.log(_MIN_AXIS_RATIO))
    hi = np.zeros(r.shape)
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        k = np.exp(mid)
        m = 1.0 - k * k
        kme = _k_minus_e_over_m(m) * m
        ek = special.ellipe(m)
        ratio = (ek / (k * k) - special.ellipkm1(k * k)) / np.where(kme > 0.0, kme, 1.0)
        ratio = np.where(kme > 0.0, ratio, 1.0)
        too_round = ratio < target  # ratio decreases with k: need a smaller k
        hi = np.where(too_round, mid, hi)
        lo = np.where(too_round, lo, mid)
    k = np.exp(0.5 * (lo + hi))
    k = np.where(target <= 1.0 + 1.0e-14, 1.0, k)
    m = 1.0 - k * k
    return k, _k_minus_e_over_m(m), special.ellipkm1(k * k)


def hertz_contact(curvature_x, curvature_y, normal_force, combined_modulus_value):
    """Hertz solution for a gap ``A x^2 + B y^2`` pressed by a normal force.

    Vectorised over any broadcastable inputs.

    Parameters
    ----------
    curvature_x : float or array_like
        Curvature sum ``A`` in the rolling direction x (gap = A x^2 + B y^2), > 0 [1/m].
    curvature_y : float or array_like
        Curvature sum ``B`` in the lateral direction y, > 0 [1/m].
    normal_force : float or array_like
        Normal force ``N`` pressing the bodies together, >= 0 [N].
    combined_modulus_value : float or array_like
        Combined modulus ``E*`` (see :func:`combined_modulus`; ``G/(1-nu)`` for identical
        bodies) [Pa].

    Returns
    -------
    semi_axis_x : ndarray
        Semi-axis ``a`` of the contact ellipse in the rolling direction [m].
    semi_axis_y : ndarray
        Semi-axis ``b`` in the lateral direction [m].
    approach : ndarray
        Mutual approach ``delta`` of distant points of the two bodies [m].
    peak_pressure : ndarray
        Maximum pressure ``p0 = 3 N / (2 pi a b)`` [Pa].
    """
    A = np.asarray(curvature_x, dtype=float)
    B = np.asarray(curvature_y, dtype=float)
    N = np.asarray(normal_force, dtype=float)
    E = np.asarray(combined_modulus_value, dtype=float)
    A, B, N, E = np.broadcast_arrays(A, B, N, E)
    a_long_along_x = A <= B
    curv_long = np.where(a_long_along_x, A, B)
    curv_short = np.where(a_long_along_x, B, A)
    k, kme_over_m, kk = _shape_numpy(curv_long / curv_short)
    # M = E* A_long  with  p0 = 3N/(2 pi a_l a_s), a_s = k a_l:
    #   3 N (K - E) / (2 pi a_l^3 e^2) = E* A_long
    a_long = np.cbrt(3.0 * N * kme_over_m / (2.0 * np.pi * E * curv_long))
    a_short = k * a_long
    with np.errstate(divide="ignore", invalid="ignore"):
        p0 = np.where(N > 0.0, 1.5 * N / (np.pi * a_long * a_short), 0.0)
    delta = p0 * a_short * kk / E
    a = np.where(a_long_along_x, a_long, a_short)
    b = np.where(a_long_along_x, a_short, a_long)
    return a, b, delta, p0


def approach_from_normal_force(curvature_x, curvature_y, normal_force, combined_modulus_value):
    """Hertz approach ``delta`` for a normal force (inverse of the penetration law).

    Parameters
    ----------
    curvature_x : float or array_like
        Curvature sum ``A`` in the rolling direction [1/m].
    curvature_y : float or array_like
        Curvature sum ``B`` in the lateral direction [1/m].
    normal_force : float or array_like
        Normal force [N].
    combined_modulus_value : float or array_like
        Combined modulus ``E*`` [Pa].

    Returns
    -------
    ndarray
        Approach ``delta`` [m].
    """
    return hertz_contact(curvature_x, curvature_y, normal_force, combined_modulus_value)[2]


def hertz_stiffness(curvature_x, curvature_y, combined_modulus_value):
    """Constant ``K`` of the Hertz penetration law ``N = K delta^1.5``.

    Since ``delta`` is proportional to ``N^(2/3)`` at fixed geometry, ``K = delta(1 N)^-1.5``.

    Parameters
    ----------
    curvature_x : float or array_like
        Curvature sum ``A`` in the rolling direction [1/m].
    curvature_y : float or array_like
        Curvature sum ``B`` in the lateral direction [1/m].
    combined_modulus_value : float or array_like
        Combined modulus ``E*`` [Pa].

    Returns
    -------
    ndarray
        ``K`` [N/m^1.5].
    """
    delta_unit = hertz_contact(curvature_x, curvature_y, 1.0, combined_modulus_value)[2]
    return delta_unit**-1.5


def normal_force_from_approach(curvature_x, curvature_y, approach, combined_modulus_value):
    """Hertz normal force from the approach: ``N = K max(delta, 0)^1.5``.

    Parameters
    ----------
    curvature_x : float or array_like
        Curvature sum ``A`` in the rolling direction [1/m].
    curvature_y : float or array_like
        Curvature sum ``B`` in the lateral direction [1/m].
    approach : float or array_like
        Approach (penetration) ``delta``; no force when <= 0 [m].
    combined_modulus_value : float or array_like
        Combined modulus ``E*`` [Pa].

    Returns
    -------
    ndarray
        Normal force [N].
    """
    stiffness = hertz_stiffness(curvature_x, curvature_y, combined_modulus_value)
    return stiffness * np.maximum(np.asarray(approach, dtype=float), 0.0) ** 1.5


def hertz_coefficients_mn(theta):
    """Classic Hertz coefficients ``m`` and ``n`` as functions of the auxiliary angle theta.

    ``a = m [3 N / (4 E* (A + B))]^(1/3)``, ``b = n`` times the same bracket, with
    ``cos(theta) = |B - A| / (A + B)``; ``m`` belongs to the longer semi-axis (``m >= n``).

    Parameters
    ----------
    theta : float or array_like
        Auxiliary angle, 0 < theta <= pi/2 [rad].

    Returns
    -------
    m : ndarray
        Coefficient of the longer semi-axis [-].
    n : ndarray
        Coefficient of the shorter semi-axis [-].
    """
    c = np.cos(np.asarray(theta, dtype=float))
    A = 0.5 * (1.0 - c)
    B = 0.5 * (1.0 + c)
    # With A + B = 1, N = 1, E* = 1 the bracket is (3/4)^(1/3).
    a, b, _, _ = hertz_contact(A, B, 1.0, 1.0)
    bracket = 0.75 ** (1.0 / 3.0)
    return a / bracket, b / bracket


# ---------------------------------------------------------------------------------------------
# numba kernels for the time loop
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def elliptic_integrals_nb(k_complement):
    """Complete elliptic integrals via the arithmetic-geometric mean.

    Parameters
    ----------
    k_complement : float
        Complementary modulus ``k' = sqrt(1 - m)`` in (0, 1] (here the axis ratio short/long)
        [-].

    Returns
    -------
    K : float
        ``K(m)`` [-].
    E : float
        ``E(m)`` [-].
    K_minus_E : float
        ``K(m) - E(m)`` computed without cancellation (sum of positive terms) [-].
    """
    a = 1.0
    b = k_complement
    m = (1.0 - k_complement) * (1.0 + k_complement)
    c2 = m  # c_0^2
    total = 0.5 * c2  # sum 2^(n-1) c_n^2 starting at n = 0
    power = 0.5
    for _ in range(40):
        a_next = 0.5 * (a + b)
        c = 0.5 * (a - b)
        b = math.sqrt(a * b)
        a = a_next
        power *= 2.0
        total += power * c * c
        if c * c < 1.0e-32 * a * a:
            break
    big_k = 0.5 * math.pi / a
    k_minus_e = big_k * total
    return big_k, big_k - k_minus_e, k_minus_e


@njit(cache=True)
def _axis_ratio_nb(curv_long, curv_short):
    """Axis ratio short/long for curvature sums A_long <= A_short (bisection on log k)."""
    target = curv_short / curv_long
    if target <= 1.0 + 1.0e-14:
        return 1.0
    lo = math.log(_MIN_AXIS_RATIO)
    hi = 0.0
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        k = math.exp(mid)
        big_k, big_e, k_minus_e = elliptic_integrals_nb(k)
        ratio = (big_e / (k * k) - big_k) / k_minus_e
        if ratio < target:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1.0e-13:
            break
    return math.exp(0.5 * (lo + hi))


@njit(cache=True)
def hertz_contact_nb(curvature_x, curvature_y, normal_force, combined_modulus_value):
    """Hertz solution (numba kernel, scalar inputs); see :func:`hertz_contact`.

    Parameters
    ----------
    curvature_x : float
        Curvature sum ``A`` in the rolling direction [1/m].
    curvature_y : float
        Curvature sum ``B`` in the lateral direction [1/m].
    normal_force : float
        Normal force [N].
    combined_modulus_value : float
        Combined modulus ``E*`` [Pa].

    Returns
    -------
    tuple of float
        ``(a, b, delta, p0)``: semi-axes in x and y [m], approach [m], peak pressure [Pa].
    """
    if curvature_x <= curvature_y:
        curv_long = curvature_x
        curv_short = curvature_y
    else:
        curv_long = curvature_y
        curv_short = curvature_x
    k = _axis_ratio_nb(curv_long, curv_short)
    if k >= 1.0:
        kme_over_m = 0.25 * math.pi
        big_k = 0.5 * math.pi
    else:
        big_k, big_e, k_minus_e = elliptic_integrals_nb(k)
        m = (1.0 - k) * (1.0 + k)
        kme_over_m = k_minus_e / m
    a_long = (3.0 * normal_force * kme_over_m / (2.0 * math.pi * combined_modulus_value
                                                  * curv_long)) ** (1.0 / 3.0)
    a_short = k * a_long
    if normal_force > 0.0:
        p0 = 1.5 * normal_force / (math.pi * a_long * a_short)
    else:
        p0 = 0.0
    delta = p0 * a_short * big_k / combined_modulus_value
    if curvature_x <= curvature_y:
        return a_long, a_short, delta, p0
    return a_short, a_long, delta, p0


@njit(cache=True)
def hertz_stiffness_nb(curvature_x, curvature_y, combined_modulus_value):
    """Constant ``K`` of ``N = K delta^1.5`` (numba kernel) [N/m^1.5].

    Parameters
    ----------
    curvature_x : float
        Curvature sum ``A`` in the rolling direction [1/m].
    curvature_y : float
        Curvature sum ``B`` in the lateral direction [1/m].
    combined_modulus_value : float
        Combined modulus ``E*`` [Pa].
    """
    delta_unit = hertz_contact_nb(curvature_x, curvature_y, 1.0, combined_modulus_value)[2]
    return delta_unit**-1.5


@njit(cache=True)
def normal_force_from_approach_nb(approach, stiffness):
    """Hertz penetration law ``N = K max(delta, 0)^1.5`` (numba kernel) [N].

    Parameters
    ----------
    approach : float
        Approach (penetration) ``delta`` [m].
    stiffness : float
        ``K`` from :func:`hertz_stiffness_nb` (precomputed per contact table entry)
        [N/m^1.5].
    """
    if approach <= 0.0:
        return 0.0
    return stiffness * approach * math.sqrt(approach)
