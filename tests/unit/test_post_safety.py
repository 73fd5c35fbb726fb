"""EN 14363 processing (thesis Eq. 6-12) on synthetic forces with analytic answers."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.post.common import RecordTooShort, sliding_mean, sliding_rms
from bogie_cli.post.safety import (
    derailment_quotient,
    estimate_hunting_frequency,
    prudhomme_limit,
    safety_metrics,
    stability_rms,
    track_shift_force,
)

FS = 500.0  # [Hz]


def _record(length, speed, n_wheelsets=2):
    t = np.arange(0.0, length / speed, 1.0 / FS)
    s = speed * t
    return t, s, np.zeros((t.size, n_wheelsets, 2))


def test_constant_sum_y_gives_that_value():
    _, s, y = _record(60.0, 20.0)
    y[:, 0, 0], y[:, 0, 1] = 12e3, 3e3
    y[:, 1, 0], y[:, 1, 1] = -4e3, -6e3
    value, per_axle = track_shift_force(s, y, FS)
    # A constant passes the unity-DC-gain low-pass and any mean unchanged; 1e-9 round-off.
    np.testing.assert_allclose(per_axle, [15e3, 10e3], rtol=1e-9)
    assert value == pytest.approx(15e3, rel=1e-9)


def test_spike_shorter_than_window_is_attenuated_by_the_sliding_mean():
    speed = 5.0  # slow: the 20 Hz filter spreads the spike by ~0.05 s = 0.25 m only
    _, s, y = _record(40.0, speed, n_wheelsets=1)
    height, length, start = 50e3, 0.5, 20.0
    y[(s >= start) & (s < start + length), 0, 0] = height
    value, _ = track_shift_force(s, y, FS)
    # A window holding the whole spike averages it to H L / 2 m (2 m window). At least two of
    # the 0.5 m-spaced windows hold it with 0.25 m margin, so the 99.85 % percentile is that
    # value; 1 % allows the samples at the spike edges (2 mm of 0.5 m) and the filter's tails.
    assert value == pytest.approx(height * length / 2.0, rel=0.01)


def test_sliding_mean_follows_distance_not_time():
    # Speed varying 5 -> 15 m/s: a signal linear in distance has window mean = value at the
    # window centre (exact for the piecewise-linear interpolant; 1e-10 is round-off).
    t = np.arange(0.0, 5.0, 1.0 / FS)
    s = 5.0 * t + 1.0 * t**2
    centres, mean = sliding_mean(s, 3.0 * s + 1.0, 2.0, 0.5)
    np.testing.assert_allclose(mean, 3.0 * centres + 1.0, rtol=1e-10)
    assert centres[0] == pytest.approx(1.0) and np.allclose(np.diff(centres), 0.5)
    # Sliding rms of a sine in distance with whole wavelengths per window: A / sqrt(2).
    _, r = sliding_rms(s, 2.0 * np.sin(2 * np.pi * s / 0.5), 2.0, 0.5)
    # 1e-4 allows the linear interpolation of sin^2 between samples (0.03 m apart at 15 m/s and
    # 500 Hz, against the 0.25 m period of sin^2); measured 2e-5.
    np.testing.assert_allclose(r, 2.0 / np.sqrt(2.0), rtol=1e-4)


def test_derailment_quotient_of_constant_forces_is_their_ratio():
    _, s, y = _record(30.0, 15.0)
    q = np.full_like(y, 60e3)
    y[:, 0, 0] = -24e3  # rail pushes the left wheel to the right: left flange loaded
    q[:, 0, 0] = 48e3
    y[:, 1, 1] = 9e3  # right flange of wheelset 1
    value, per_wheel = derailment_quotient(s, y, q, FS)
    # Ratio of constants, towards-the-flange sign; 1e-9 round-off.
    np.testing.assert_allclose(per_wheel, [[0.5, 0.0], [0.0, 0.15]], atol=1e-9)
    assert value == pytest.approx(0.5, rel=1e-9)


def test_stability_rms_of_hunting_sine():
    f0, amplitude = 5.0, 8e3
    t, s, y = _record(300.0, 25.0)  # 100 m = 4 s = 20 whole periods per window
    y[:, 0, 0] = amplitude * np.sin(2 * np.pi * f0 * t)
    y[:, 1, 1] = 0.5 * amplitude * np.sin(2 * np.pi * f0 * t)
    value, per_axle, used = stability_rms(s, y, FS, hunting_frequency=f0)
    # rms of A sin = A/sqrt(2), times the band-pass gain at its centre region: forward-backward
    # Butterworth 3-7 Hz of prototype order 2, |H|^2 = 1/(1 + x^4) with warped frequencies,
    # 0.99938 at 5 Hz. 1e-3 allows the filter's end effects and edge interpolation.
    w = np.tan(np.pi * np.array([f0, 3.0, 7.0]) / FS)
    x = (w[0] ** 2 - w[1] * w[2]) / (w[0] * (w[2] - w[1]))
    gain = 1.0 / (1.0 + x**4)
    np.testing.assert_allclose(per_axle, np.array([1.0, 0.5]) * amplitude / np.sqrt(2) * gain,
                               rtol=1e-3)
    assert value == per_axle[0] and used == f0


def test_hunting_frequency_estimate():
    rng = np.random.default_rng(14363)
    t = np.arange(0.0, 20.0, 1.0 / FS)
    x = np.sin(2 * np.pi * 6.3 * t) + 0.3 * rng.standard_normal(t.size)
    # Welch 0.25 Hz bins with parabolic refinement: within a quarter bin of the true peak.
    assert estimate_hunting_frequency(x, FS) == pytest.approx(6.3, abs=0.07)


def test_safety_metrics_names_limits_and_errors():
    t, s, y = _record(150.0, 25.0)
    q = np.full_like(y, 70e3)
    y[:, :, 0] = 5e3 + 2e3 * np.sin(2 * np.pi * 4.0 * t)[:, None]
    p0 = 140e3
    m = safety_metrics(s, y, q, p0, FS, hunting_frequency=4.0,
                       bogie_lateral_acceleration=np.sin(2 * np.pi * 4.0 * t), bogie_mass=2500.0)
    for name in ("track_shift_force", "stability_rms", "derailment_quotient"):
        assert name in m and f"{name}_limit" in m
    assert m["track_shift_force_limit"].value == pytest.approx(float(prudhomme_limit(p0)))
    assert m["stability_rms_limit"].value == pytest.approx(0.5 * float(prudhomme_limit(p0)))
    assert m["derailment_quotient_limit"].value == 0.8
    assert m["track_shift_force"].limit == m["track_shift_force_limit"].value
    assert m["stability_acceleration_rms_limit"].value == pytest.approx(5.75)
    assert set(m["derailment_quotient"].per_point) == {
        "wheelset0_left", "wheelset0_right", "wheelset1_left", "wheelset1_right"}
    # Shorter than the 100 m stability window: a clear error that is also a ValueError.
    with pytest.raises(RecordTooShort, match="100 m"):
        safety_metrics(s[:1000], y[:1000], q[:1000], p0, FS, hunting_frequency=4.0)
    with pytest.raises(ValueError):
        track_shift_force(s[:10], y[:10], FS)
    with pytest.raises(InputError, match="increase"):
        track_shift_force(s[::-1].copy(), y, FS)
    with pytest.raises(InputError, match="bogie_mass|bogie mass"):
        safety_metrics(s, y, q, p0, FS, hunting_frequency=4.0,
                       bogie_lateral_acceleration=np.zeros(t.size))
    with pytest.raises(InputError, match="dimensions"):
        track_shift_force(s, y[:, :, 0], FS)
    with pytest.raises(InputError, match="static axle load"):
        safety_metrics(s, y, q, -1.0, FS, hunting_frequency=4.0)
