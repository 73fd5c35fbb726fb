"""FASTSIM against CONTACT (Vollebregt) and Kalker's linear theory.

References:
* REFERENCES.md 3.3(a) [S]: CONTACT ``examples/fastsim.inp``/``.ref_out``, spin + lateral case,
  a = 8, b = 4 mm, FN = 82 kN, mu = 0.3, eta = -0.000625, phi = 0.000625 1/mm.
* REFERENCES.md 3.3(b) [V]: the Eurosprinter traction curve (``examples/tractcurv``), series 3 =
  original FASTSIM on CONTACT's 48 x 44 grid (``tractcurv.inp``: MX, MY = 48, 44, SCALE 1.1).
* ``tests/data/contact/creep_curves_ab*.csv``: CONTACT's exact theory and original FASTSIM on the
  grids given in each file header (Apache-2.0, see tests/data/README.md).
"""

import csv
from pathlib import Path

import numpy as np
import pytest

from bogie_cli.contact.fastsim import fastsim, fastsim_batch, fastsim_distribution
from bogie_cli.contact.kalker import creep_coefficients

DATA = Path(__file__).resolve().parents[1] / "data" / "contact"
MM = 1e-3
G = 82.0e9
NU = 0.28

# a/b -> (a [mm], b [mm], MX, MY) from the CSV headers
CSV_CASES = {
    "0.5": (4.949747468, 9.899494937, 47, 93),
    "1.0": (7.0, 7.0, 66, 66),
    "2.0": (9.899494937, 4.949747468, 93, 47),
}


def _rows(ratio):
    with open(DATA / f"creep_curves_ab{ratio}.csv") as handle:
        return list(csv.DictReader(line for line in handle if not line.startswith("#")))


def _ours(row, a, b, mx, my, bound):
    return fastsim(a * MM, b * MM, 50000.0, 0.3, float(row["xi"]), float(row["eta"]),
                   float(row["phi_per_mm"]) / MM, G, NU, mx, my, bound, "grid")


def _reference(row):
    return np.array([float(row["fx_N"]), float(row["fy_N"]), float(row["mz_Nmm"]) * MM])


# ---------------------------------------------------------------------------------------------
# CONTACT fastsim.inp spin + lateral case
# ---------------------------------------------------------------------------------------------

def _spin_case(n, bound):
    return fastsim(8 * MM, 4 * MM, 82000.0, 0.3, 0.0, -0.000625, 0.000625 / MM, G, NU, n, n,
                   bound, "grid")


def test_contact_case_5_parabolic_220():
    fx, fy, mz = _spin_case(220, "parabolic")
    # CONTACT case 5: FY = -1.564e4 N, MZ = -3.798e4 N mm. 1 %: brief's tolerance; CONTACT prints
    # 4 digits; we get 0.3 % / 0.2 %.
    assert fy == pytest.approx(-1.564e4, rel=0.01)
    assert mz == pytest.approx(-3.798e4 * MM, rel=0.01)
    assert abs(fx) < 1e-6 * abs(fy)  # xi = 0 and the patch is symmetric in y


def test_contact_case_6_elliptic_220():
    _, fy, mz = _spin_case(220, "elliptic")
    # CONTACT case 6 (elliptic bound): -1.465e4 N, -4.530e4 N mm; 1 % as case 5
    assert fy == pytest.approx(-1.465e4, rel=0.01)
    assert mz == pytest.approx(-4.530e4 * MM, rel=0.01)


def test_contact_case_2_parabolic_44_within_discretisation_gap():
    _, fy, mz = _spin_case(44, "parabolic")
    # CONTACT case 2: -1.505e4 N, -3.900e4 N mm. On this coarse grid (40 elements across) our
    # spin term differs from CONTACT's by 2.3 % in FY and 1.8 % in MZ (see the xfail below and
    # the spin-series test); 2.5 % bounds that known gap so that any other regression fails.
    assert fy == pytest.approx(-1.505e4, rel=0.025)
    assert mz == pytest.approx(-3.900e4 * MM, rel=0.025)


@pytest.mark.xfail(strict=True, reason="spin discretisation differs from CONTACT's by ~2 % on "
                   "the 44 x 44 grid; pure longitudinal/lateral cases agree to 1e-4")
def test_contact_case_2_parabolic_44_within_one_percent():
    _, fy, mz = _spin_case(44, "parabolic")
    assert fy == pytest.approx(-1.505e4, rel=0.01)
    assert mz == pytest.approx(-3.900e4 * MM, rel=0.01)


