"""Polach's creep-force method.

No published Polach result with all inputs stated was available to us, so this file combines:
* analytic limits of Polach's formulas (linear Kalker limit, saturation at mu N, falling friction
  at high slip velocity, the (kA + kS)/2 initial-slope reduction) -- self-consistency checks of
  our implementation against the formulas' own limits, labelled as such;
* an independent comparison with CONTACT's exact theory (tests/data/contact, Apache-2.0), which
  Polach's method approximates; the tolerance is the known accuracy of that approximation.
"""

import csv
from pathlib import Path

import numpy as np
import pytest

from bogie_cli.contact.kalker import creep_coefficients
from bogie_cli.contact.polach import falling_friction, polach

DATA = Path(__file__).resolve().parents[1] / "data" / "contact"
MM = 1e-3
G = 82.0e9
NU = 0.28
A, B = 6.304 * MM, 12.61 * MM  # Eurosprinter ellipse (REFERENCES 3.3b)
N = 106700.0


@pytest.mark.parametrize("a,b", [(A, B), (7 * MM, 7 * MM), (8 * MM, 4 * MM)])
def test_linear_limit_is_kalker(a, b):
    # Polach's F -> (2 Q mu/pi)(kA + kS) eps = G a b c_jj s for kA = kS = 1, and his spin force
    # tends to f23 phi (self-consistency with Kalker's linear theory; 0.1 %: the next term is
    # O(eps^2) ~ 1e-5 at these creepages)
    f11, f22, f23 = creep_coefficients(a, b, G, NU)
    fx, _, _ = polach(a, b, N, 0.33, 1e-7, 0.0, 0.0, G, NU)
    _, fy, _ = polach(a, b, N, 0.33, 0.0, 1e-7, 0.0, G, NU)
    _, fy_spin, mz = polach(a, b, N, 0.33, 0.0, 0.0, 1e-5, G, NU)
    assert float(fx) == pytest.approx(-f11 * 1e-7, rel=1e-3)
    assert float(fy) == pytest.approx(-f22 * 1e-7, rel=1e-3)
    assert float(fy_spin) == pytest.approx(-f23 * 1e-5, rel=1e-3)
    assert float(mz) == 0.0  # Polach's method has no spin moment


def test_saturation_is_mu_n():
    # eps -> infinity: F -> (2 Q mu/pi)(pi/2) = mu Q (self-consistency; 0.1 %: residual O(1/eps))
    for creepage in ((0.5, 0.0), (0.0, 0.5), (0.3, 0.4)):
        fx, fy, _ = polach(A, B, N, 0.33, *creepage, 0.0, G, NU)
        assert float(np.hypot(fx, fy)) == pytest.approx(0.33 * N, rel=1e-3)


def test_reduction_factors_scale_the_initial_slope():
    # Polach 2005: with kA, kS the initial slope is (kA + kS)/2 times Kalker's (self-consistency)
    f11, _, _ = creep_coefficients(A, B, G, NU)
    fx, _, _ = polach(A, B, N, 0.33, 1e-7, 0.0, 0.0, G, NU, reduction_adhesion=1.0,
                      reduction_slip=0.4)
    assert float(fx) == pytest.approx(-0.7 * f11 * 1e-7, rel=1e-3)
    # and the force still saturates at mu N
    fx, _, _ = polach(A, B, N, 0.33, 0.9, 0.0, 0.0, G, NU, reduction_adhesion=1.0,
                      reduction_slip=0.4)
    assert float(-fx) == pytest.approx(0.33 * N, rel=5e-3)


def test_falling_friction():
    # mu = mu0 [(1 - A) exp(-B w) + A]: mu0 at w = 0, A mu0 for w -> infinity
    assert falling_friction(0.4, 0.0, 0.4, 0.6) == pytest.approx(0.4)
    assert falling_friction(0.4, 1e3, 0.4, 0.6) == pytest.approx(0.16)
    # a creep curve with falling friction peaks and then falls towards A mu0 N
    xi = np.array([0.002, 0.01, 0.05, 0.2, 2.0])
    fx, _, _ = polach(A, B, N, 0.4, xi, 0.0, 0.0, G, NU, 1.0, 0.4, 0.4, 0.6, 10.0)
    magnitude = -fx / N
    assert np.argmax(magnitude) in (1, 2)
    assert magnitude[-1] == pytest.approx(0.16, rel=1e-2)  # w = 20 m/s: exp(-12) ~ 6e-6


def test_odd_symmetry():
    f = polach(A, B, N, 0.33, 2e-3, -1e-3, 0.3, G, NU)
    g = polach(A, B, N, 0.33, -2e-3, 1e-3, -0.3, G, NU)
    np.testing.assert_allclose(g[:2], [-float(v) for v in f[:2]], rtol=1e-14)


CSV_CASES = {
    "0.5": (4.949747468, 9.899494937),
    "1.0": (7.0, 7.0),
    "2.0": (9.899494937, 4.949747468),
}


@pytest.mark.parametrize("ratio", list(CSV_CASES))
def test_close_to_contact_exact_theory(ratio):
    a, b = CSV_CASES[ratio]
    with open(DATA / f"creep_curves_ab{ratio}.csv") as handle:
        rows = [r for r in csv.DictReader(line for line in handle if not line.startswith("#"))
                if r["method"] == "contact_exact"]
    for row in rows:
        xi, eta, phi = float(row["xi"]), float(row["eta"]), float(row["phi_per_mm"]) / MM
        fx, fy, _ = polach(a * MM, b * MM, 5e4, 0.3, xi, eta, phi, G, NU)
        ref_x, ref_y = float(row["fx_N"]), float(row["fy_N"])
        mu_n = 0.3 * 5e4
        if row["series"] in ("long", "lat", "comb"):
            # Polach's closed form approximates Kalker's exact theory; observed worst 6.0 % of
            # mu N for pure creepage and 7.3 % for combined xi = eta (a/b = 0.5), both in the
            # transition to saturation; 7 % / 8 % bound them
            tolerance = 0.08 if row["series"] == "comb" else 0.07
            assert abs(float(fx) - ref_x) < tolerance * mu_n, row
            assert abs(float(fy) - ref_y) < tolerance * mu_n, row
        elif float(row["phi_per_mm"]) < 1.1e-4:
            # spin up to phi = 0.105 1/m (|Fy| up to ~0.3 mu N): observed <= 2.9 % of mu N.
            # Beyond, Polach's spin force falls off faster than exact theory (up to 16 % of
            # mu N at phi = 2 1/m); that range is not checked here
            assert abs(float(fy) - ref_y) < 0.035 * mu_n, row
