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
* derailment quotient (thesis Eq. 11-12): Y and Q per wheel each low-passed at 20 Hz, then
  their ratio with Y taken positive when the rail pushes the wheel towards the track centre
  (flange contact: -Y on the left wheel, +Y on the right wheel), 2 m sliding mean every 0.5 m,
  99.85 % percentile, maximum over wheels; limit 0.8. (EN 14363 lists Y and Q as the filtered
  quantities, GENSYS table of REFERENCES 7; filtering the ratio instead lets a Q dip at high
  frequency through the division before the filter sees it.)
* car body accelerations (REFERENCES 7, GENSYS table: y*, z* band-pass 0.4-10 Hz, F1 = 0.15 %,
  F2 = 99.85 % and rms; y*_qst low-pass >= 20 Hz, F0 = 50 %): lateral and vertical floor
  accelerations band-passed 0.4-10 Hz, max(|F1|, |F2|) and rms over the record per floor point,
  maximum over points; quasi-static lateral acceleration: lateral floor acceleration low-passed
  at 20 Hz, median per point, the largest magnitude over points. No limits: REFERENCES gives
  none for these.

Every "Hz" above is the -3 dB point of the filter *as applied*: the filters are zero-phase
Butterworth filters (bilinear, applied forward and backward, so the applied amplitude is the
squared Butterworth magnitude) whose corners are placed so that the squared magnitude is -3 dB
at the stated frequency; see :func:`bogie_cli.post.filters.butterworth_sos`.

A metric that cannot be computed on a record raises :class:`NotApplicable` from its function;
:func:`safety_metrics` then returns a :class:`Skipped` entry with the reason in its place, so
one missing metric never stops the others.
"""

from __future__ import annotations

import math

import numpy as np

from bogie_cli.errors import InputError
from bogie_cli.post.common import (
    Metric,
    NotApplicable,
    RecordTooShort,
    Skipped,
    as_array,
    sliding_mean,
    sliding_rms,
    tail_percentile,
    welch_psd,
)
from bogie_cli.post.filters import bandpass, describe_bandpass, describe_lowpass, lowpass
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
    "carbody_acceleration_metrics",
    "safety_metrics",
    "DERAILMENT_QUOTIENT_LIMIT",
    "CARBODY_METRICS",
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
CARBODY_BAND = (0.4, 10.0)  # EN 14363 car body acceleration band-pass (REFERENCES 7) [Hz]
QUASI_STATIC_PERCENTILE = 50.0  # EN 14363 F0 of the quasi-static quantities [%]
#: Names of the car body acceleration metrics (:func:`carbody_acceleration_metrics`).
CARBODY_METRICS = ("carbody_lateral_acceleration_max", "carbody_lateral_acceleration_rms",
                   "carbody_vertical_acceleration_max", "carbody_vertical_acceleration_rms",
                   "quasi_static_lateral_acceleration")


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
    return tail_percentile(values, PERCENTILE, two_sided)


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

    Y and Q are each low-passed (:func:`~bogie_cli.post.filters.lowpass`, Butterworth order 4,
    zero phase, -3 dB at ``cutoff`` as applied) before the ratio is formed and averaged over
    2 m.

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
    # EN 14363 filters Y and Q, not their ratio (see the module docstring).
    y_filtered = lowpass(y, sample_rate, cutoff)
    q_filtered = lowpass(q, sample_rate, cutoff)
    ratio = outward * y_filtered / np.maximum(q_filtered, minimum_vertical_force)
    _, mean = sliding_mean(distance, ratio, SHORT_WINDOW, SHORT_STEP)
    per_wheel = _tail_percentile(mean, two_sided=False)
    return float(np.max(per_wheel)), per_wheel


def estimate_hunting_frequency(x: np.ndarray, sample_rate: float,
                               band: tuple[float, float] = HUNTING_SEARCH_BAND) -> float:
    """Frequency of the largest spectral peak in a band (hunting frequency estimate).

    Welch PSD with Hann windows of 4 s (0.25 Hz resolution; shorter if the record is, at least
    2 s), summed over channels; the largest bin inside the band, refined by parabolic
    interpolation of the log-PSD only where that bin is a local maximum (the vertex then lies
    within half a bin), and the result kept inside the band. A largest bin at a band edge that
    is not a local maximum (the spectrum still rising outside the band) is returned as that
    edge: a parabola through it would extrapolate, up to negative frequencies.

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
    if not 0.0 < band[0] < band[1]:
        raise InputError(f"hunting search band must satisfy 0 < low < high, got {band}",
                         field="band")
    if flat.shape[0] < 2.0 * sample_rate:
        # Below 2 s the spectral resolution (0.5 Hz) is too coarse to place a 4 Hz wide band.
        raise RecordTooShort(f"the record ({arr.shape[0] / sample_rate:.3g} s) is too short to "
                             "estimate the hunting frequency; give hunting_frequency instead",
                             field="hunting_frequency")
    n_seg = min(flat.shape[0], int(round(4.0 * sample_rate)))
    f, p = welch_psd(flat, sample_rate, n_seg)
    p = p.sum(axis=1)
    inside = np.flatnonzero((f >= band[0]) & (f <= band[1]))
    if inside.size == 0:
        raise NotApplicable("the hunting search band lies above the Nyquist frequency; give "
                            "post.safety.hunting_frequency", field="sample_rate")
    k = int(inside[np.argmax(p[inside])])
    refined = float(f[k])
    if 0 < k < f.size - 1 and np.all(p[k - 1:k + 2] > 0.0) and p[k] >= max(p[k - 1], p[k + 1]):
        lm, l0, lp = np.log(p[k - 1:k + 2])
        denom = lm - 2.0 * l0 + lp
        # A local maximum of the log-PSD: the vertex is within half a bin of f[k].
        shift = 0.5 * (lm - lp) / denom if denom < 0.0 else 0.0
        refined = float(f[k] + shift * (f[1] - f[0]))
    return float(min(max(refined, band[0]), band[1]))


