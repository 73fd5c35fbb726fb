"""The time loop's arrangement of Polach's method (``polach_ellipse_nb``: shared reciprocals,
reused resultant creepage, no exponential at B = 0) is the formulas of the module docstring.

Reference: the equations of Polach (2000, 2005) as written in ``bogie_cli/contact/polach.py``'s
docstring, evaluated here directly with numpy (each quotient its own division), with the same
Kalker coefficients. Tolerance 1e-13 of mu Q: the two evaluations differ only by rounding (a few
units in the last place of each of about ten operations on terms of order mu Q); any change of
a formula (a factor, a sign, a missing term) shows at 1e-4 or more on this grid.
"""

import numpy as np
import pytest

from bogie_cli.contact.kalker import kalker_coefficients
from bogie_cli.contact.polach import polach

G = 8.2e10
NU = 0.28


def _direct(a, b, q, mu0, xi, eta, phi, k_a, k_s, big_a, big_b, speed):
    c11, c22, c23 = kalker_coefficients(a / b, NU)
    eta_c = np.where(np.abs(eta + phi * a) > np.abs(eta), eta + phi * a, eta)
    s_c = np.sqrt(xi**2 + eta_c**2)
    mu = mu0 * ((1.0 - big_a) * np.exp(-big_b * speed * s_c) + big_a)
    s = np.sqrt(xi**2 + eta**2)
    with np.errstate(invalid="ignore", divide="ignore"):
        c_jj = np.sqrt((c11 * xi / s) ** 2 + (c22 * eta / s) ** 2)
        eps = 0.25 * G * np.pi * a * b * c_jj * s_c / (q * mu)
        force = 2.0 * q * mu / np.pi * (k_a * eps / (1.0 + (k_a * eps) ** 2)
                                        + np.arctan(k_s * eps))
        fx = np.where(s > 0, -force * xi / s_c, 0.0)
        fy = np.where(s > 0, -force * eta / s_c, 0.0)
        shape = 1.0 + 6.3 * (1.0 - np.exp(-a / b))
        eps_m = 8.0 / 3.0 * G * b * np.sqrt(a * b) * c23 * s_c / (q * mu * shape)
        delta = (eps_m**2 - 1.0) / (eps_m**2 + 1.0)
        k_m = (np.abs(eps_m) * (delta**3 / 3.0 - delta**2 / 2.0 + 1.0 / 6.0)
               - np.sqrt(np.maximum(0.0, 1.0 - delta**2) ** 3) / 3.0)
        fy = fy + np.where(phi != 0, 9.0 / 16.0 * a * q * mu * k_m * shape * phi / s_c, 0.0)
    return fx, fy


@pytest.mark.parametrize("decay", [0.0, 0.6])
def test_time_loop_arrangement_is_the_direct_formula(decay):
    creep = np.concatenate([-np.logspace(-7, -1, 7), np.logspace(-7, -1, 7)])
    spin = np.array([-3.0, -0.1, -1e-3, 0.0, 1e-3, 0.1, 3.0])
    ratio = np.array([0.12, 0.4, 1.0, 2.5, 8.0])
    load = np.array([2e3, 6e4, 1.5e5])
    xi, eta, phi, g, q = (v.ravel() for v in np.meshgrid(creep, creep, spin, ratio, load,
                                                         indexing="ij"))
    a, b = 5e-3 * np.sqrt(g), 5e-3 / np.sqrt(g)
    args = (a, b, q, 0.35, xi, eta, phi)
    fx, fy, mz = polach(*args, shear_modulus=G, poisson_ratio=NU, reduction_adhesion=0.8,
                        reduction_slip=0.4, ratio_limit=0.4, decay=decay, speed=69.4)
    rx, ry = _direct(*args, 0.8, 0.4, 0.4, decay, 69.4)
    scale = 0.35 * q
    assert np.max(np.abs(fx - rx) / scale) < 1e-13
    assert np.max(np.abs(fy - ry) / scale) < 1e-13
    assert np.all(mz == 0.0)
    # the grid reaches saturation and the spin-dominated range (the check is not vacuous)
    assert np.max(np.hypot(fx, fy) / scale) > 0.9
