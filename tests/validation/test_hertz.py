"""Hertz ellipse against CONTACT's printed results and the classical m, n table.

References: REFERENCES.md 3.2 ([V] CONTACT ``examples/fastsim.ref_out`` case 1 and
``examples/tractcurv.ref_out``; [D] m, n table from exact elliptic integrals, which reproduces the
classical printed values, e.g. theta = 30 deg -> 2.731 / 0.493).
"""

import numpy as np
import pytest

from bogie_cli.contact.hertz import hertz_coefficients_mn, hertz_contact, hertz_contact_nb

MM = 1.0e-3
G = 82000.0e6  # 82 000 N/mm^2 [Pa]
NU = 0.28
E_STAR = G / (1.0 - NU)  # both bodies identical [Pa]


@pytest.mark.parametrize("solver", [hertz_contact, hertz_contact_nb])
def test_contact_case_1(solver):
    # CONTACT fastsim.ref_out case 1: A = 0.8464e-3, B = 0.2406e-2 1/mm, FN = 82 kN
    a, b, delta, p0 = solver(0.8464e-3 / MM, 0.2406e-2 / MM, 82000.0, E_STAR)
    # 0.1 %: CONTACT prints 4 significant digits (a = 8.000, b = 4.000 mm, approach
    # 9.266e-2 mm, pmax 1223 N/mm^2); the curvatures it prints are themselves rounded to 4
    # digits, which moves a, b by ~1e-5 relative.
    assert float(a) == pytest.approx(8.000 * MM, rel=1e-3)
    assert float(b) == pytest.approx(4.000 * MM, rel=1e-3)
    assert float(delta) == pytest.approx(9.266e-2 * MM, rel=1e-3)
    assert float(p0) == pytest.approx(1223.0e6, rel=1e-3)


def test_contact_case_2_tractcurv():
    # CONTACT tractcurv.ref_out: A1 = 0.8000e-3, B1 = 0.2814e-3 1/mm, FN = 106.7 kN
    a, b, _, _ = hertz_contact(0.8000e-3 / MM, 0.2814e-3 / MM, 106700.0, E_STAR)
    # 0.1 %: printed to 4 significant digits (a = 6.304 mm, b = 12.61 mm)
    assert float(a) == pytest.approx(6.304 * MM, rel=1e-3)
    assert float(b) == pytest.approx(12.61 * MM, rel=1e-3)


# REFERENCES.md 3.2 m, n table [D]
MN_TABLE = [
    (0.5, 60.969, 0.1022), (1, 36.932, 0.1313), (2, 22.243, 0.1692), (5, 11.238, 0.2381),
    (10, 6.6115, 0.3110), (15, 4.8077, 0.3657), (20, 3.8160, 0.4121), (25, 3.1788, 0.4540),
    (30, 2.7306, 0.4931), (35, 2.3961, 0.5306), (40, 2.1357, 0.5673), (45, 1.9265, 0.6038),
    (50, 1.7541, 0.6407), (55, 1.6094, 0.6783), (60, 1.4858, 0.7171), (65, 1.3788, 0.7575),
    (70, 1.2851, 0.7999), (75, 1.2020, 0.8448), (80, 1.1278, 0.8927), (85, 1.0609, 0.9442),
    (90, 1.0, 1.0),
]


def test_m_n_table():
    theta = np.radians([row[0] for row in MN_TABLE])
    m, n = hertz_coefficients_mn(theta)
    # 0.2 %: the table is printed to 4-5 significant digits (n = 0.1022 carries 0.05 %)
    np.testing.assert_allclose(m, [row[1] for row in MN_TABLE], rtol=2e-3)
    np.testing.assert_allclose(n, [row[2] for row in MN_TABLE], rtol=2e-3)


def test_m_n_classical_printed_values():
    # Classical printed Hertz table (e.g. Timoshenko & Goodier), quoted in REFERENCES 3.2:
    # theta = 30 deg -> 2.731 / 0.493, theta = 60 deg -> 1.486 / 0.717
    m, n = hertz_coefficients_mn(np.radians([30.0, 60.0]))
    # 0.1 %: 3-4 printed digits
    np.testing.assert_allclose(m, [2.731, 1.486], rtol=1e-3)
    np.testing.assert_allclose(n, [0.493, 0.717], rtol=1e-3)