def _stability_band(hunting_frequency: float) -> tuple[float, float]:
    low = hunting_frequency - STABILITY_HALF_BAND
    if not (math.isfinite(hunting_frequency) and low > 0.0):
        raise NotApplicable(f"hunting frequency must exceed {STABILITY_HALF_BAND:g} Hz for the "
                            f"f0 +- 2 Hz band-pass, got {hunting_frequency:g} Hz",
                            field="hunting_frequency")
    return low, hunting_frequency + STABILITY_HALF_BAND


def _check_stability_length(distance: np.ndarray) -> None:
    # Before the spectrum: a record shorter than one window has no stability value at all,
    # whatever its spectrum shows.
    s = as_array(distance, "distance", ndim=1)
    span = float(s[-1] - s[0]) if s.size else 0.0
    if span < STABILITY_WINDOW:
        raise RecordTooShort(f"the record covers {span:.3g} m of track but the stability "
                             f"sliding window needs {STABILITY_WINDOW:g} m", field="distance")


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
    _check_stability_length(distance)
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
    _check_stability_length(distance)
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


def carbody_acceleration_metrics(carbody_acceleration: np.ndarray, sample_rate: float,
                                 points: list[str] | None = None,
                                 cutoff: float = LOWPASS_CUTOFF) -> dict[str, Metric]:
    """EN 14363 car body accelerations: y* and z* (0.4-10 Hz) and the quasi-static y*_qst.

    Processing after the GENSYS table of REFERENCES 7: lateral and vertical floor accelerations
    band-passed 0.4-10 Hz (:func:`~bogie_cli.post.filters.bandpass`, prototype order 2, zero
    phase, -3 dB at both edges as applied); per point the larger magnitude of the F1 = 0.15 %
    and F2 = 99.85 % percentiles (``..._max``) and the rms (``..._rms``) over the record,
    maximum over points. The quasi-static lateral acceleration is the F0 = 50 % percentile
    (median) of the lateral acceleration low-passed at ``cutoff`` (the table's ">= 20 Hz"),
    the largest magnitude over points (sign kept). EN 14363 evaluates these per track section;
    here the record after the settle distance is one section. REFERENCES gives no limits.

    Parameters
    ----------
    carbody_acceleration : array_like
        Floor accelerations, shape (n, n_points, 3) with axes longitudinal, lateral, vertical,
        static 1 g removed [m/s^2].
    sample_rate : float
        Sample rate, at least 22 Hz for the 10 Hz band edge [Hz].
    points : list of str or None
        Names of the floor points [-].
    cutoff : float
        Low-pass of the quasi-static value [Hz].

    Returns
    -------
    dict of str to Metric
        ``carbody_lateral_acceleration_max``, ``carbody_lateral_acceleration_rms``,
        ``carbody_vertical_acceleration_max``, ``carbody_vertical_acceleration_rms``,
        ``quasi_static_lateral_acceleration`` [m/s^2].
    """
    acc = as_array(carbody_acceleration, "carbody_acceleration", ndim=3, last=3)
    names = list(points) if points is not None else [f"point{i}" for i in range(acc.shape[1])]
    if len(names) != acc.shape[1]:
        raise InputError(f"{len(names)} point names for {acc.shape[1]} floor points",
                         field="points")
    low, high = CARBODY_BAND
    band_text = describe_bandpass(low, high)
    metrics: dict[str, Metric] = {}
    # Lateral and vertical through one zero-phase filter call (one padded record, one FFT
    # each way): the same values as a call per direction, bitwise.
    both = bandpass(acc[:, :, 1:3], sample_rate, low, high)
    for axis, direction in ((1, "lateral"), (2, "vertical")):
        filtered = both[:, :, axis - 1]
        peak = tail_percentile(filtered, PERCENTILE, two_sided=True)
        rms = np.sqrt(np.mean(filtered**2, axis=0))
        metrics[f"carbody_{direction}_acceleration_max"] = Metric(
            float(np.max(peak)), "m/s^2",
            f"EN 14363 car body {direction} acceleration: {band_text}, max(|0.15 %|, "
            "|99.85 %|) percentile over the record, maximum over the floor points",
            per_point=dict(zip(names, map(float, peak), strict=True)))
        metrics[f"carbody_{direction}_acceleration_rms"] = Metric(
            float(np.max(rms)), "m/s^2",
            f"EN 14363 car body {direction} acceleration: {band_text}, rms over the record, "
            "maximum over the floor points",
            per_point=dict(zip(names, map(float, rms), strict=True)))
    median = np.percentile(lowpass(acc[:, :, 1], sample_rate, cutoff), QUASI_STATIC_PERCENTILE,
                           axis=0)
    metrics["quasi_static_lateral_acceleration"] = Metric(
        float(median[np.argmax(np.abs(median))]), "m/s^2",
        f"EN 14363 quasi-static car body lateral acceleration: {describe_lowpass(cutoff)}, "
        "50 % percentile (median) over the record, the largest magnitude over the floor points",
        per_point=dict(zip(names, map(float, median), strict=True)))
    return metrics


