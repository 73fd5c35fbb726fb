"""Kalker's linear theory of rolling contact: creep coefficients C11, C22, C23 and flexibilities.

The coefficients are those of Kalker's Table E.3 (Kalker 1990, *Three-dimensional elastic bodies
in rolling contact*) for an elliptic Hertz patch with semi-axis ``a`` in the rolling direction and
``b`` lateral, at Poisson's ratio 0, 0.25 and 0.5. Between the tabulated values this module does
what Vollebregt's CONTACT (subroutine ``linrol``) does, so that our numbers agree with CONTACT's:

* linear interpolation in ``g = min(a/b, b/a)`` between table rows (separate tables for a < b
  and a > b);
* in nu, ``1/C`` is the quadratic through the values at nu = 0, 0.25, 0.5 (Lagrange);
* for ``g < 0.1`` the slender-ellipse asymptotes (Kalker) replace the table.

Linear creep forces (on the wheel, opposing the creepage; Kalker's convention):

    Fx = -f11 xi,   Fy = -f22 eta - f23 phi,   Mz = f23 eta - f33 phi

with ``f11 = G a b C11``, ``f22 = G a b C22``, ``f23 = G (ab)^1.5 C23``, ``f33 = G (ab)^2 C33``.
C33 is not in the table CONTACT ships. :func:`kalker_c33` gives the C33 column of Kalker's table
as widely reproduced in the literature (the primary document was not available), checked here
against CONTACT's exact theory (``tests/data/contact``, revision 2707): the spin moment's linear
limit ``C33 = -lim Mz / (G c^4 phi)``, ``c = sqrt(ab)``, extrapolated linearly in phi from the
three smallest spins (1e-5 ... 3.2e-5 1/mm; at 1e-5 already 3 % of the elements slip, so the
raw ratio is 2-3 % below the limit), then divided by CONTACT's own grid excess on that file
(the mean of ``C11`` and ``C22`` extrapolated the same way over Kalker's values, +1.2 to +2.1 %):

=====  =================  ======================  =================  ===========
a/b    CONTACT, grid      grid excess removed     literature table   table err.
=====  =================  ======================  =================  ===========
0.5    2.029              1.987                   1.958              -1.4 %
1.0    1.217              1.202                   1.187              -1.3 %
2.0    0.844              0.833                   0.799              -4.1 %
=====  =================  ======================  =================  ===========

(nu = 0.28; tests/validation/test_kalker.py.) The a < b side of the table, where wheel/rail
tread contacts lie, agrees within the 1-3 % uncertainty of the grid correction; at a/b = 2 the
table is 4 % low, slightly beyond it. The table is therefore used as verified to about 2 % for
a <= b and 5 % for a > b ([V] within those bounds); outside 0.5 <= a/b <= 2 it is unchecked.

FASTSIM's flexibilities (Kalker 1982) follow from the coefficients:
``L1 = 8a/(3 C11 G)``, ``L2 = 8a/(3 C22 G)``, ``L3 = pi a^2/(4 G sqrt(ab) C23)``.

The thesis uses Kalker's linear coefficients in the heuristic law (thesis PAPER A, Sect. 3.3).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "KALKER_TABLE_E3",
    "KALKER_POISSON_COLUMNS",
    "kalker_coefficients",
    "kalker_coefficients_nb",
    "creep_coefficients",
    "creep_coefficients_nb",
    "fastsim_flexibilities",
    "fastsim_flexibilities_nb",
    "linear_creep_forces",
    "kalker_c33",
    "KALKER_C33",
    "kalker_c33_unverified",
    "KALKER_C33_UNVERIFIED",
]

#: Poisson's ratios of the three columns of Table E.3 [-].
KALKER_POISSON_COLUMNS = (0.0, 0.25, 0.5)

# Table E.3, shape (case, row, coefficient, nu): case 0 is a/b = 0.1 ... 1.0 (a <= b), case 1 is
# b/a = 0.1 ... 1.0 (a >= b); coefficient order C11, C22, C23; nu order 0, 0.25, 0.5.
# Copied from REFERENCES.md 3.1 (CONTACT src/m_hertz.f90, Apache-2.0; "Table E.3 of Kalker").
_TABLE_A_LT_B = (
    # a/b   C11                 C22                 C23
    ((2.51, 3.31, 4.85), (2.51, 2.52, 2.53), (0.334, 0.473, 0.731)),  # 0.1
    ((2.59, 3.37, 4.81), (2.59, 2.63, 2.66), (0.483, 0.603, 0.809)),  # 0.2
    ((2.68, 3.44, 4.80), (2.68, 2.75, 2.81), (0.607, 0.715, 0.889)),  # 0.3
    ((2.78, 3.53, 4.82), (2.78, 2.88, 2.98), (0.720, 0.823, 0.977)),  # 0.4
    ((2.88, 3.62, 4.83), (2.88, 3.01, 3.14), (0.827, 0.929, 1.07)),  # 0.5
    ((2.98, 3.72, 4.91), (2.98, 3.14, 3.31), (0.930, 1.03, 1.18)),  # 0.6
    ((3.09, 3.81, 4.97), (3.09, 3.28, 3.48), (1.03, 1.14, 1.29)),  # 0.7
    ((3.19, 3.91, 5.05), (3.19, 3.41, 3.65), (1.13, 1.25, 1.40)),  # 0.8
    ((3.29, 4.01, 5.12), (3.29, 3.54, 3.82), (1.23, 1.36, 1.51)),  # 0.9
    ((3.40, 4.12, 5.20), (3.40, 3.67, 3.98), (1.33, 1.47, 1.63)),  # 1.0
)
_TABLE_A_GT_B = (
    # b/a
    ((10.7, 11.7, 12.9), (10.7, 12.8, 16.0), (12.2, 14.6, 18.0)),  # 0.1
    ((6.96, 7.78, 8.82), (6.96, 8.14, 9.79), (5.72, 6.63, 7.89)),  # 0.2
    ((5.57, 6.34, 7.34), (5.57, 6.40, 7.51), (3.79, 4.32, 5.01)),  # 0.3
    ((4.84, 5.57, 6.57), (4.84, 5.48, 6.31), (2.88, 3.24, 3.70)),  # 0.4
    ((4.37, 5.10, 6.11), (4.37, 4.90, 5.56), (2.35, 2.62, 2.96)),  # 0.5
    ((4.06, 4.78, 5.80), (4.06, 4.50, 5.04), (2.01, 2.23, 2.50)),  # 0.6
    ((3.82, 4.54, 5.58), (3.82, 4.21, 4.67), (1.76, 1.95, 2.18)),  # 0.7
    ((3.65, 4.36, 5.42), (3.65, 3.99, 4.39), (1.58, 1.75, 1.94)),  # 0.8
    ((3.51, 4.22, 5.30), (3.51, 3.81, 4.16), (1.44, 1.59, 1.77)),  # 0.9
    ((3.40, 4.12, 5.20), (3.40, 3.67, 3.98), (1.33, 1.47, 1.63)),  # 1.0
)
#: Kalker's Table E.3 as an array of shape (2, 10, 3, 3): [a<b | a>b, row g=0.1..1, C11/C22/C23,
#: nu=0/0.25/0.5] [-].
KALKER_TABLE_E3 = np.array([_TABLE_A_LT_B, _TABLE_A_GT_B], dtype=float)

# C33 column, same layout (case, row, nu): literature copy, checked against CONTACT at a/b =
# 0.5, 1, 2 (module docstring).
_C33_A_LT_B = (
    (6.42, 8.28, 11.7), (3.46, 4.27, 5.66), (2.49, 2.96, 3.72), (2.02, 2.32, 2.77),
    (1.74, 1.93, 2.22), (1.56, 1.68, 1.86), (1.43, 1.50, 1.60), (1.34, 1.37, 1.42),
    (1.27, 1.27, 1.27), (1.21, 1.19, 1.16),
)
_C33_A_GT_B = (  # b/a = 0.1 ... 1.0
    (0.795, 0.526, 0.228), (0.828, 0.601, 0.341), (0.868, 0.674, 0.446), (0.912, 0.747, 0.549),
    (0.958, 0.819, 0.650), (1.01, 0.892, 0.751), (1.05, 0.965, 0.852), (1.10, 1.04, 0.954),
    (1.16, 1.11, 1.06), (1.21, 1.19, 1.16),
)
#: C33 of Kalker's table, shape (2, 10, 3); checked against CONTACT's exact theory at a/b = 0.5,
#: 1, 2 (module docstring) [-].
KALKER_C33 = np.array([_C33_A_LT_B, _C33_A_GT_B], dtype=float)
#: Former name of :data:`KALKER_C33` (before the CONTACT check).
KALKER_C33_UNVERIFIED = KALKER_C33

#: Below this g the asymptotes are used. REFERENCES 3.1 (and its nu = 0.28 row) use the table at
#: g = 0.1 itself; CONTACT's source switches at 0.101, which differs only for 0.1 <= g < 0.101.
#: The 1e-12 keeps g = 1/(1/0.1) (round-off) on the table side.
_ASYMPTOTE_LIMIT = 0.1 - 1.0e-12


@njit(cache=True)
def kalker_coefficients_nb(axis_ratio, poisson_ratio, table):
    """C11, C22, C23 for one contact (numba kernel); see :func:`kalker_coefficients`.

    Parameters
    ----------
    axis_ratio : float
        ``a/b``, semi-axis in the rolling direction over the lateral one, > 0 [-].
    poisson_ratio : float
        Poisson's ratio of the (identical) bodies, 0 <= nu <= 0.5 [-].
    table : ndarray
        :data:`KALKER_TABLE_E3` (passed in so the kernel stays pure) [-].

    Returns
    -------
    tuple of float
        ``(C11, C22, C23)`` [-].
    """
    nu = poisson_ratio
    if axis_ratio <= 1.0:
        g = axis_ratio
        case = 0
    else:
        g = 1.0 / axis_ratio
        case = 1
    if g < _ASYMPTOTE_LIMIT:
        if case == 0:
            c11 = math.pi**2 / 4.0 / (1.0 - nu)
            c22 = math.pi**2 / 4.0
            c23 = (math.pi * math.sqrt(g) / 3.0 / (1.0 - nu)
                   * (1.0 + nu * (math.log(16.0 / g) - 5.0)))
        else:
            al = math.log(16.0 / g**2)
            c11 = (2.0 * math.pi / (al - 2.0 * nu) / g
                   * (1.0 + (3.0 - math.log(4.0)) / (al - 2.0 * nu)))
            den = (1.0 - nu) * al + 2.0 * nu
            c22 = 2.0 * math.pi / g * (1.0 + (1.0 - nu) * (3.0 - math.log(4.0)) / den) / den
            c23 = 2.0 * math.pi / 3.0 / g**1.5 / ((1.0 - nu) * al - 2.0 + 4.0 * nu)
        return c11, c22, c23
    # row index: rows hold g = 0.1 (index 0) ... 1.0 (index 9)
    position = 10.0 * g - 1.0
    row = int(position)
    if row > 8:
        row = 8
    if row < 0:
        row = 0
    weight = position - row
    # Lagrange weights of 1/C through nu = 0, 0.25, 0.5
    w0 = (nu - 0.25) * (nu - 0.5) * 8.0
    w1 = -(nu - 0.5) * nu * 16.0
    w2 = nu * (nu - 0.25) * 8.0
    return (
        _nu_interpolated(table, case, row, weight, 0, w0, w1, w2),
        _nu_interpolated(table, case, row, weight, 1, w0, w1, w2),
        _nu_interpolated(table, case, row, weight, 2, w0, w1, w2),
    )


@njit(cache=True)
def _nu_interpolated(table, case, row, weight, coefficient, w0, w1, w2):
    """1/C through nu = 0, 0.25, 0.5 (Lagrange weights w0..w2) of the g-interpolated rows."""
    inverse = 0.0
    for column in range(3):
        value = (1.0 - weight) * table[case, row, coefficient, column] + weight * table[
            case, row + 1, coefficient, column
        ]
        lagrange = w0 if column == 0 else (w1 if column == 1 else w2)
        inverse += lagrange / value
    return 1.0 / inverse


def kalker_coefficients(axis_ratio, poisson_ratio):
    """Kalker's creep coefficients C11, C22, C23 (Table E.3, CONTACT's interpolation).

    Parameters
    ----------
    axis_ratio : float or array_like
        ``a/b``, semi-axis in the rolling direction over the lateral semi-axis, > 0 [-].
    poisson_ratio : float or array_like
        Poisson's ratio (both bodies the same material), 0 <= nu <= 0.5 [-].

    Returns
    -------
    C11, C22, C23 : ndarray
        Longitudinal, lateral and lateral-spin coefficients [-].
    """
    g_in, nu_in = np.broadcast_arrays(
        np.asarray(axis_ratio, dtype=float), np.asarray(poisson_ratio, dtype=float)
    )
    flat_g = g_in.ravel()
    flat_nu = nu_in.ravel()
    out = np.empty((3, flat_g.size))
    _kalker_many(flat_g, flat_nu, KALKER_TABLE_E3, out)
    return tuple(out[i].reshape(g_in.shape) for i in range(3))


@njit(cache=True)
def _kalker_many(axis_ratio, poisson_ratio, table, out):
    for i in range(axis_ratio.size):
        c = kalker_coefficients_nb(axis_ratio[i], poisson_ratio[i], table)
        out[0, i] = c[0]
        out[1, i] = c[1]
        out[2, i] = c[2]


def kalker_c33(axis_ratio, poisson_ratio):
    """Kalker's spin coefficient C33, same interpolation as C11..C23 (table range only).

    The values are the C33 column of Kalker's table as reproduced in the literature, checked
    against CONTACT's exact spin moment at a/b = 0.5, 1 and 2 (module docstring: within 1.4 %
    for a <= b, 4.1 % at a/b = 2). Outside
    0.1 <= a/b <= 10 the nearest table row is used (no asymptote is implemented).

    Parameters
    ----------
    axis_ratio : float or array_like
        ``a/b`` [-].
    poisson_ratio : float or array_like
        Poisson's ratio, 0 <= nu <= 0.5 [-].

    Returns
    -------
    ndarray
        C33 [-].
    """
    ratio, nu = np.broadcast_arrays(
        np.asarray(axis_ratio, dtype=float), np.asarray(poisson_ratio, dtype=float)
    )
    case = (ratio > 1.0).astype(int)
    g = np.clip(np.where(ratio > 1.0, 1.0 / ratio, ratio), 0.1, 1.0)
    position = 10.0 * g - 1.0
    row = np.clip(position.astype(int), 0, 8)
    weight = position - row
    table = KALKER_C33
    columns = (1.0 - weight)[..., None] * table[case, row] + weight[..., None] * table[
        case, row + 1
    ]
    w0 = (nu - 0.25) * (nu - 0.5) * 8.0
    w1 = -(nu - 0.5) * nu * 16.0
    w2 = nu * (nu - 0.25) * 8.0
    return 1.0 / (w0 / columns[..., 0] + w1 / columns[..., 1] + w2 / columns[..., 2])


#: Former name of :func:`kalker_c33` (before the CONTACT check).
kalker_c33_unverified = kalker_c33


def creep_coefficients(semi_axis_x, semi_axis_y, shear_modulus, poisson_ratio):
    """Kalker's linear creep coefficients f11, f22, f23.

    Parameters
    ----------
    semi_axis_x : float or array_like
        Semi-axis ``a`` of the contact ellipse in the rolling direction [m].
    semi_axis_y : float or array_like
        Semi-axis ``b`` in the lateral direction [m].
    shear_modulus : float or array_like
        Combined shear modulus ``G`` [Pa].
    poisson_ratio : float or array_like
        Poisson's ratio [-].

    Returns
    -------
    f11 : ndarray
        ``G a b C11`` [N].
    f22 : ndarray
        ``G a b C22`` [N].
    f23 : ndarray
        ``G (ab)^1.5 C23`` [N m].
    """
    a = np.asarray(semi_axis_x, dtype=float)
    b = np.asarray(semi_axis_y, dtype=float)
    c11, c22, c23 = kalker_coefficients(a / b, poisson_ratio)
    ab = a * b
    return shear_modulus * ab * c11, shear_modulus * ab * c22, shear_modulus * ab**1.5 * c23


@njit(cache=True)
def creep_coefficients_nb(semi_axis_x, semi_axis_y, shear_modulus, poisson_ratio, table):
    """f11 [N], f22 [N], f23 [N m] for one contact (numba kernel).

    Parameters
    ----------
    semi_axis_x : float
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float
        Semi-axis ``b`` lateral [m].
    shear_modulus : float
        Combined shear modulus [Pa].
    poisson_ratio : float
        Poisson's ratio [-].
    table : ndarray
        :data:`KALKER_TABLE_E3` [-].
    """
    c11, c22, c23 = kalker_coefficients_nb(semi_axis_x / semi_axis_y, poisson_ratio, table)
    ab = semi_axis_x * semi_axis_y
    return shear_modulus * ab * c11, shear_modulus * ab * c22, shear_modulus * ab**1.5 * c23


def fastsim_flexibilities(semi_axis_x, semi_axis_y, shear_modulus, poisson_ratio):
    """FASTSIM flexibilities L1, L2, L3 (Kalker 1982) from the linear-theory coefficients.

    Parameters
    ----------
    semi_axis_x : float or array_like
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float or array_like
        Semi-axis ``b`` lateral [m].
    shear_modulus : float or array_like
        Combined shear modulus ``G`` [Pa].
    poisson_ratio : float or array_like
        Poisson's ratio [-].

    Returns
    -------
    L1, L2, L3 : ndarray
        ``8a/(3 C11 G)``, ``8a/(3 C22 G)``, ``pi a^2/(4 G sqrt(ab) C23)`` [m/Pa].
    """
    a = np.asarray(semi_axis_x, dtype=float)
    b = np.asarray(semi_axis_y, dtype=float)
    c11, c22, c23 = kalker_coefficients(a / b, poisson_ratio)
    l1 = 8.0 * a / (3.0 * c11 * shear_modulus)
    l2 = 8.0 * a / (3.0 * c22 * shear_modulus)
    l3 = np.pi * a * a / (4.0 * shear_modulus * np.sqrt(a * b) * c23)
    return l1, l2, l3


@njit(cache=True)
def fastsim_flexibilities_nb(semi_axis_x, semi_axis_y, shear_modulus, poisson_ratio, table):
    """L1, L2, L3 [m/Pa] for one contact (numba kernel); see :func:`fastsim_flexibilities`.

    Parameters
    ----------
    semi_axis_x : float
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float
        Semi-axis ``b`` lateral [m].
    shear_modulus : float
        Combined shear modulus [Pa].
    poisson_ratio : float
        Poisson's ratio [-].
    table : ndarray
        :data:`KALKER_TABLE_E3` [-].
    """
    a = semi_axis_x
    c11, c22, c23 = kalker_coefficients_nb(a / semi_axis_y, poisson_ratio, table)
    l1 = 8.0 * a / (3.0 * c11 * shear_modulus)
    l2 = 8.0 * a / (3.0 * c22 * shear_modulus)
    l3 = math.pi * a * a / (4.0 * shear_modulus * math.sqrt(a * semi_axis_y) * c23)
    return l1, l2, l3


def linear_creep_forces(
    semi_axis_x,
    semi_axis_y,
    longitudinal_creepage,
    lateral_creepage,
    spin_creepage,
    shear_modulus,
    poisson_ratio,
    spin_coefficient_c33=None,
):
    """Kalker's linear creep forces (unbounded; valid for small creepages only).

    Parameters
    ----------
    semi_axis_x : float or array_like
        Semi-axis ``a`` in the rolling direction [m].
    semi_axis_y : float or array_like
        Semi-axis ``b`` lateral [m].
    longitudinal_creepage : float or array_like
        xi [-].
    lateral_creepage : float or array_like
        eta [-].
    spin_creepage : float or array_like
        phi [1/m].
    shear_modulus : float or array_like
        Combined shear modulus ``G`` [Pa].
    poisson_ratio : float or array_like
        Poisson's ratio [-].
    spin_coefficient_c33 : float or array_like, optional
        Kalker's C33 if known; without it the ``-f33 phi`` term of Mz is left out [-].

    Returns
    -------
    Fx, Fy, Mz : ndarray
        Forces on the wheel [N] and spin moment about the patch normal [N m].
    """
    f11, f22, f23 = creep_coefficients(semi_axis_x, semi_axis_y, shear_modulus, poisson_ratio)
    xi = np.asarray(longitudinal_creepage, dtype=float)
    eta = np.asarray(lateral_creepage, dtype=float)
    phi = np.asarray(spin_creepage, dtype=float)
    fx = -f11 * xi
    fy = -f22 * eta - f23 * phi
    mz = f23 * eta
    if spin_coefficient_c33 is not None:
        ab = np.asarray(semi_axis_x, dtype=float) * np.asarray(semi_axis_y, dtype=float)
        mz = mz - shear_modulus * ab**2 * np.asarray(spin_coefficient_c33) * phi
    return fx, fy, mz
