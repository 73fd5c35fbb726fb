"""Irregularity spectra and synthesis: published coefficients, variance, seeds, errors."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.track.irregularities import (
    CHANNELS,
    ERRI_OMEGA_C,
    ERRI_OMEGA_R,
    FRA_AMPLITUDE_VERTICAL,
    band_variance,
    erri_b176_coefficients,
    erri_b176_psd,
    harmonic_amplitudes,
    spectrum_psd,
    synthesise_channel,
    synthesise_irregularities,
)

# REFERENCES 6.1 cross-check: the SIMPACK-QCH-style C++ file stores the ERRI B176 PSD as
# b0 / (Omega^4 + a2 Omega^2 + a0). Tolerances follow the digits quoted there: a0 has 5
# significant digits (rel 2e-5), a2 and b0 have 7 (rel 2e-6 allows for the last digit).
QUOTED_A0 = 0.00028855
QUOTED_A2 = 0.6803895
QUOTED_B0 = {
    ("vertical_level", "low"): 2.741619e-7,
    ("vertical_level", "high"): 7.343623e-7,
    ("lateral_alignment", "low"): 1.440846e-7,
    ("lateral_alignment", "high"): 4.164787e-7,
}


@pytest.mark.parametrize(("channel", "level"), list(QUOTED_B0))
def test_erri_b176_coefficients_reproduce_references_cross_check(channel, level):
    c = erri_b176_coefficients(channel, level)
    assert c["a0"] == pytest.approx(QUOTED_A0, rel=2e-5)
    assert c["a2"] == pytest.approx(QUOTED_A2, rel=2e-6)
    assert c["b0"] == pytest.approx(QUOTED_B0[(channel, level)], rel=2e-6)
    # The rational form and the factored form of our PSD are the same function.
    omega = np.array([0.01, 0.1, 1.0, 2.0])
    rational = c["b0"] / (omega**4 + c["a2"] * omega**2 + c["a0"])
    np.testing.assert_allclose(erri_b176_psd(omega, channel, level), rational, rtol=1e-12)


def test_fra_class5_vertical_amplitude_matches_public_code():
    # REFERENCES 6.2 partial corroboration: UVEC's default A_v = 2.095e-5 m^2 rad/m is FRA
    # class 5 (0.2095 cm^2 rad/m); checks the cm^2 -> m^2 conversion (exact decimal).
    assert FRA_AMPLITUDE_VERTICAL[5] == pytest.approx(2.095e-5, rel=1e-12)


def _analytic_erri_band_variance(amplitude, omega_lo, omega_hi):
    # Partial fractions: Omega_c^2 / ((W^2+r^2)(W^2+c^2)) = c^2/(c^2-r^2) [1/(W^2+r^2) -
    # 1/(W^2+c^2)], whose antiderivative is arctan(W/r)/r - arctan(W/c)/c.
    c, r = ERRI_OMEGA_C, ERRI_OMEGA_R

    def prim(w):
        return np.arctan(w / r) / r - np.arctan(w / c) / c

    return amplitude * c**2 / (c**2 - r**2) * (prim(omega_hi) - prim(omega_lo))


@pytest.mark.parametrize(("channel", "amplitude"), [("vertical_level", 4.032e-7),
                                                    ("lateral_alignment", 6.125e-7)])
def test_synthesised_variance_equals_analytic_band_integral(channel, amplitude):
    level = "low" if amplitude == 4.032e-7 else "high"
    lam_min, lam_max, period = 3.0, 150.0, 10_000.0
    expected = _analytic_erri_band_variance(amplitude, 2 * np.pi / lam_max, 2 * np.pi / lam_min)
    # Numerical band integral of the module: Simpson on 4001 log points, error << 1e-6.
    psd = spectrum_psd("erri_b176", level, channel)
    assert band_variance(psd, lam_min, lam_max) == pytest.approx(expected, rel=1e-6)
    # Over one full period the sample variance of a random-phase harmonic sum equals the sum
    # of a_k^2/2 exactly; what remains is the rectangle rule of the band integral at spacing
    # 1/P (~1e-4 relative) and the linear-interpolation loss at short wavelengths (< 0.1 %),
    # so 0.5 % is a safe bound.
    s = np.arange(0.0, period, 0.25)
    x = synthesise_irregularities("erri_b176", level, s, seed=3, period=period,
                                  channels=(channel,))[channel]
    assert np.var(x) == pytest.approx(expected, rel=5e-3)
    assert abs(np.mean(x)) < 1e-6 * np.std(x) + 1e-12  # no harmonic at f = 0


def test_same_seed_identical_different_seed_different():
    s = np.arange(0.0, 2000.0, 0.25)
    a = synthesise_irregularities("erri_b176", "low", s, seed=5)
    b = synthesise_irregularities("erri_b176", "low", s, seed=5)
    c = synthesise_irregularities("erri_b176", "low", s, seed=6)
    for name in CHANNELS:
        np.testing.assert_array_equal(a[name], b[name])
        assert not np.allclose(a[name], c[name])
        assert np.std(a[name]) > 0.0


def test_channels_use_independent_streams():
    s = np.arange(0.0, 10_000.0, 0.25)
    full = synthesise_irregularities("erri_b176", "low", s, seed=9)
    part = synthesise_irregularities("erri_b176", "low", s, seed=9,
                                     channels=("vertical_level", "gauge_deviation"))
    # Switching a channel off leaves the other channels' realisations unchanged.
    np.testing.assert_array_equal(part["vertical_level"], full["vertical_level"])
    np.testing.assert_array_equal(part["gauge_deviation"], full["gauge_deviation"])
    assert not np.any(part["lateral_alignment"]) and not np.any(part["cross_level"])
    # Distinct streams: vertical and lateral are uncorrelated (|r| ~ 1/sqrt(#harmonics) ~ 0.02
    # expected; 0.1 is 5 sigma).
    r = np.corrcoef(full["vertical_level"], full["lateral_alignment"])[0, 1]
    assert abs(r) < 0.1


def test_realisation_independent_of_grid_step_and_run_length():
    fine = np.arange(0.0, 3000.0, 0.1)
    coarse = np.arange(0.0, 1000.0, 0.5)
    a = synthesise_irregularities("erri_b176", "low", fine, seed=1)["vertical_level"]
    b = synthesise_irregularities("erri_b176", "low", coarse, seed=1)["vertical_level"]
    # Same continuous function sampled at the common points; the only difference is the linear
    # interpolation from the internal grid (step <= 3/64 m), below 0.2 % of the rms.
    np.testing.assert_allclose(a[::5][: b.size], b, atol=2e-3 * np.std(b))


def test_scale_factor_scales_all_channels():
    s = np.arange(0.0, 500.0, 0.25)
    one = synthesise_irregularities("fra", 4, s, seed=2, wavelength_min=2.0)
    half = synthesise_irregularities("fra", 4, s, seed=2, wavelength_min=2.0, scale=0.5)
    for name in CHANNELS:
        np.testing.assert_allclose(half[name], 0.5 * one[name], rtol=1e-12)


def test_bad_spectrum_level_and_band_raise_input_error():
    s = np.arange(0.0, 10.0, 0.25)
    with pytest.raises(InputError) as info:
        synthesise_irregularities("erri_b177", "low", s, seed=0)
    assert info.value.field == "irregularities.spectrum"
    with pytest.raises(InputError) as info:
        synthesise_irregularities("erri_b176", 3, s, seed=0)
    assert info.value.field == "irregularities.level"
    with pytest.raises(InputError):
        synthesise_irregularities("fra", 7, s, seed=0)
    with pytest.raises(InputError) as info:
        synthesise_irregularities("fra", 6, s, seed=0, wavelength_min=50.0, wavelength_max=20.0)
    assert info.value.field == "irregularities.wavelength_max"


def test_fft_synthesis_equals_the_defining_harmonic_sum():
    # The FFT evaluation must equal x(s) = sum_k a_k cos(2 pi k s / P + phi_k) with the same
    # phases (drawn first from the same generator). Only the linear interpolation from the
    # internal grid (step <= 3/64 m) differs: worst case (pi h / lambda_min)^2 / 8 of the
    # amplitude at 3 m, i.e. < 1e-3 of the rms; checked at 2e-3 rms.
    psd = spectrum_psd("erri_b176", "high", "lateral_alignment")
    s = np.arange(-50.0, 150.0, 0.37)
    x = synthesise_channel(psd, s, np.random.default_rng(8))
    index, amplitude = harmonic_amplitudes(psd, 3.0, 150.0, 10_000.0)
    phase = np.random.default_rng(8).uniform(0.0, 2.0 * np.pi, size=index.size)
    direct = (amplitude[:, None] * np.cos(2 * np.pi * index[:, None] / 10_000.0 * s[None, :]
                                          + phase[:, None])).sum(axis=0)
    np.testing.assert_allclose(x, direct, atol=2e-3 * np.std(direct))
