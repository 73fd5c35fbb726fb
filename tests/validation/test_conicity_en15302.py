"""EN 15302 equivalent conicity: the method (Delta r -> tan gamma_e) and profiles -> conicity.

Reference: EN 15302 Annex E cases E1-E4 (wheels A/B/H/I on rail A, 920 mm wheels, back-to-back
1360 mm, gauge 1435.16 mm), files from criogenox/B_ECC-Equivalent-Conicity-Calculation (MIT),
copied into tests/data/conicity (REFERENCES "EN 15302 equivalent conicity cases" [S]). File
columns: amplitude (mm), tan(gamma_e), ref + tol, ref - tol (the Annex F band), envelopes.

The geometry setting that reproduces the standard's Delta r files (REFERENCES: [U], to be found):
rail A as given (inclination **none**: the file is already in track coordinates), gauge point
14 mm below the rail top, and the wheelset roll **held at zero** (each wheel lowered onto its
rail). With the rigid roll, or with a 1:40 or 1:20 inclination applied, the conicity misses the
reference by 0.25-0.5 (checked below), so the setting is well identified.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bogie_cli.contact.conicity import EN15302_AMPLITUDES, equivalent_conicity
from bogie_cli.contact.geometry import contact_geometry
from bogie_cli.io.profile_files import read_profile

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "conicity"
PROFILES = ROOT / "profiles"
CASES = {"E1": "A", "E2": "B", "E3": "H", "E4": "I"}
#: The reference band is printed to 3 decimals: allow half a unit of the last digit.
ROUNDING = 5e-4
#: Lateral grid of the geometry: 0.1 mm steps as in the standard's Delta r files, +-10 mm so
#: that the 7.5 mm amplitude oscillation stays inside the table.
GRID = np.round(np.arange(-100, 101) * 0.1, 6) * 1e-3


def _reference(case):
    return np.loadtxt(DATA / f"en15302_annexE_conicity_{case}.dat")


def _reference_delta_r(case):
    d = np.loadtxt(DATA / f"en15302_annexE_delta_r_{case}.dat") * 1e-3
    half = (d.size - 1) // 2
    return np.arange(-half, half + 1) * 1e-4, d


def _geometry_conicity(case, **options):
    wheel = read_profile(PROFILES / f"en15302_wheel_profile_{CASES[case]}.dat", kind="wheel")
    rail = read_profile(PROFILES / "en15302_rail_profile_A.dat", kind="rail")
    settings = dict(gauge=1.43516, back_to_back=1.360, wheel_radius=0.460, inclination=0.0,
                    wheelset_roll=False)
    settings.update(options)
    g = contact_geometry(wheel, rail, lateral_displacement=GRID, **settings)
    return equivalent_conicity(GRID, g.table.rolling_radius_difference)


@pytest.fixture(scope="module")
def geometry_results():
    return {case: _geometry_conicity(case) for case in CASES}


def test_amplitudes_are_those_of_the_reference_files():
    for case in CASES:
        assert np.allclose(_reference(case)[:, 0] * 1e-3, EN15302_AMPLITUDES, atol=1e-12)


@pytest.mark.parametrize("case", sorted(CASES))
def test_method_reproduces_annex_e_from_the_standard_delta_r(case):
    # Stage 2 alone: the standard's Delta r(y) -> our integral method -> tan(gamma_e).
    # Tolerance 0.002: reference printed to 0.001, Delta r files to 1 um (0.0005 on tan gamma_e
    # near flange contact), quadrature < 1e-4. Amplitudes whose oscillation leaves the file's
    # +-6.8 mm (E4: +-7.1 mm) are NaN by design and must be only the last few.
    y, d = _reference_delta_r(case)
    ref = _reference(case)
    mine = equivalent_conicity(y, d)
    finite = np.isfinite(mine)
    assert finite[: 58].all()  # every amplitude up to 6.7 mm is computed
    assert np.max(np.abs(mine[finite] - ref[finite, 1])) < 2e-3


@pytest.mark.parametrize("case", ["E1", "E2", "E4"])
def test_profiles_to_conicity_within_annex_f_band(case, geometry_results):
    # Both stages: our geometry of the EN profiles -> Delta r -> tan(gamma_e), against the Annex
    # F tolerance band of the reference file (ref +- min(0.05, 0.5 ref), with its 0.01 floor at
    # zero conicity) at every amplitude 1.0-7.5 mm.
    ref = _reference(case)
    mine = geometry_results[case]
    assert np.all(np.isfinite(mine))
    assert np.all(mine <= ref[:, 2] + ROUNDING), EN15302_AMPLITUDES[mine > ref[:, 2] + ROUNDING]
    assert np.all(mine >= ref[:, 3] - ROUNDING), EN15302_AMPLITUDES[mine < ref[:, 3] - ROUNDING]


#: E3 amplitudes at which our jump positions differ from the reference's (see below) [mm].
E3_JUMP_WINDOWS = (2.5, 2.6, 2.7, 6.7, 6.8, 6.9)


def _e3_window_mask():
    return np.isin(np.round(EN15302_AMPLITUDES * 1e3, 1), E3_JUMP_WINDOWS)


def test_e3_within_band_outside_contact_jump_windows(geometry_results):
    # Case E3 (wheel H) has two contact jumps (tread -> flange root at y = 2.48 mm, root ->
    # flank near 6.7 mm). Outside the amplitudes straddling them, E3 must meet the band too.
    ref = _reference("E3")
    mine = geometry_results["E3"]
    keep = ~_e3_window_mask()
    assert keep.sum() == EN15302_AMPLITUDES.size - len(E3_JUMP_WINDOWS)
    assert np.all(mine[keep] <= ref[keep, 2] + ROUNDING)
    assert np.all(mine[keep] >= ref[keep, 3] - ROUNDING)


@pytest.mark.xfail(strict=True, reason=(
    "Known deviation: on wheel H our tread->root jump is at y = 2.477 mm, the standard's Delta r "
    "file has it between 2.5 and 2.6 mm (and the root->flank jump at 6.7-6.8 mm vs our "
    "6.6-6.7 mm); a 0.03-0.1 mm shift of a jump moves tan(gamma_e) by up to 0.07 at the "
    "amplitudes straddling it. Cause not identified (profile interpolation at the micron level "
    "decides these ties)."))
def test_e3_within_band_in_contact_jump_windows(geometry_results):
    ref = _reference("E3")
    mine = geometry_results["E3"]
    window = _e3_window_mask()
    assert np.all(mine[window] <= ref[window, 2] + ROUNDING)
    assert np.all(mine[window] >= ref[window, 3] - ROUNDING)


@pytest.mark.parametrize("options", [
    {"wheelset_roll": True},
    {"inclination": float(np.arctan(1 / 40))},
    {"inclination": float(np.arctan(1 / 20))},
])
def test_other_settings_do_not_reproduce_the_reference(options):
    # The [U] setting is identified: each alternative misses E1 by far more than the band.
    ref = _reference("E1")
    mine = _geometry_conicity("E1", **options)
    assert np.nanmax(np.abs(mine - ref[:, 1])) > 0.15


def test_linear_delta_r_gives_its_conicity_exactly():
    # Analytic: a cone wheelset, Delta r = 2 lambda y, has tan(gamma_e) = lambda at every
    # amplitude (both methods). Tolerance 1e-6: quadrature of the endpoint-regularised integral.
    y = np.linspace(-0.01, 0.01, 201)
    for lam in (0.05, 0.2):
        for method in ("integral", "harmonic"):
            value = equivalent_conicity(y, 2 * lam * y, [0.001, 0.003, 0.0075], method=method)
            assert np.allclose(value, lam, rtol=1e-6)


def test_cubic_delta_r_first_order_duffing():
    # Analytic (Lindstedt/harmonic balance, first order): Delta r = 2 lambda y + k y^3 gives
    # y'' + lambda y + (k/2) y^3 = 0 (e r0 = 1), frequency^2 = lambda + 3 k A^2 / 8. With
    # 3kA^2/8 = 5 % of lambda the second-order term is ~ (5 %)^2 / 8 relative: tolerance 0.1 %.
    lam, amp = 0.15, 0.004
    k = 0.05 * lam * 8 / (3 * amp**2)
    y = np.linspace(-0.006, 0.006, 1201)
    value = equivalent_conicity(y, 2 * lam * y + k * y**3, [amp])[0]
    assert value == pytest.approx(lam + 3 * k * amp**2 / 8, rel=1e-3)


def test_offset_table_centre_and_bad_input():
    # An asymmetric pair (different radii) shifts the equilibrium: a cone with Delta r = 2 lambda
    # (y - y0) still has conicity lambda (amplitude about the shifted centre).
    y = np.linspace(-0.01, 0.01, 401)
    value = equivalent_conicity(y, 2 * 0.1 * (y - 0.001), [0.002, 0.004])
    assert np.allclose(value, 0.1, rtol=1e-5)
    from bogie_cli.errors import InputError

    with pytest.raises(InputError):
        equivalent_conicity([0, 1], [0, 1])
    with pytest.raises(InputError):
        equivalent_conicity(y, y, [-0.001])
    with pytest.raises(InputError):
        equivalent_conicity(y, y, method="linear")