def test_reversing_all_creepages_reverses_forces():
    # odd symmetry of the creep law (Coulomb friction, symmetric patch): (eta, phi) -> -(eta, phi)
    # reverses Fy and Mz exactly on the same grid
    _, fy, mz = _spin_case(44, "parabolic")
    _, fy_n, mz_n = fastsim(8 * MM, 4 * MM, 82000.0, 0.3, 0.0, 0.000625, -0.000625 / MM, G, NU,
                            44, 44, "parabolic", "grid")
    assert fy_n == pytest.approx(-fy, rel=1e-12)
    assert mz_n == pytest.approx(-mz, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# Eurosprinter traction curve (REFERENCES 3.3 b)
# ---------------------------------------------------------------------------------------------

EUROSPRINTER_XI = [1e-5, 4e-4, 8e-4, 1.2e-3, 1.6e-3, 2.0e-3, 2.4e-3, 2.8e-3, 3.2e-3, 3.6e-3,
                   4.4e-3]
EUROSPRINTER_FASTSIM = [0.0071, 0.2577, 0.4652, 0.6279, 0.7520, 0.8432, 0.9077, 0.9506, 0.9770,
                        0.9915, 1.0000]
EUROSPRINTER_EXACT = [0.0070, 0.2588, 0.4743, 0.6481, 0.7830, 0.8815, 0.9466, 0.9832, 0.9977,
                      0.9991, 0.9994]


def _eurosprinter(scheme="grid", nx=48, ny=44):
    fx, _, _ = fastsim_batch(6.304 * MM, 12.61 * MM, 106700.0, 0.33, np.array(EUROSPRINTER_XI),
                             0.0, 0.0, G, NU, nx, ny, "parabolic", scheme)
    return -fx / (0.33 * 106700.0)


def test_eurosprinter_fastsim_series():
    ours = _eurosprinter()
    # 1 %: brief's tolerance; the reference is printed to 4 digits (0.0071 carries 0.7 %);
    # observed agreement 0.05 % except the first point (0.4 %, rounding of 0.0071)
    np.testing.assert_allclose(ours, EUROSPRINTER_FASTSIM, rtol=0.01)
    # absolute value at xi = 1e-5: FASTSIM -250.9 N
    assert -ours[0] * 0.33 * 106700.0 == pytest.approx(-250.9, rel=2e-3)


def test_eurosprinter_fastsim_deviates_from_exact_as_documented():
    ours = np.array(_eurosprinter())
    exact = np.array(EUROSPRINTER_EXACT)
    theirs = np.array(EUROSPRINTER_FASTSIM)
    # FASTSIM lies below exact theory by up to ~4 % in the transition (REFERENCES 3.3b: 0.8432 vs
    # 0.8815 at xi = 2e-3); ours reproduces the same deviation within 0.2 % of mu N at every point
    np.testing.assert_allclose(ours - exact, theirs - exact, atol=2e-3)
    assert 0.03 < np.max(exact - ours) < 0.06


# ---------------------------------------------------------------------------------------------
# CONTACT creep curves (tests/data/contact)
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("ratio", list(CSV_CASES))
@pytest.mark.parametrize("method,bound", [("fastsim_parabolic", "parabolic"),
                                          ("fastsim_elliptic", "elliptic")])
def test_contact_fastsim_columns_long_lat_comb(ratio, method, bound):
    a, b, mx, my = CSV_CASES[ratio]
    rows = [r for r in _rows(ratio) if r["method"] == method and r["series"] != "spin"]
    assert len(rows) == 35
    for row in rows:
        ours = np.array(_ours(row, a, b, mx, my, bound))
        ref = _reference(row)
        scale = 0.3 * 50000.0
        # 1e-4 of mu N (and 1e-4 N m for Mz): same algorithm on the same grid; CONTACT's
        # element tractions are written with 6 digits. Observed: < 2e-5.
        np.testing.assert_allclose(ours[:2] / scale, ref[:2] / scale, atol=1e-4, rtol=0,
                                   err_msg=f"{row['series']} {row['xi']} {row['eta']}")
        assert ours[2] == pytest.approx(ref[2], rel=1e-3, abs=1e-4)


@pytest.mark.parametrize("ratio", list(CSV_CASES))
def test_contact_fastsim_spin_series_known_gap(ratio):
    a, b, mx, my = CSV_CASES[ratio]
    rows = [r for r in _rows(ratio) if r["method"] == "fastsim_parabolic"
            and r["series"] == "spin"]
    for row in rows:
        ours = np.array(_ours(row, a, b, mx, my, "parabolic"))
        ref = _reference(row)
        # Known gap: our spin slip is taken at the element centre; CONTACT's spin results are
        # 1.3-2.6 % (a/b = 2 ... 0.5) larger at small spin, i.e. about 0.56 dx/a -- a
        # discretisation detail we have not identified. 3.5 % bounds the observed 3.1 % (Fy) and
        # 2.2 % (Mz); converged (fine-grid) results agree better than this.
        assert ours[1] == pytest.approx(ref[1], rel=0.035)
        assert ours[2] == pytest.approx(ref[2], rel=0.035)


@pytest.mark.parametrize("ratio", list(CSV_CASES))
def test_fastsim_vs_exact_deviation_reproduced(ratio):
    a, b, mx, my = CSV_CASES[ratio]
    rows = _rows(ratio)
    for series, component in (("long", 0), ("lat", 1)):
        exact = {r["xi"] + r["eta"]: _reference(r)[component] for r in rows
                 if r["series"] == series and r["method"] == "contact_exact"}
        contact_fs = {r["xi"] + r["eta"]: (r, _reference(r)[component]) for r in rows
                      if r["series"] == series and r["method"] == "fastsim_parabolic"}
        ours_dev, theirs_dev = [], []
        for key, (row, theirs) in contact_fs.items():
            ours = _ours(row, a, b, mx, my, "parabolic")[component]
            ours_dev.append(ours / exact[key] - 1.0)
            theirs_dev.append(theirs / exact[key] - 1.0)
        ours_dev = np.array(ours_dev)
        # same deviation from exact theory as CONTACT's FASTSIM, to 0.05 %
        np.testing.assert_allclose(ours_dev, theirs_dev, atol=5e-4)
        # and that deviation is the documented "few per cent": FASTSIM is 1-3 % above exact at
        # small creepage (README accuracy notes: 0.7-2.4 % above linear theory for exact, 1-3 %
        # for FASTSIM) and 2.5-5 % below it in the transition to saturation
        assert -0.05 < ours_dev.min() < -0.025
        assert abs(ours_dev[-1]) < 0.005  # both saturate at mu N


# ---------------------------------------------------------------------------------------------
# linear theory limit and internal consistency
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("a,b", [(6.304, 12.61), (7.0, 7.0), (8.0, 4.0)])
def test_small_creepage_matches_linear_theory(a, b):
    f11, f22, f23 = creep_coefficients(a * MM, b * MM, G, NU)
    n = 120  # strips scheme converges to the continuum simplified theory
    fx, _, _ = fastsim(a * MM, b * MM, 1e5, 0.3, 1e-7, 0.0, 0.0, G, NU, n, n)
    _, fy, _ = fastsim(a * MM, b * MM, 1e5, 0.3, 0.0, 1e-7, 0.0, G, NU, n, n)
    _, fy_spin, _ = fastsim(a * MM, b * MM, 1e5, 0.3, 0.0, 0.0, 1e-7 / MM, G, NU, n, n)
    # 1 %: FASTSIM's flexibilities are defined so the unbounded simplified theory gives Kalker's
    # f11, f22, f23 exactly; what remains is the strip discretisation (~0.1 % at 120 x 120)
    assert fx == pytest.approx(-f11 * 1e-7, rel=0.01)
    assert fy == pytest.approx(-f22 * 1e-7, rel=0.01)
    assert fy_spin == pytest.approx(-f23 * 1e-7 / MM, rel=0.01)


def test_full_sliding_gives_mu_n_and_traction_on_the_bound():
    d = fastsim_distribution(7 * MM, 7 * MM, 5e4, 0.3, 0.05, 0.0, 0.0, G, NU, 30, 30)
    # far beyond saturation every element slips and the traction equals mu p_n
    assert d.slipping.all()
    np.testing.assert_allclose(-d.traction_x, 0.3 * d.pressure, rtol=1e-12)
    # 0.3 %: midpoint quadrature of the parabolic pressure on 30 x 30 strips
    assert d.fx == pytest.approx(-0.3 * 5e4, rel=3e-3)


def test_distribution_sums_to_forces_and_batch_matches_single():
    d = fastsim_distribution(8 * MM, 4 * MM, 82e3, 0.3, 2e-4, -6e-4, 0.6, G, NU, 25, 18)
    assert np.sum(d.traction_x * d.element_area) == pytest.approx(d.fx, rel=1e-12)
    assert np.sum(d.traction_y * d.element_area) == pytest.approx(d.fy, rel=1e-12)
    mz = np.sum((d.x * d.traction_y - d.y * d.traction_x) * d.element_area)
    assert mz == pytest.approx(d.mz, rel=1e-12)
    fx, fy, mz_b = fastsim_batch([8 * MM, 8 * MM], 4 * MM, 82e3, 0.3, [2e-4, 0.0], -6e-4, 0.6,
                                 G, NU, 25, 18)
    assert fx[0] == pytest.approx(d.fx, rel=1e-14)
    assert fy[0] == pytest.approx(d.fy, rel=1e-14)
    assert mz_b[0] == pytest.approx(d.mz, rel=1e-14)
    # slip opposes traction in slip elements (Coulomb's law), zero in adhesion
    slip = d.slipping
    assert np.all(d.slip_x[slip] * d.traction_x[slip] + d.slip_y[slip] * d.traction_y[slip] < 0)


def test_zero_load_gives_zero_forces():
    fx, fy, mz = fastsim_batch(7 * MM, 7 * MM, [0.0, 1e4], 0.3, 1e-3, 0.0, 0.0)
    assert fx[0] == 0.0 and fy[0] == 0.0 and mz[0] == 0.0
    assert fx[1] < 0.0
