"""PSD of synthesised irregularities against the target spectra (REFERENCES section 6).

Method: synthesise 100 km of one channel (period 100 km, table step 0.25 m), estimate its
one-sided PSD per cycle/m with Welch (Hann, 4096-sample = 1024 m segments, 50 % overlap, about
194 segments) and compare with the target ``G(f) = 2 pi S(2 pi f)`` summed over the same Welch
bins, in octave bands inside the synthesis band 3-150 m.

Why octave bands and 10 %: for a Gaussian process a single Welch bin with ~194 overlapping
Hann segments has a relative standard error of about 1/sqrt(0.9 * 194) = 7.6 %, so a 10 % check
per bin would fail on a good generator in a sizeable fraction of bins. Each octave band below
holds 10 to 120 bins, which brings the scatter of the band sum to 2.4 % or less, so 10 % is
more than 4 standard errors (observed: < 1.5 %). The bands stay 1.5 bins (Hann main lobe) and
more away from the synthesis band edges 1/150 and 1/3 cycle/m, where the spectrum drops to
zero and leakage biases the estimate low.

Certainty: the ERRI B176 vertical and lateral spectra are [V] (numbers) in REFERENCES 6.1;
the ERRI cross-level form and the FRA spectra are [U]: for those the test checks that the
generator reproduces *our* formula, not that the formula is the standard's; the ERRI gauge
amplitude is not in REFERENCES at all.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import welch

from bogie_cli.track.irregularities import spectrum_psd, synthesise_irregularities

STEP = 0.25  # [m]
LENGTH = 100_000.0  # [m]
OCTAVES = (0.01, 0.02, 0.04, 0.08, 0.16, 0.25)  # [cycle/m], inside 1/150 .. 1/3


@pytest.mark.parametrize(
    ("spectrum", "level", "channel"),
    [
        ("erri_b176", "low", "vertical_level"),  # [V]
        ("erri_b176", "high", "vertical_level"),  # [V]
        ("erri_b176", "low", "lateral_alignment"),  # [V]
        ("erri_b176", "high", "lateral_alignment"),  # [V]
        ("erri_b176", "low", "cross_level"),  # [U] form
        ("erri_b176", "high", "gauge_deviation"),  # [U] amplitude not in REFERENCES
        ("fra", 5, "vertical_level"),  # [U]
        ("fra", 2, "lateral_alignment"),  # [U]
        ("fra", 6, "cross_level"),  # [U]
    ],
)
def test_welch_psd_matches_target_in_octave_bands(spectrum, level, channel):
    s = np.arange(0.0, LENGTH, STEP)
    x = synthesise_irregularities(spectrum, level, s, seed=11, period=LENGTH,
                                  channels=(channel,))[channel]
    f, g_welch = welch(x, fs=1.0 / STEP, nperseg=4096)
    g_target = 2.0 * np.pi * spectrum_psd(spectrum, level, channel)(2.0 * np.pi * f[1:])
    f, g_welch = f[1:], g_welch[1:]
    for lo, hi in zip(OCTAVES[:-1], OCTAVES[1:], strict=True):
        band = (f >= lo) & (f < hi)
        assert band.sum() >= 10
        ratio = g_welch[band].sum() / g_target[band].sum()
        # 10 % band tolerance: > 4 standard errors of the Welch band estimate (docstring).
        assert ratio == pytest.approx(1.0, abs=0.10), (lo, hi, ratio)
