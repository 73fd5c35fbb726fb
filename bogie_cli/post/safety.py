"""Running safety after EN 14363 as used in the thesis (section 3.2, Eq. 6-12).

Forces follow docs/CONVENTIONS.md: ``lateral_force`` Y is the force of the rail on the wheel in
track y (+ left), ``vertical_force`` Q > 0 in compression; arrays have shape
(n_samples, n_wheelsets, 2) with side 0 = left, 1 = right. Signals are sampled uniformly in time
(``sample_rate``) and carry the ``distance`` travelled at each sample, so the sliding windows are
taken along the track whatever the speed.

Processing (REFERENCES 7, GENSYS course page [S]; limits are [U] there):

* track shift force (thesis Eq. 6-8): sum Y per axle, 20 Hz low-pass, 2 m sliding mean every
  0.5 m, then the larger in magnitude of the 0.15 % and 99.85 % percentiles (both tails, as
  EN 14363 evaluates F1 and F2), maximum over axles; limit Prud'homme alpha (10 kN + P0/3).
* running stability, normal method (thesis Eq. 9-10): sum Y band-passed f0 +- 2 Hz, rms over
  100 m windows every 10 m, maximum over windows and axles; limit half the Prud'homme limit.
* running stability, simplified method: bogie-frame lateral acceleration, same filter and
  windows; rms limit (12 - m+/5)/2 m/s^2 and peak limit 12 - m+/5 m/s^2 with m+ the bogie mass
  in t (REFERENCES 7, [U]: not checked against the standard).
* derailment quotient (thesis Eq. 11-12): Y/Q per wheel with Y taken positive when the rail
  pushes the wheel towards the track centre (flange contact: -Y on the left wheel, +Y on the
  right wheel), 20 Hz, 2 m sliding mean every 0.5 m, 99.85 % percentile, maximum over wheels;
  limit 0.8.

The low-pass and band-pass are zero-phase Butterworth filters (forward-backward), see
:mod:`bogie_cli.post.filters`.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

from bogie_cli.errors import InputError
from bogie_cli.post.common import Metric, RecordTooShort, as_array, sliding_mean, sliding_rms
from bogie_cli.post.filters import bandpass, lowpass
from bogie_cli.units import GRAVITY, KN

__all__ = [
    "nadal_limit",
    "prudhomme_limit",
    "static_axle_load",
    "track_shift_force",
    "derailment_quotient",
    "estimate_hunting_frequency",
    "stability_rms",
    "stability_acceleration",
    "simplified_stability_limits",
    "safety_metrics",
    "DERAILMENT_QUOTIENT_LIMIT",
]

DERAILMENT_QUOTIENT_LIMIT = 0.8  # (Y/Q)_lim of thesis Eq. 11 (EN 14363, R >= 250 m) [1]
LOWPASS_CUTOFF = 20.0  # EN 14363 force low-pass [Hz]
SHORT_WINDOW = 2.0  # sliding-mean window for sum Y and Y/Q [m]
SHORT_STEP = 0.5  # its step [m]
STABILITY_WINDOW = 100.0  # sliding-rms window for stability [m]
STABILITY_STEP = 10.0  # its step [m]
STABILITY_HALF_BAND = 2.0  # band-pass f0 +- 2 Hz [Hz]
HUNTING_SEARCH_BAND = (3.0, 9.0)  # where the hunting peak is searched if f0 is not given [Hz]
PERCENTILE = 99.85  # EN 14363 F2 [%]


def nadal_limit(flange_angle: float | np.ndarray, friction_coefficient: float | np.ndarray
                ) -> np.ndarray:
    """Nadal's flange-climb limit Y/Q = (tan g - mu) / (1 + mu tan g) (REFERENCES 2.3).

    Parameters
    ----------
    flange_angle : float or array_like
        Maximum flange contact angle gamma [rad].
    friction_coefficient : float or array_like
        Wheel-rail friction coefficient mu at the flange [1].

    Returns
    -------
    numpy.ndarray
        Limit derailment quotient [1].
    """
    t = np.tan(np.asarray(flange_angle, dtype=float))
    mu = np.asarray(friction_coefficient, dtype=float)
    return (t - mu) / (1.0 + mu * t)


def prudhomme_limit(static_axle_load: float | np.ndarray, alpha: float = 1.0) -> np.ndarray:
    """Prud'homme track-shift limit alpha (10 kN + P0/3), thesis Eq. 6 (2Q0 = P0).

    Parameters
    ----------
    static_axle_load : float or array_like
        Static axle load P0 = 2 Q0 [N].
    alpha : float
        K1 of thesis Eq. 6: 1.0 for passenger vehicles and locomotives, 0.85 for freight
        wagons (REFERENCES 7, [U]) [1].

    Returns
    -------
    numpy.ndarray
        Limit of the track shift force [N].
    """
    p0 = np.asarray(static_axle_load, dtype=float)
    return alpha * (10.0 * KN + p0 / 3.0)


def static_axle_load(vehicle_mass: float, axle_count: int, gravity: float = GRAVITY) -> float:
    """Mean static axle load 2 Q0 = m_veh g / n, thesis Eq. 7.

    Parameters
    ----------
    vehicle_mass : float
        Total vehicle mass [kg].
    axle_count : int
        Number of axles [-].
    gravity : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    float
        Static axle load [N].
    """
    if not vehicle_mass > 0.0 or int(axle_count) < 1:
        raise InputError("vehicle mass must be positive and the axle count at least 1, got "
                         f"{vehicle_mass} kg and {axle_count}", field="vehicle_mass")
    return float(vehicle_mass) * gravity / int(axle_count)


def _forces(x: np.ndarray, name: str) -> np.ndarray:
    arr = as_array(x, name, ndim=3, last=2)
    return arr


def _tail_percentile(values: np.ndarray, two_sided: bool) -> np.ndarray:
    upper = np.percentile(values, PERCENTILE, axis=0)
    if not two_sided:
        return upper
    lower = np.percentile(values, 100.0 - PERCENTILE, axis=0)
    return np.maximum(np.abs(upper), np.abs(lower))


def track_shift_force(distance: np.ndarray, lateral_force: np.ndarray, sample_rate: float,
                      cutoff: float = LOWPASS_CUTOFF) -> tuple[float, np.ndarray]:
    """Track shift force (sum Y)_2m,99.85% per axle and its maximum, thesis Eq. 6 and 8.

    Parameters
    ----------
    distance : array_like
        Distance travelled at each sample, strictly increasing, shape (n,) [m].
    lateral_force : array_like
        Y per wheel, shape (n, n_wheelsets, 2) [N].
    sample_rate : float
        Sample rate [Hz].
    cutoff : float
        Low-pass cutoff [Hz].

    Returns
    -------
    value : float
        Maximum over axles [N].
    per_axle : numpy.ndarray
        Value per axle, shape (n_wheelsets,) [N].

    Raises
    ------
    RecordTooShort
        Record covering less than 2 m of track.
    """
    y = _forces(lateral_force, "lateral_force")
    sum_y = lowpass(y[:, :, 0] + y[:, :, 1], sample_rate, cutoff)
    _, mean = sliding_mean(distance, sum_y, SHORT_WINDOW, SHORT_STEP)
    per_axle = _tail_percentile(mean, two_sided=True)
    return float(np.max(per_axle)), per_axle


def derailment_quotient(distance: np.ndarray, lateral_force: np.ndarray,
                        vertical_force: np.ndarray, sample_rate: float,
                        cutoff: float = LOWPASS_CUTOFF,
                        minimum_vertical_force: float = 1.0) -> tuple[float, np.ndarray]:
    """Derailment quotient (Y/Q)_2m,99.85% per wheel and its maximum, thesis Eq. 11-12.

    Y is counted with the flange-contact sign: positive when the rail pushes the wheel towards
    the track centre, i.e. when the wheel presses its flange against its rail (-Y for the left
    wheel, +Y for the right wheel in the track frame), so a flange-climbing wheel has a positive
    quotient and only the upper (99.85 %) tail is assessed. Q below ``minimum_vertical_force``
    (wheel lift) is replaced by that value: the quotient then becomes very large, which flags
    the unloaded wheel instead of dividing by zero.

    Parameters
    ----------
    distance : array_like
        Distance at each sample, strictly increasing, shape (n,) [m].
    lateral_force : array_like
        Y per wheel, shape (n, n_wheelsets, 2) [N].
    vertical_force : array_like
        Q per wheel, shape (n, n_wheelsets, 2) [N].
    sample_rate : float
        Sample rate [Hz].
    cutoff : float
        Low-pass cutoff [Hz].
    minimum_vertical_force : float
        Floor applied to Q [N].

    Returns
    -------
    value : float
        Maximum over wheels [1].
    per_wheel : numpy.ndarray
        Value per wheel, shape (n_wheelsets, 2) [1].
    """
    y = _forces(lateral_force, "lateral_force")
    q = _forces(vertical_force, "vertical_force")
    if q.shape != y.shape:
        raise InputError(f"vertical_force shape {q.shape} differs from lateral_force {y.shape}",
                         field="vertical_force")
    outward = np.array([-1.0, 1.0])
    ratio = outward * y / np.maximum(q, minimum_vertical_force)
    ratio = lowpass(ratio, sample_rate, cutoff)
    _, mean = sliding_mean(distance, ratio, SHORT_WINDOW, SHORT_STEP)
    per_wheel = _tail_percentile(mean, two_sided=False)
    return float(np.max(per_wheel)), per_wheel


def estimate_hunting_frequency(x: np.ndarray, sample_rate: float,
                               band: tuple[float, float] = HUNTING_SEARCH_BAND) -> float:
    """Frequency of the largest spectral peak in a band (hunting frequency estimate).

    Welch PSD with Hann windows of 4 s (0.25 Hz resolution; shorter if the record is, at least
    2 s), refined by parabolic interpolation
    of the log-PSD around the peak), summed over channels.

    Parameters
    ----------
    x : array_like
        Signal (sum Y per axle or bogie lateral acceleration), time along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    band : tuple of float
        Search band [Hz].

    Returns
    -------
    float
        Peak frequency [Hz].
    """
    arr = as_array(x, "signal")
    flat = arr.reshape(arr.shape[0], -1)
    if flat.shape[0] < 2.0 * sample_rate:
        # Below 2 s the spectral resolution (0.5 Hz) is too coarse to place a 4 Hz wide band.
        raise RecordTooShort(f"the record ({arr.shape[0] / sample_rate:.3g} s) is too short to "
                             "estimate the hunting frequency; give hunting_frequency instead",
                             field="hunting_frequency")
    n_seg = min(flat.shape[0], int(round(4.0 * sample_rate)))
    f, p = signal.welch(flat, fs=sample_rate, nperseg=n_seg, axis=0)
    p = p.sum(axis=1)
    inside = np.flatnonzero((f >= band[0]) & (f <= band[1]))
    if inside.size == 0:
        raise InputError("the hunting search band lies above the Nyquist frequency",
                         field="sample_rate")
    k = inside[np.argmax(p[inside])]
    if 0 < k < f.size - 1 and np.all(p[k - 1:k + 2] > 0.0):
        lm, l0, lp = np.log(p[k - 1:k + 2])
        denom = lm - 2.0 * l0 + lp
        shift = 0.5 * (lm - lp) / denom if denom < 0.0 else 0.0
        return float(f[k] + shift * (f[1] - f[0]))
    return float(f[k])


def _stability_band(hunting_frequency: float) -> tuple[float, float]:
    low = hunting_frequency - STABILITY_HALF_BAND
    if not low > 0.0:
        raise InputError(f"hunting frequency must exceed {STABILITY_HALF_BAND:g} Hz for the "
                         f"f0 +- 2 Hz band-pass, got {hunting_frequency:g} Hz",
                         field="hunting_frequency")
    return low, hunting_frequency + STABILITY_HALF_BAND


def stability_rms(distance: np.ndarray, lateral_force: np.ndarray, sample_rate: float,
                  hunting_frequency: float | None = None) -> tuple[float, np.ndarray, float]:
    """Running stability, normal method: sliding rms of band-passed sum Y, thesis Eq. 9-10.

    Parameters
    ----------
    distance : array_like
        Distance at each sample, strictly increasing, shape (n,) [m].
    lateral_force : array_like
        Y per wheel, shape (n, n_wheelsets, 2) [N].
    sample_rate : float
        Sample rate [Hz].
    hunting_frequency : float or None
        f0; ``None`` estimates it from the sum-Y spectrum in 3-9 Hz
        (:func:`estimate_hunting_frequency`) [Hz].

    Returns
    -------
    value : float
        Maximum over windows and axles [N].
    per_axle : numpy.ndarray
        Maximum over windows per axle [N].
    hunting_frequency : float
        f0 used [Hz].

    Raises
    ------
    RecordTooShort
        Record covering less than 100 m of track.
    """
    y = _forces(lateral_force, "lateral_force")
    sum_y = y[:, :, 0] + y[:, :, 1]
    f0 = (estimate_hunting_frequency(sum_y, sample_rate) if hunting_frequency is None
          else float(hunting_frequency))
    low, high = _stability_band(f0)
    filtered = bandpass(sum_y, sample_rate, low, high)
    _, window_rms = sliding_rms(distance, filtered, STABILITY_WINDOW, STABILITY_STEP)
    per_axle = np.max(window_rms, axis=0)
    return float(np.max(per_axle)), per_axle, f0


def stability_acceleration(distance: np.ndarray, bogie_lateral_acceleration: np.ndarray,
                           sample_rate: float, hunting_frequency: float | None = None
                           ) -> tuple[float, float, np.ndarray, float]:
    """Running stability, simplified method on the bogie-frame lateral acceleration.

    Band-pass f0 +- 2 Hz, rms over 100 m windows every 10 m (REFERENCES 7, [U]).

    Parameters
    ----------
    distance : array_like
        Distance at each sample, shape (n,) [m].
    bogie_lateral_acceleration : array_like
        Shape (n,) or (n, n_bogies) [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    hunting_frequency : float or None
        f0; ``None`` estimates it from this acceleration's spectrum in 3-9 Hz [Hz].

    Returns
    -------
    rms_value : float
        Maximum sliding rms over windows and bogies [m/s^2].
    peak_value : float
        Maximum |band-passed acceleration| [m/s^2].
    per_bogie_rms : numpy.ndarray
        Maximum sliding rms per bogie [m/s^2].
    hunting_frequency : float
        f0 used [Hz].
    """
    acc = as_array(bogie_lateral_acceleration, "bogie_lateral_acceleration")
    if acc.ndim == 1:
        acc = acc[:, None]
    if acc.ndim != 2:
        raise InputError("bogie_lateral_acceleration must have shape (n,) or (n, n_bogies), got "
                         f"{acc.shape}", field="bogie_lateral_acceleration")
    f0 = (estimate_hunting_frequency(acc, sample_rate) if hunting_frequency is None
          else float(hunting_frequency))
    low, high = _stability_band(f0)
    filtered = bandpass(acc, sample_rate, low, high)
    _, window_rms = sliding_rms(distance, filtered, STABILITY_WINDOW, STABILITY_STEP)
    per_bogie = np.max(window_rms, axis=0)
    return float(np.max(per_bogie)), float(np.max(np.abs(filtered))), per_bogie, f0


def simplified_stability_limits(bogie_mass: float) -> tuple[float, float]:
    """Limits of the simplified stability method, (12 - m+/5)/2 rms and 12 - m+/5 peak.

    REFERENCES 7 gives these from memory of EN 14363 / UIC 518 ([U]); m+ is the bogie mass in t.

    Parameters
    ----------
    bogie_mass : float
        Bogie mass m+ [kg].

    Returns
    -------
    rms_limit : float
        [m/s^2].
    peak_limit : float
        [m/s^2].
    """
    if not bogie_mass > 0.0:
        raise InputError(f"bogie mass must be positive, got {bogie_mass} kg", field="bogie_mass")
    peak = 12.0 - (bogie_mass / 1000.0) / 5.0
    return 0.5 * peak, peak


def safety_metrics(distance: np.ndarray, lateral_force: np.ndarray, vertical_force: np.ndarray,
                   static_axle_load: float, sample_rate: float,
                   hunting_frequency: float | None = None,
                   bogie_lateral_acceleration: np.ndarray | None = None,
                   bogie_mass: float | None = None, alpha: float = 1.0,
                   cutoff: float = LOWPASS_CUTOFF) -> dict[str, Metric]:
    """All EN 14363 safety metrics of the thesis (Eq. 6-12).

    Parameters
    ----------
    distance : array_like
        Distance at each sample, strictly increasing, shape (n,) [m].
    lateral_force : array_like
        Y per wheel, shape (n, n_wheelsets, 2) [N].
    vertical_force : array_like
        Q per wheel, shape (n, n_wheelsets, 2) [N].
    static_axle_load : float
        Static axle load P0 = 2 Q0 (:func:`static_axle_load` computes it from the vehicle
        mass and the axle count, thesis Eq. 7) [N].
    sample_rate : float
        Sample rate [Hz].
    hunting_frequency : float or None
        f0 for the stability band-pass; ``None`` estimates it from the spectrum [Hz].
    bogie_lateral_acceleration : array_like or None
        Bogie-frame lateral acceleration (n,) or (n, n_bogies) for the simplified method [m/s^2].
    bogie_mass : float or None
        Bogie mass for the simplified-method limits; required with the acceleration [kg].
    alpha : float
        Prud'homme factor K1: 1 passenger, 0.85 freight ([U]) [1].
    cutoff : float
        Low-pass cut-off of the track shift force and Y/Q signals (20 Hz in EN 14363) [Hz].

    Returns
    -------
    dict of str to Metric
        ``track_shift_force`` [N], ``track_shift_force_limit`` [N], ``stability_rms`` [N],
        ``stability_rms_limit`` [N], ``derailment_quotient`` [1],
        ``derailment_quotient_limit`` [1], and with the bogie acceleration
        ``stability_acceleration_rms``, ``stability_acceleration_rms_limit``,
        ``stability_acceleration_peak``, ``stability_acceleration_peak_limit`` [m/s^2].

    Raises
    ------
    RecordTooShort
        Record covering less than 100 m (the stability window).
    """
    if not (isinstance(static_axle_load, (int, float, np.floating)) and static_axle_load > 0.0):
        raise InputError(f"static axle load must be a positive force in N, got {static_axle_load}",
                         field="static_axle_load")
    if not math.isfinite(alpha) or alpha <= 0.0:
        raise InputError(f"Prud'homme alpha must be positive, got {alpha}", field="alpha")
    y = _forces(lateral_force, "lateral_force")
    axles = [f"wheelset{i}" for i in range(y.shape[1])]
    wheels = [f"wheelset{i}_{side}" for i in range(y.shape[1]) for side in ("left", "right")]
    tsf_limit = float(prudhomme_limit(static_axle_load, alpha))
    tsf, tsf_axle = track_shift_force(distance, y, sample_rate, cutoff)
    stab, stab_axle, f0 = stability_rms(distance, y, sample_rate, hunting_frequency)
    yq, yq_wheel = derailment_quotient(distance, y, vertical_force, sample_rate, cutoff)
    p0_kn = static_axle_load / KN
    metrics = {
        "track_shift_force": Metric(
            tsf, "N", f"EN 14363 (sum Y)_2m: Y_left + Y_right, {cutoff:g} Hz low-pass, 2 m "
            "sliding mean "
            "every 0.5 m, max(|0.15 %|, |99.85 %|) percentile, maximum over axles (thesis Eq. 8)",
            limit=tsf_limit, per_point=dict(zip(axles, map(float, tsf_axle), strict=True))),
        "track_shift_force_limit": Metric(
            tsf_limit, "N", f"Prud'homme alpha (10 kN + P0/3), alpha = {alpha:g}, "
            f"P0 = {p0_kn:.4g} kN (thesis Eq. 6)"),
        "stability_rms": Metric(
            stab, "N", f"EN 14363 running stability, normal method: sum Y band-passed "
            f"{f0 - 2:.3g}-{f0 + 2:.3g} Hz (f0 = {f0:.3g} Hz"
            f"{' estimated' if hunting_frequency is None else ''}), rms over 100 m every 10 m, "
            "maximum over windows and axles (thesis Eq. 10)",
            limit=0.5 * tsf_limit, per_point=dict(zip(axles, map(float, stab_axle), strict=True))),
        "stability_rms_limit": Metric(0.5 * tsf_limit, "N",
                                      "half the Prud'homme limit (thesis Eq. 9)"),
        "derailment_quotient": Metric(
            yq, "1", "EN 14363 (Y/Q)_2m: Y (flange-contact sign) over Q, 20 Hz low-pass, 2 m "
            "sliding mean every 0.5 m, 99.85 % percentile, maximum over wheels (thesis Eq. 12)",
            limit=DERAILMENT_QUOTIENT_LIMIT,
            per_point=dict(zip(wheels, map(float, yq_wheel.ravel()), strict=True))),
        "derailment_quotient_limit": Metric(DERAILMENT_QUOTIENT_LIMIT, "1",
                                            "EN 14363 (Y/Q) limit for R >= 250 m (thesis Eq. 11)"),
    }
    if bogie_lateral_acceleration is not None:
        if bogie_mass is None:
            raise InputError("bogie_mass is needed for the simplified stability limits",
                             field="bogie_mass")
        acc_rms, acc_peak, per_bogie, f0_acc = stability_acceleration(
            distance, bogie_lateral_acceleration, sample_rate, hunting_frequency)
        rms_limit, peak_limit = simplified_stability_limits(bogie_mass)
        bogies = [f"bogie{i}" for i in range(per_bogie.size)]
        band = f"{f0_acc - 2:.3g}-{f0_acc + 2:.3g} Hz"
        metrics.update({
            "stability_acceleration_rms": Metric(
                acc_rms, "m/s^2", f"EN 14363 simplified method: bogie lateral acceleration "
                f"band-passed {band}, rms over 100 m every 10 m, maximum over windows and bogies",
                limit=rms_limit, per_point=dict(zip(bogies, map(float, per_bogie), strict=True))),
            "stability_acceleration_rms_limit": Metric(
                rms_limit, "m/s^2", "(12 - m+/5)/2, m+ bogie mass in t (REFERENCES 7 [U])"),
            "stability_acceleration_peak": Metric(
                acc_peak, "m/s^2", f"maximum |bogie lateral acceleration| band-passed {band}",
                limit=peak_limit),
            "stability_acceleration_peak_limit": Metric(
                peak_limit, "m/s^2", "12 - m+/5, m+ bogie mass in t (REFERENCES 7 [U])"),
        })
    return metrics


__all__ += ["RecordTooShort"]