def _bogie_points(acc: np.ndarray, points: list[str] | None) -> tuple[np.ndarray, list[str], str]:
    """The simplified method's channels: points above the wheelsets when the model has them."""
    names = list(points) if points is not None else [f"bogie{i}" for i in range(acc.shape[1])]
    if len(names) != acc.shape[1]:
        raise InputError(f"{len(names)} bogie point names for {acc.shape[1]} acceleration "
                         "columns", field="bogie_points")
    above = [i for i, name in enumerate(names) if "above_wheelset" in name]
    if above:
        return acc[:, above], [names[i] for i in above], "on the frame above the wheelsets"
    # UIC 518 / EN 14363 place the accelerometers on the frame above the wheelsets (the
    # wording could not be checked in a public source, REFERENCES 7 [U]); at the centre the
    # frame's yaw is not seen, so the value is lower on a yawing frame.
    return acc, names, ("at the frame centres (the model has no accelerometer above the "
                        "wheelsets, where EN 14363 is recalled to measure, REFERENCES 7 [U])")


def _estimated(f0: float, given: float | None) -> str:
    if given is not None:
        return ""
    if f0 in HUNTING_SEARCH_BAND:
        return (f" estimated, at the edge of the {HUNTING_SEARCH_BAND[0]:g}-"
                f"{HUNTING_SEARCH_BAND[1]:g} Hz search band: no hunting peak inside it")
    return " estimated"


