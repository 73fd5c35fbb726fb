"""Polach's creep-force method (Polach 2000, *Proc. IMechE F*; 2005, *Wear* 258) with spin.

Polach integrates the tangential stress over a Hertz ellipse with a linear stress build-up in
adhesion (gradient ``epsilon``) and Coulomb friction in slip:

    F = (2 Q mu / pi) [ kA eps / (1 + (kA eps)^2) + arctan(kS eps) ],
    eps = (1/4) G pi a b c_jj s_C / (Q mu),

with ``s`` the resultant creepage, ``c_jj = sqrt((C11 s_x/s)^2 + (C22 s_y/s)^2)`` (Kalker's
coefficients) and the reduction factors ``kA`` (adhesion area) and ``kS`` (slip area) of the 2005
extension, ``kS <= kA <= 1``; ``kA = kS = 1`` is the 2000 method. The 2005 falling-friction law is
``mu = mu0 [(1 - A) exp(-B w) + A]`` with ``w = V s`` the slip velocity.

Spin enters through the combined creepage (Polach 2000): ``s_yC = s_y + phi a`` when that is
larger in magnitude than ``s_y`` (else ``s_y``), ``s_C = sqrt(s_x^2 + s_yC^2)``, and an added
lateral force

    F_yS = -(9/16) a Q mu K_M [1 + 6.3 (1 - exp(-a/b))] phi / s_C,
    K_M = |eps_M| (delta^3/3 - delta^2/2 + 1/6) - sqrt((1 - delta^2)^3)/3,
    delta = (eps_M^2 - 1)/(eps_M^2 + 1),
    eps_M = (8/3) G b sqrt(ab) C23 s_C / (Q mu [1 + 6.3 (1 - exp(-a/b))]).

For small spin it tends to Kalker's linear ``f23 phi``. The method gives no spin moment; ``Mz``
is returned as 0.

Signs here follow the rest of bogie (forces on the wheel opposing the creepage, as in Kalker's
linear theory ``Fx = -f11 xi``); Polach writes them with the opposite sign.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bogie_cli.contact.kalker import KALKER_TABLE_E3, kalker_coefficients_nb

__all__ = ["polach_nb", "polach", "falling_friction"]


@njit(cache=True)
def falling_friction(static_friction, slip_velocity, ratio_limit, decay):
    """Polach's (2005) friction falling with slip velocity.

    Parameters
    ----------
    static_friction : float
        Maximum friction coefficient mu0 (at zero slip velocity) [-].
    slip_velocity : float
        Magnitude of the slip velocity ``w = V s`` [m/s].
    ratio_limit : float
        ``A = mu_inf / mu0``, ratio of the friction at infinite slip velocity to mu0 [-].
    decay : float
        Exponential decrease coefficient ``B`` [s/m].

    Returns
    -------
    float
        ``mu0 [(1 - A) exp(-B w) + A]`` [-].
    """
    return static_friction * ((1.0 - ratio_limit) * math.exp(-decay * slip_velocity) + ratio_limit)


@njit(cache=True)
def polach_nb(
    semi_axis_x,
    semi_axis_y,
    normal_force,
    friction,
    xi,
    eta,
    phi,
    shear_modulus,
    poisson_ratio,
    reduction_adhesion,
    reduction_slip,
    ratio_limit,
    decay,
    speed,
    table,
):
    """Polach creep forces for one contact (numba kernel).

    Parameters
    ----------
    semi_axis_x : float
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float
        Semi-axis ``b`` lateral [m].
    normal_force : float
        Normal force ``Q`` [N].
    friction : float
        Friction coefficient mu0 (static, if friction falls with slip) [-].
    xi : float
        Longitudinal creepage [-].
    eta : float
        Lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    shear_modulus : float
        Combined shear modulus ``G`` [Pa].
    poisson_ratio : float
        Poisson's ratio [-].
    reduction_adhesion : float
        ``kA`` [-].
    reduction_slip : float
        ``kS`` [-].
    ratio_limit : float
        ``A`` of the falling-friction law; 1 gives constant friction [-].
    decay : float
        ``B`` of the falling-friction law [s/m].
    speed : float
        Rolling speed ``V`` used for the slip velocity ``w = V s`` [m/s].
    table : ndarray
        :data:`bogie_cli.contact.kalker.KALKER_TABLE_E3` [-].

    Returns
    -------
    tuple of float
        ``(Fx [N], Fy [N], Mz [N m])``; ``Mz`` is 0 (not part of the method).
    """
    a = semi_axis_x
    b = semi_axis_y
    q = normal_force
    if not (a > 0.0 and b > 0.0 and q > 0.0 and friction > 0.0):
        return 0.0, 0.0, 0.0
    c11, c22, c23 = kalker_coefficients_nb(a / b, poisson_ratio, table)
    eta_c = eta + phi * a
    if abs(eta_c) <= abs(eta):
        eta_c = eta
    s_c = math.sqrt(xi * xi + eta_c * eta_c)
    if s_c <= 0.0:
        return 0.0, 0.0, 0.0
    mu = falling_friction(friction, speed * s_c, ratio_limit, decay)
    # forces from longitudinal and lateral creepage
    s = math.sqrt(xi * xi + eta * eta)
    fx = 0.0
    fy = 0.0
    if s > 0.0:
        c_jj = math.sqrt((c11 * xi / s) ** 2 + (c22 * eta / s) ** 2)
        eps = 0.25 * shear_modulus * math.pi * a * b * c_jj * s_c / (q * mu)
        ka = reduction_adhesion * eps
        force = 2.0 * q * mu / math.pi * (ka / (1.0 + ka * ka) + math.atan(reduction_slip * eps))
        fx = -force * xi / s_c
        fy = -force * eta / s_c
    # lateral force from spin
    if phi != 0.0:
        shape = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
        eps_m = 8.0 / 3.0 * shear_modulus * b * math.sqrt(a * b) * c23 * s_c / (q * mu * shape)
        e2 = eps_m * eps_m
        delta = (e2 - 1.0) / (e2 + 1.0)
        k_m = abs(eps_m) * (delta**3 / 3.0 - delta**2 / 2.0 + 1.0 / 6.0) - math.sqrt(
            max(0.0, 1.0 - delta * delta) ** 3
        ) / 3.0
        fy += 9.0 / 16.0 * a * q * mu * k_m * shape * phi / s_c
    return fx, fy, 0.0


def polach(
    semi_axis_x,
    semi_axis_y,
    normal_force,
    friction,
    longitudinal_creepage,
    lateral_creepage,
    spin_creepage,
    shear_modulus=8.2e10,
    poisson_ratio=0.28,
    reduction_adhesion=1.0,
    reduction_slip=1.0,
    ratio_limit=1.0,
    decay=0.0,
    speed=0.0,
):
    """Polach creep forces, vectorised over broadcastable inputs.

    Parameters
    ----------
    semi_axis_x : float or array_like
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float or array_like
        Semi-axis ``b`` lateral [m].
    normal_force : float or array_like
        Normal force [N].
    friction : float or array_like
        Friction coefficient mu0 [-].
    longitudinal_creepage : float or array_like
        xi [-].
    lateral_creepage : float or array_like
        eta [-].
    spin_creepage : float or array_like
        phi [1/m].
    shear_modulus : float or array_like
        Combined shear modulus [Pa].
    poisson_ratio : float or array_like
        Poisson's ratio [-].
    reduction_adhesion : float or array_like
        ``kA`` (1 for Polach 2000) [-].
    reduction_slip : float or array_like
        ``kS`` (1 for Polach 2000) [-].
    ratio_limit : float or array_like
        ``A = mu_inf/mu0`` of the falling friction (1: constant friction) [-].
    decay : float or array_like
        ``B`` of the falling friction [s/m].
    speed : float or array_like
        Rolling speed for the slip velocity [m/s].

    Returns
    -------
    Fx, Fy, Mz : ndarray
        Forces on the wheel [N]; Mz is zero [N m].
    """
    arrays = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (
            semi_axis_x, semi_axis_y, normal_force, friction, longitudinal_creepage,
            lateral_creepage, spin_creepage, shear_modulus, poisson_ratio, reduction_adhesion,
            reduction_slip, ratio_limit, decay, speed,
        ))
    )
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(v).ravel() for v in arrays]
    out = np.empty((3, flat[0].size))
    _polach_many(*flat, KALKER_TABLE_E3, out)
    return out[0].reshape(shape), out[1].reshape(shape), out[2].reshape(shape)


@njit(cache=True)
def _polach_many(a, b, n, mu, xi, eta, phi, g, nu, ka, ks, big_a, big_b, v, table, out):
    for k in range(a.size):
        f = polach_nb(a[k], b[k], n[k], mu[k], xi[k], eta[k], phi[k], g[k], nu[k], ka[k], ks[k],
                      big_a[k], big_b[k], v[k], table)
        out[0, k] = f[0]
        out[1, k] = f[1]
        out[2, k] = f[2]
