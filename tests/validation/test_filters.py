"""Comfort weightings and safety filters against published test vectors and analytic gains.

Sources (copied from /work/shared/reference/REFERENCES.md into tests/data/post/, numbers only):
- 5.1 ISO 2631-1 Wk, Wd at exact one-third-octave centres [V] (formula cross-checked against a
  public WK_TABLE);
- 5.2 EN 12299 Wb (comfpy Qs), Wb (ISO 2631-4 / BS 6841 Qs), Wc, Wd, Wp at nominal frequencies
  [S]/[D] (comfpy, GPL-3.0: only numbers are reproduced, no code);
- 5.3 Sperling Bz [S] (comfpy).
All tables are printed to 4 decimals, so their rounding error is 5e-5; the tolerance 1e-4 is that
rounding plus margin (stricter than the 1e-3 the brief asks for).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from bogie_cli.errors import InputError
from bogie_cli.post.filters import (
    analog_response,
    apply_weighting,
    bandpass,
    digital_sos,
    lowpass,
    minimum_sample_rate,
    sperling_magnitude,
    weighting_magnitude,
)

TABLE_TOL = 1.0e-4  # 4-decimal tables: rounding 5e-5, plus margin

DATA = Path(__file__).resolve().parents[1] / "data" / "post"
# tests/data/post/*.csv: copied from REFERENCES.md 5.1-5.3 (provenance in tests/data/README.md).
_ISO = np.genfromtxt(DATA / "iso2631_wk_wd.csv", delimiter=",", names=True, skip_header=2)
ISO_WK, ISO_WD, ISO_N = _ISO["wk"], _ISO["wd"], _ISO["n"]
_EN = np.genfromtxt(DATA / "en12299_sperling_weightings.csv", delimiter=",", names=True,
                    skip_header=2)
NOMINAL = _EN["frequency_hz"]
EN12299 = {name: _EN[name] for name in ("Wb", "Wb_iso2631_4", "Wc", "Wd", "Wp")}
SPERLING_BZ = _EN["Bz"]


def test_iso2631_wk_wd_test_vectors():
    f = 10.0 ** (ISO_N / 10.0)  # exact centres, as the table was evaluated
    assert ISO_N.size == 30
    # REFERENCES 5.1 [V]; 4-decimal table -> 1e-4.
    np.testing.assert_allclose(weighting_magnitude("Wk", f), ISO_WK, rtol=0, atol=TABLE_TOL)
    np.testing.assert_allclose(weighting_magnitude("Wd", f), ISO_WD, rtol=0, atol=TABLE_TOL)


@pytest.mark.parametrize("name", sorted(EN12299))
def test_en12299_test_vectors(name):
    # REFERENCES 5.2 [D] rows (Wb with the comfpy Q factors and, separately, the ISO 2631-4 /
    # BS 6841 ones, since which Q EN 12299 uses is open [U]); 4-decimal table -> 1e-4.
    np.testing.assert_allclose(weighting_magnitude(name, NOMINAL), EN12299[name], rtol=0,
                               atol=TABLE_TOL)


def test_thesis_names_are_the_complete_weightings():
    # Thesis Eq. 5: Wad = Wa x Wd(Ht), Wab = Wa x Wb(Ht Hs): the full EN 12299 Wd and Wb, so
    # they must reproduce the REFERENCES 5.2 Wd and Wb rows (4 decimals -> 1e-4).
    np.testing.assert_allclose(weighting_magnitude("Wad", NOMINAL), EN12299["Wd"], atol=TABLE_TOL)
    np.testing.assert_allclose(weighting_magnitude("Wab", NOMINAL), EN12299["Wb"], atol=TABLE_TOL)
    # Wa is the Butterworth band-pass 0.4-100 Hz: |Wa| = 1/sqrt(2) at both corners (analytic,
    # Q = 1/sqrt(2) second-order sections; the other section contributes < 2e-5 there).
    np.testing.assert_allclose(weighting_magnitude("Wa", [0.4, 100.0]), 2**-0.5, atol=2e-5)


def test_sperling_bz_by_values():
    # REFERENCES 5.3 [S] Bz values (4 decimals -> 1e-4); By = 1.25 Bz by definition.
    np.testing.assert_allclose(sperling_magnitude(NOMINAL), SPERLING_BZ, atol=TABLE_TOL)
    np.testing.assert_allclose(sperling_magnitude(NOMINAL, "lateral"),
                               1.25 * SPERLING_BZ, atol=1.25 * TABLE_TOL)
    # The rational filter used for time signals must have exactly the published magnitude
    # (algebraic identity; 1e-12 is round-off).
    f = np.linspace(0.05, 100.0, 400)
    np.testing.assert_allclose(np.abs(analog_response("Bz", f)), sperling_magnitude(f),
                               rtol=1e-12)


def _sine_gain(name, fs, f, method, duration=40.0, settle=10.0, offset=0.3):
    t = np.arange(0.0, duration, 1.0 / fs)
    x = 2.0 * np.sin(2 * np.pi * f * t) + offset
    y = apply_weighting(x, fs, name, method=method)[int(settle * fs):]
    y = y - np.mean(y)  # the offset passes with the DC gain (0 or 1); the ac part is tested
    return np.sqrt(np.mean(y**2)) / (2.0 / np.sqrt(2.0))


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wb", "Wc", "Wp", "By", "Bz"])
@pytest.mark.parametrize("method", ["fft", "iir"])
def test_digital_sine_gain_matches_analog(name, method):
    fs = 1000.0
    # 30 s evaluated after 10 s settling: an integer number of periods for each f.
    for f in (0.8, 2.0, 5.0, 12.5, 30.0):
        gain = _sine_gain(name, fs, f, method)
        # Brief: within 1 % of |H(f)| for f well below Nyquist. Bilinear warping at f/fs = 0.03
        # is < 0.5 %; the FFT realisation is exact apart from the start-up transient.
        assert gain == pytest.approx(float(weighting_magnitude(name, f)), rel=0.01), f


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wb", "Bz"])
def test_fft_realisation_is_exact_close_to_nyquist(name):
    # At fs = 200 Hz (the lowest accepted: 2 x 80 Hz) the FFT convolution has no frequency
    # warping, so the analog gain holds up to 60 Hz; 0.2 % allows the start-up transient.
    fs = 200.0
    for f in (0.8, 10.0, 40.0, 60.0):
        assert _sine_gain(name, fs, f, "fft") == pytest.approx(
            float(weighting_magnitude(name, f)), rel=2e-3), f


def test_iir_sections_follow_analog_response():
    # Bilinear transform with prewarping: digital |H| within 1 % of analog below fs/20
    # (frequency warping (fs/pi) tan(pi f/fs) - f is 0.8 % of f at f = fs/20).
    fs = 1000.0
    f = np.linspace(0.3, 50.0, 200)
    for name in ("Wk", "Wd", "Wb", "Wc", "Wp", "Bz"):
        _, h = signal.sosfreqz(digital_sos(name, fs), worN=f, fs=fs)
        np.testing.assert_allclose(np.abs(h), weighting_magnitude(name, f), rtol=0.01,
                                   err_msg=name)


def test_constant_offset_does_not_ring():
    # Steady-state start: a constant through a weighting with a high-pass gives exactly 0 and
    # through Wp (no high-pass, DC gain 1, analytic) gives the constant.
    x = np.full(4000, 1.5)
    for method in ("fft", "iir"):
        assert np.max(np.abs(apply_weighting(x, 400.0, "Wd", method))) < 1e-9
        np.testing.assert_allclose(apply_weighting(x, 400.0, "Wp", method), 1.5, atol=1e-9)


def test_low_sample_rate_is_rejected():
    assert minimum_sample_rate("Wk") == 160.0
    with pytest.raises(InputError, match="at least 160 Hz"):
        apply_weighting(np.zeros(1000), 100.0, "Wk")
    with pytest.raises(InputError, match="unknown weighting"):
        weighting_magnitude("Wz", 1.0)


def test_lowpass_and_bandpass_gains_are_butterworth_squared():
    fs = 1000.0
    t = np.arange(0.0, 20.0, 1.0 / fs)
    core = slice(int(2 * fs), int(18 * fs))  # away from the ends of the forward-backward pass
    def warp(f):
        # scipy.signal.butter designs by the bilinear transform with prewarped corners, so the
        # exact digital Butterworth magnitude uses tan(pi f / fs) in place of f.
        return np.tan(np.pi * np.asarray(f) / fs)

    for f in (2.0, 20.0, 30.0):
        y = lowpass(np.sin(2 * np.pi * f * t), fs, cutoff=20.0, order=4)
        gain = np.sqrt(2.0 * np.mean(y[core] ** 2))
        # Analytic: forward-backward 4th-order Butterworth, |H|^2 = 1 / (1 + (f/fc)^8) with
        # warped frequencies; 1e-3 relative allows the 16 s window's end effects.
        assert gain == pytest.approx(1.0 / (1.0 + (warp(f) / warp(20.0)) ** 8), rel=1e-3), f
    lo, hi = 4.0, 8.0
    for f in (6.0, 4.0, 9.0):
        y = bandpass(np.sin(2 * np.pi * f * t), fs, lo, hi, order=2)
        gain = np.sqrt(2.0 * np.mean(y[core] ** 2))
        # Analytic band-pass Butterworth of prototype order 2, applied twice:
        # |H|^2 = 1 / (1 + ((W^2 - Wlo Whi) / (W (Whi - Wlo)))^4), W the warped frequencies.
        x = (warp(f) ** 2 - warp(lo) * warp(hi)) / (warp(f) * (warp(hi) - warp(lo)))
        assert gain == pytest.approx(1.0 / (1.0 + x**4), rel=1e-3), f
    with pytest.raises(InputError):
        lowpass(np.zeros(100), 30.0, cutoff=20.0)