def _attempt(compute, *args, **kwargs):
    # Any input the one metric cannot use (too short, no band, too low a sample rate for its
    # filter) skips that metric only.
    try:
        return compute(*args, **kwargs)
    except InputError as error:
        return Skipped(error.message)


def safety_metrics(distance: np.ndarray, lateral_force: np.ndarray, vertical_force: np.ndarray,
                   static_axle_load: float, sample_rate: float,
                   hunting_frequency: float | None = None,
                   bogie_lateral_acceleration: np.ndarray | None = None,
                   bogie_mass: float | None = None, alpha: float = 1.0,
                   cutoff: float = LOWPASS_CUTOFF,
                   bogie_points: list[str] | None = None,
                   carbody_acceleration: np.ndarray | None = None,
                   carbody_points: list[str] | None = None) -> dict[str, Metric | Skipped]:
    """All EN 14363 safety metrics of the thesis (Eq. 6-12) and the car body accelerations.

    Each metric that does not apply to the record (shorter than its window, no band for the
    stability filter) is a :class:`~bogie_cli.post.common.Skipped` entry with the reason in
    place of its :class:`~bogie_cli.post.common.Metric`; its limit is still given.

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
        Bogie-frame lateral acceleration (n,) or (n, n_points) for the simplified method
        [m/s^2].
    bogie_mass : float or None
        Bogie mass for the simplified-method limits; required with the acceleration [kg].
    alpha : float
        Prud'homme factor K1: 1 passenger, 0.85 freight ([U]) [1].
    cutoff : float
        Applied -3 dB point of the low-pass of the track shift force, Y, Q and quasi-static
        signals (20 Hz in EN 14363) [Hz].
    bogie_points : list of str or None
        Names of the bogie acceleration columns; columns whose name contains
        ``"above_wheelset"`` are the simplified method's channels when present, otherwise all
        columns (frame centres) are used and the method says so [-].
    carbody_acceleration : array_like or None
        Floor accelerations (n, n_points, 3) for :func:`carbody_acceleration_metrics` [m/s^2].
    carbody_points : list of str or None
        Names of the floor points [-].

    Returns
    -------
    dict of str to Metric or Skipped
        ``track_shift_force`` [N], ``track_shift_force_limit`` [N], ``stability_rms`` [N],
        ``stability_rms_limit`` [N], ``derailment_quotient`` [1],
        ``derailment_quotient_limit`` [1]; with the bogie acceleration
        ``stability_acceleration_rms``, ``stability_acceleration_rms_limit``,
        ``stability_acceleration_peak``, ``stability_acceleration_peak_limit`` [m/s^2]; with
        the car body acceleration those of :func:`carbody_acceleration_metrics` [m/s^2].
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
    p0_kn = static_axle_load / KN
    lowpass_text = describe_lowpass(cutoff)
    metrics: dict[str, Metric | Skipped] = {}

    tsf = _attempt(track_shift_force, distance, y, sample_rate, cutoff)
    metrics["track_shift_force"] = tsf if isinstance(tsf, Skipped) else Metric(
        tsf[0], "N", f"EN 14363 (sum Y)_2m: Y_left + Y_right, {lowpass_text}, 2 m sliding mean "
        "every 0.5 m, max(|0.15 %|, |99.85 %|) percentile, maximum over axles (thesis Eq. 8)",
        limit=tsf_limit, per_point=dict(zip(axles, map(float, tsf[1]), strict=True)))
    metrics["track_shift_force_limit"] = Metric(
        tsf_limit, "N", f"Prud'homme alpha (10 kN + P0/3), alpha = {alpha:g}, "
        f"P0 = {p0_kn:.4g} kN (thesis Eq. 6)")
    stab = _attempt(stability_rms, distance, y, sample_rate, hunting_frequency)
    if isinstance(stab, Skipped):
        metrics["stability_rms"] = stab
    else:
        f0 = stab[2]
        metrics["stability_rms"] = Metric(
            stab[0], "N", f"EN 14363 running stability, normal method: sum Y, "
            f"{describe_bandpass(f0 - 2, f0 + 2)} (f0 = {f0:.3g} Hz"
            f"{_estimated(f0, hunting_frequency)}), rms over 100 m every 10 m, "
            "maximum over windows and axles (thesis Eq. 10)",
            limit=0.5 * tsf_limit, per_point=dict(zip(axles, map(float, stab[1]), strict=True)))
    metrics["stability_rms_limit"] = Metric(0.5 * tsf_limit, "N",
                                            "half the Prud'homme limit (thesis Eq. 9)")
    yq = _attempt(derailment_quotient, distance, y, vertical_force, sample_rate, cutoff)
    metrics["derailment_quotient"] = yq if isinstance(yq, Skipped) else Metric(
        yq[0], "1", f"EN 14363 (Y/Q)_2m: Y (flange-contact sign) and Q each {lowpass_text}, "
        "their ratio, 2 m sliding mean every 0.5 m, 99.85 % percentile, maximum over wheels "
        "(thesis Eq. 12)",
        limit=DERAILMENT_QUOTIENT_LIMIT,
        per_point=dict(zip(wheels, map(float, yq[1].ravel()), strict=True)))
    metrics["derailment_quotient_limit"] = Metric(
        DERAILMENT_QUOTIENT_LIMIT, "1", "EN 14363 (Y/Q) limit for R >= 250 m (thesis Eq. 11)")

    if bogie_lateral_acceleration is not None:
        if bogie_mass is None:
            raise InputError("bogie_mass is needed for the simplified stability limits",
                             field="bogie_mass")
        acc = as_array(bogie_lateral_acceleration, "bogie_lateral_acceleration")
        acc = acc[:, None] if acc.ndim == 1 else acc
        channels, names, where = _bogie_points(acc, bogie_points)
        rms_limit, peak_limit = simplified_stability_limits(bogie_mass)
        result = _attempt(stability_acceleration, distance, channels, sample_rate,
                          hunting_frequency)
        if isinstance(result, Skipped):
            metrics["stability_acceleration_rms"] = result
            metrics["stability_acceleration_peak"] = result
        else:
            acc_rms, acc_peak, per_point, f0_acc = result
            band = (f"{describe_bandpass(f0_acc - 2, f0_acc + 2)} (f0 = {f0_acc:.3g} Hz"
                    f"{_estimated(f0_acc, hunting_frequency)})")
            metrics["stability_acceleration_rms"] = Metric(
                acc_rms, "m/s^2", f"EN 14363 simplified method: bogie frame lateral acceleration "
                f"{where}, {band}, rms over 100 m every 10 m, maximum over windows and points",
                limit=rms_limit, per_point=dict(zip(names, map(float, per_point), strict=True)))
            metrics["stability_acceleration_peak"] = Metric(
                acc_peak, "m/s^2", f"maximum |bogie frame lateral acceleration| {where}, {band}",
                limit=peak_limit)
        metrics["stability_acceleration_rms_limit"] = Metric(
            rms_limit, "m/s^2", "(12 - m+/5)/2, m+ bogie mass in t (REFERENCES 7 [U])")
        metrics["stability_acceleration_peak_limit"] = Metric(
            peak_limit, "m/s^2", "12 - m+/5, m+ bogie mass in t (REFERENCES 7 [U])")

    if carbody_acceleration is not None:
        carbody = _attempt(carbody_acceleration_metrics, carbody_acceleration, sample_rate,
                           carbody_points, cutoff)
        if isinstance(carbody, Skipped):
            for name in CARBODY_METRICS:
                metrics[name] = carbody
        else:
            metrics.update(carbody)
    return metrics


__all__ += ["RecordTooShort", "NotApplicable", "Skipped"]
