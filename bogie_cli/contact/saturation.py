"""Heuristic saturation of Kalker's linear creep forces (numba functions, reusable in kernels).

Both laws use the cubic of Johnson and Vermeulen (1964) for the resultant tangential force,

    F / (mu N) = u - u^2/3 + u^3/27  for u < 3,   1 otherwise,   u = |F_linear| / (mu N),

which equals 1 - (1 - u/3)^3. They differ in what enters the linear force:

* Shen, Hedrick and Elkins (1983): Kalker's linear forces *with* the spin terms (f23, f33)
  are saturated together, the spin moment scaled by the same factor.
* Vermeulen-Johnson: the original law has no spin; the lateral force uses only f22 and the
  spin moment is zero.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def johnson_vermeulen_factor(linear_force, normal_force, friction_coefficient):
    """Ratio of the saturated to the linear resultant tangential force.

    Parameters
    ----------
    linear_force : float
        Magnitude of the resultant of Kalker's linear creep forces [N].
    normal_force : float
        Normal contact force [N]; no force is transmitted when it is <= 0 [N].
    friction_coefficient : float
        Coulomb friction coefficient mu [1].

    Returns
    -------
    float
        Scale factor in [0, 1] to apply to the linear forces [1].
    """
    if normal_force <= 0.0:
        return 0.0
    limit = friction_coefficient * normal_force
    if linear_force <= 1e-12 * limit:
        return 1.0
    u = linear_force / limit
    if u >= 3.0:
        return 1.0 / u
    return 1.0 - u / 3.0 + u * u / 27.0


@njit(cache=True)
def shen_hedrick_elkins(f11, f22, f23, f33, xi_x, xi_y, spin, normal_force, friction_coefficient):
    """Shen-Hedrick-Elkins creep forces (Kalker linear with spin, saturated).

    Parameters
    ----------
    f11, f22 : float
        Kalker longitudinal and lateral creep coefficients [N].
    f23 : float
        Lateral/spin coupling coefficient [N m].
    f33 : float
        Spin coefficient [N m^2].
    xi_x, xi_y : float
        Longitudinal and lateral creepage [1].
    spin : float
        Spin creepage [1/m].
    normal_force : float
        Normal force [N].
    friction_coefficient : float
        Friction coefficient [1].

    Returns
    -------
    tuple of float
        Longitudinal force Fx [N], lateral force Fy [N], spin moment Mz [N m].
    """
    fx = -f11 * xi_x
    fy = -f22 * xi_y - f23 * spin
    mz = f23 * xi_y - f33 * spin
    eps = johnson_vermeulen_factor((fx * fx + fy * fy) ** 0.5, normal_force,
                                   friction_coefficient)
    return eps * fx, eps * fy, eps * mz


@njit(cache=True)
def vermeulen_johnson(f11, f22, xi_x, xi_y, normal_force, friction_coefficient):
    """Vermeulen-Johnson creep forces (no spin), with Kalker's linear coefficients.

    Parameters
    ----------
    f11, f22 : float
        Kalker longitudinal and lateral creep coefficients [N].
    xi_x, xi_y : float
        Longitudinal and lateral creepage [1].
    normal_force : float
        Normal force [N].
    friction_coefficient : float
        Friction coefficient [1].

    Returns
    -------
    tuple of float
        Longitudinal force Fx [N] and lateral force Fy [N].
    """
    fx = -f11 * xi_x
    fy = -f22 * xi_y
    eps = johnson_vermeulen_factor((fx * fx + fy * fy) ** 0.5, normal_force,
                                   friction_coefficient)
    return eps * fx, eps * fy
