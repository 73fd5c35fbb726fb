"""Comfort metrics against analytic results for synthetic floor accelerations.

References: thesis Eq. 2 (RMS), Eq. 3 (Wz = 4.42 a_w,rms^0.3), Eq. 4 and Table 2 (N_MV and the
comfort classes), REFERENCES 5.2 (N_MV simplified method) and 5.3 (spectral Sperling form).
The weighting gains themselves are validated in test_filters.py; here an analytic signal must
give the analytic metric through the whole pipeline (filtering, blocks, percentiles, maxima).
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.post.comfort import (
    comfort_class,
    comfort_metrics,
    iso2631_weighted_rms,
    nmv_simplified,
    sperling_wz,
    sperling_wz_spectral,
)
from bogie_cli.post.filters import weighting_magnitude

FS = 200.0  # lowest accepted rate for the 80 Hz band [Hz]
DURATION = 62.0  # 12 full 5 s blocks plus a dropped 2 s remainder [s]


def _sine(amplitude, frequency, duration=DURATION, phase=0.0):
    t = np.arange(0.0, duration, 1.0 / FS)
    return amplitude * np.sin(2 * np.pi * frequency * t + phase)


def _floor(lateral=None, vertical=None, longitudinal=None, n_points=1):
    n = int(round(DURATION * FS))
    a = np.zeros((n, n_points, 3))
    for axis, sig in enumerate((longitudinal, lateral, vertical)):
        if sig is not None:
            a[:, 0, axis] = sig
    return a


def test_sine_gives_analytic_metrics():
    amp_y, f_y = 0.4, 1.0  # lateral sine near the Wd plateau
    amp_z, f_z = 0.3, 6.0  # vertical sine near the Wb/Wk peak (whole periods in 5 s and 62 s)
    a = _floor(lateral=_sine(amp_y, f_y), vertical=_sine(amp_z, f_z))
    m = comfort_metrics(a, FS, point_names=["centre"])
    # Thesis Eq. 2: RMS of a sine over whole periods is A/sqrt(2); 1e-9 is round-off.
    assert m["rms_lateral"].value == pytest.approx(amp_y / np.sqrt(2), rel=1e-9)
    assert m["rms_vertical"].value == pytest.approx(amp_z / np.sqrt(2), rel=1e-9)
    # ISO 2631-1: weighted rms = |W(f)| A / sqrt(2). The odd-reflection start continues a sine
    # exactly, so only FFT round-off and padding wrap remain (~1e-8); 1e-5.
    assert m["iso2631_lateral"].value == pytest.approx(
        float(weighting_magnitude("Wd", f_y)) * amp_y / np.sqrt(2), rel=1e-5)
    assert m["iso2631_vertical"].value == pytest.approx(
        float(weighting_magnitude("Wk", f_z)) * amp_z / np.sqrt(2), rel=1e-5)
    # Thesis Eq. 3: Wz = 4.42 (|B(f)| A / sqrt 2)^0.3 (1e-5 as above).
    for key, name, amp, f in (("wz_lateral", "By", amp_y, f_y), ("wz_vertical", "Bz", amp_z, f_z)):
        expected = 4.42 * (float(weighting_magnitude(name, f)) * amp / np.sqrt(2)) ** 0.3
        assert m[key].value == pytest.approx(expected, rel=1e-5), key
    # N_MV of a stationary sine = 6 sqrt((|Wd(fy)| Ay/sqrt2)^2 + (|Wb(fz)| Az/sqrt2)^2): every
    # 5 s block holds whole periods, so all block rms are equal and so is their 95th percentile
    # (1e-5 as above).
    expected_nmv = 6.0 * np.hypot(float(weighting_magnitude("Wd", f_y)) * amp_y / np.sqrt(2),
                                  float(weighting_magnitude("Wb", f_z)) * amp_z / np.sqrt(2))
    assert m["nmv"].value == pytest.approx(expected_nmv, rel=1e-5)
    assert m["nmv"].classification == comfort_class(expected_nmv)
    assert m["nmv"].per_point == {"centre": m["nmv"].value}


def test_nmv_single_axis_sine_each_direction():
    # N_MV of a stationary sine in one axis = 6 |W(f)| A / sqrt(2) (brief, from thesis Eq. 4);
    # x and y use Wd, z uses Wb. 1e-5: sine continued exactly before the start, see above.
    for axis, name in ((0, "Wd"), (1, "Wd"), (2, "Wb")):
        for f in (0.8, 4.0, 12.0):
            a = np.zeros((int(DURATION * FS), 1, 3))
            a[:, 0, axis] = _sine(0.5, f)
            expected = 6.0 * float(weighting_magnitude(name, f)) * 0.5 / np.sqrt(2)
            assert nmv_simplified(a, FS)[0] == pytest.approx(expected, rel=1e-5), (axis, f)
    # A cosine start is continued only to first order (value and slope); its start-up error on
    # the 62 s rms stays below 1 % (measured 0.55 % at 1 Hz through Wd, 0.12 % at 4 Hz, Wb).
    a = np.zeros((int(DURATION * FS), 1, 3))
    a[:, 0, 1] = _sine(0.5, 1.0, phase=np.pi / 2)
    assert iso2631_weighted_rms(a[:, :, 1], FS, "lateral")[0] == pytest.approx(
        float(weighting_magnitude("Wd", 1.0)) * 0.5 / np.sqrt(2), rel=0.01)


def _block_rms_statistics(name, block=5.0):
    """Mean and relative std of the 5 s rms of unit-PSD white noise weighted by ``name``.

    Gaussian process theory (Bendat & Piersol, random data, mean-square estimate over T):
    var(ms)/ms^2 = int S^2 df / (T (int S df)^2) for one-sided S, and rel. std(rms) = half of
    rel. std(ms) to first order.
    """
    f = np.linspace(0.0, FS / 2, 20001)
    df = f[1] - f[0]
    s = weighting_magnitude(name, f) ** 2
    mean_square = np.sum(s) * df
    relative_std_ms = np.sqrt(np.sum(s**2) * df / (block * mean_square**2))
    return np.sqrt(mean_square), 0.5 * relative_std_ms


def test_nmv_white_noise_scale_covariance_and_level():
    rng = np.random.default_rng(12299)
    sigma = 0.1
    a = rng.standard_normal((int(302.0 * FS), 3, 3)) * sigma
    base = nmv_simplified(a, FS)
    # N_MV is linear in the acceleration amplitude (weighting, rms and percentile are all
    # positively homogeneous of degree 1): exact up to round-off.
    np.testing.assert_allclose(nmv_simplified(3.7 * a, FS), 3.7 * base, rtol=1e-12)
    # Level: white noise of one-sided PSD S0 = 2 sigma^2 / fs. Each axis' 5 s rms is close to
    # normal with the mean and std of _block_rms_statistics, so its 95th percentile is
    # mean (1 + 1.645 rel_std). With 60 blocks the sample percentile scatters by about 1 %
    # (checked over 20 seeds: mean ratio 1.001, std 0.009); 4 % is four of those.
    s0 = 2.0 * sigma**2 / FS
    (rms_wd, std_wd), (rms_wb, std_wb) = _block_rms_statistics("Wd"), _block_rms_statistics("Wb")
    p95_wd = np.sqrt(s0) * rms_wd * (1.0 + 1.645 * std_wd)
    p95_wb = np.sqrt(s0) * rms_wb * (1.0 + 1.645 * std_wb)
    expected = 6.0 * np.sqrt(2.0 * p95_wd**2 + p95_wb**2)
    np.testing.assert_allclose(base, expected, rtol=0.04)


def test_sperling_time_and_spectral_forms_agree():
    # REFERENCES 5.3 spectral form [2 int (100 B)^2 P df]^0.15 equals thesis Eq. 3 with
    # 4.42 ~ (100 sqrt 2)^0.3 = 4.417 (0.07 % apart); Welch leakage of a sine adds < 0.2 %.
    assert (100.0 * np.sqrt(2.0)) ** 0.3 == pytest.approx(4.42, abs=5e-3)
    for f in (1.0, 4.0, 8.0):
        x = _sine(0.5, f)[:, None]
        time_form = sperling_wz(x, FS, "vertical")[0]
        spectral = sperling_wz_spectral(x, FS, "vertical")[0]
        assert spectral == pytest.approx(time_form, rel=3e-3), f
    # Random vibration too: both estimate the same weighted power, but Welch's Hann windows
    # weight the samples differently, so they scatter by about 1 % in power, 0.3 % in Wz; 1 %.
    rng = np.random.default_rng(5)
    x = rng.standard_normal((int(DURATION * FS), 1)) * 0.2
    assert sperling_wz_spectral(x, FS, "lateral")[0] == pytest.approx(
        sperling_wz(x, FS, "lateral")[0], rel=1e-2)


def test_maximum_over_points_and_per_point_values():
    n = int(DURATION * FS)
    a = np.zeros((n, 3, 3))
    for i, amp in enumerate((0.1, 0.3, 0.2)):
        a[:, i, 1] = _sine(amp, 2.0)
    m = comfort_metrics(a, FS, point_names=["front", "centre", "rear"])
    assert set(m) == {"rms_lateral", "rms_vertical", "wz_lateral", "wz_vertical",
                      "iso2631_lateral", "iso2631_vertical", "nmv"}
    # Worst point is the 0.3 m/s^2 one; exact (the maximum of the per-point values).
    for metric in m.values():
        assert metric.value == max(metric.per_point.values())
    assert m["rms_lateral"].per_point["centre"] == pytest.approx(0.3 / np.sqrt(2), rel=1e-9)
    assert m["nmv"].units == "1" and m["iso2631_lateral"].units == "m/s^2"
    assert "95th percentile" in m["nmv"].method


def test_comfort_classes_of_thesis_table_2():
    # Thesis Table 2 boundaries, 1 2 4 5, lower bound inclusive.
    assert comfort_class(0.99) == "very comfortable"
    assert comfort_class(1.0) == "comfortable"
    assert comfort_class(2.0) == "medium"
    assert comfort_class(3.99) == "medium"
    assert comfort_class(4.0) == "uncomfortable"
    assert comfort_class(5.0) == "very uncomfortable"
