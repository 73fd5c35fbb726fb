"""Pieces shared by the post-processors: the metric record, skipped metrics, windows, spectra.

A metric that does not apply to a record (record too short for the standard's window, no car
body, no hunting peak where the stability band can be placed) is not an error of the run: the
post-processors raise :class:`NotApplicable` (or its subclass :class:`RecordTooShort`) from the
function that computes it, or return a :class:`Skipped` entry in place of the :class:`Metric`,
and the orchestrator records ``name -> reason`` in the result file. Called directly, the
functions still raise, so a library user gets the reason as an ``InputError``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bogie_cli.errors import InputError

__all__ = ["Metric", "Skipped", "NotApplicable", "RecordTooShort", "sliding_mean", "sliding_rms",
           "as_array", "welch_psd", "tail_percentile"]


@dataclass(frozen=True)
class Metric:
    """One scalar result of a post-processor.

    Parameters
    ----------
    value : float
        The metric, e.g. the maximum over measuring points or axles [``units``].
    units : str
        Unit of ``value`` and of the entries of ``per_point`` (``"1"`` for dimensionless) [-].
    method : str
        How it was computed, e.g. ``"EN 12299 N_MV, simplified method, 5 s blocks, 95th
        percentile"`` [-].
    limit : float or None
        Admissible value in the same unit, if the standard gives one [``units``].
    per_point : dict or None
        Value per measuring point, axle or wheel, keyed by its name [``units``].
    classification : str or None
        Verbal class where the standard defines one (EN 12299 comfort class) [-].
    """

    value: float
    units: str
    method: str
    limit: float | None = None
    per_point: dict[str, float] | None = None
    classification: str | None = None


@dataclass(frozen=True)
class Skipped:
    """A metric that was not computed, in place of its :class:`Metric`.

    Parameters
    ----------
    reason : str
        Why it does not apply to this record, e.g. ``"the record covers 50 m of track but the
        sliding window needs 100 m"`` [-].
    """

    reason: str


class NotApplicable(InputError, ValueError):
    """A metric that does not apply to the record (also a ``ValueError``); the run goes on."""


class RecordTooShort(NotApplicable):
    """A record shorter than the window a standard prescribes (also a ``ValueError``)."""


def as_array(x: object, name: str, ndim: int | None = None, last: int | None = None) -> np.ndarray:
    """Convert to a finite float array and check its shape; raise ``InputError`` otherwise.

    Parameters
    ----------
    x : array_like
        Input [any unit].
    name : str
        Argument name used in the error message [-].
    ndim : int or None
        Required number of dimensions [-].
    last : int or None
        Required length of the last axis [-].

    Returns
    -------
    numpy.ndarray
        The array as float [unit of ``x``].
    """
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a numeric array", field=name) from None
    if ndim is not None and arr.ndim != ndim:
        raise InputError(f"{name} must have {ndim} dimensions, got shape {arr.shape}", field=name)
    if last is not None and arr.shape[-1] != last:
        raise InputError(f"{name} must have length {last} along its last axis, got shape "
                         f"{arr.shape}", field=name)
    # A sum is finite only when every term is (and the sum of finite values does not
    # overflow); the element-wise check runs only then, with no temporary array otherwise.
    if not (arr.size == 0 or math.isfinite(float(np.sum(arr)))) \
            and not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains NaN or infinite values", field=name)
    return arr


def _check_distance(distance: np.ndarray, n: int) -> np.ndarray:
    s = as_array(distance, "distance", ndim=1)
    if s.shape[0] != n:
        raise InputError(f"distance has {s.shape[0]} samples but the signal has {n}",
                         field="distance")
    if n < 2 or np.any(np.diff(s) <= 0.0):
        raise InputError("distance must increase strictly from sample to sample (speed > 0)",
                         field="distance")
    return s


def sliding_mean(distance: np.ndarray, values: np.ndarray, window: float,
                 step: float) -> tuple[np.ndarray, np.ndarray]:
    """Mean of a signal over sliding windows of fixed length along the track.

    The windows are ``[c - window/2, c + window/2]`` with centres ``c`` every ``step`` from the
    first full window on. The mean is exact for the signal interpolated linearly between
    samples: the running integral (trapezoidal rule) is evaluated exactly at the window ends and
    differenced, so a window edge falling between samples is handled and the speed may vary
    along the record.

    Parameters
    ----------
    distance : array_like
        Distance along the track of each sample, strictly increasing, shape (n,) [m].
    values : array_like
        Signal, shape (n, ...) [any unit].
    window : float
        Window length [m].
    step : float
        Distance between window centres [m].

    Returns
    -------
    centres : numpy.ndarray
        Window centres, shape (n_windows,) [m].
    means : numpy.ndarray
        Window means, shape (n_windows, ...) [unit of ``values``].

    Raises
    ------
    RecordTooShort
        If the record covers less than one window.
    """
    v = as_array(values, "values")
    s = _check_distance(distance, v.shape[0])
    span = s[-1] - s[0]
    if span < window:
        raise RecordTooShort(
            f"the record covers {span:.3g} m of track but the sliding window needs {window:g} m",
            field="distance")
    n_windows = int(np.floor((span - window) / step + 1e-9)) + 1
    centres = s[0] + 0.5 * window + step * np.arange(n_windows)
    flat = v.reshape(v.shape[0], -1)
    increments = 0.5 * (flat[1:] + flat[:-1]) * np.diff(s)[:, None]
    integral = np.vstack([np.zeros((1, flat.shape[1])), np.cumsum(increments, axis=0)])
    upper = _running_integral_at(s, flat, integral, centres + 0.5 * window)
    lower = _running_integral_at(s, flat, integral, centres - 0.5 * window)
    return centres, ((upper - lower) / window).reshape((n_windows,) + v.shape[1:])


def _running_integral_at(s: np.ndarray, v: np.ndarray, integral: np.ndarray,
                         points: np.ndarray) -> np.ndarray:
    """Integral from s[0] to each point of the piecewise-linear interpolant of v (exact)."""
    i = np.clip(np.searchsorted(s, points, side="right") - 1, 0, s.size - 2)
    h = s[i + 1] - s[i]
    u = np.clip(points - s[i], 0.0, h)[:, None]
    slope = (v[i + 1] - v[i]) / h[:, None]
    return integral[i] + v[i] * u + 0.5 * slope * u**2


def sliding_rms(distance: np.ndarray, values: np.ndarray, window: float,
                step: float) -> tuple[np.ndarray, np.ndarray]:
    """Root mean square over sliding windows along the track (see :func:`sliding_mean`).

    Parameters
    ----------
    distance : array_like
        Distance of each sample, strictly increasing, shape (n,) [m].
    values : array_like
        Signal, shape (n, ...) [any unit].
    window : float
        Window length [m].
    step : float
        Distance between window centres [m].

    Returns
    -------
    centres : numpy.ndarray
        Window centres [m].
    rms : numpy.ndarray
        Window RMS values, shape (n_windows, ...) [unit of ``values``].
    """
    v = as_array(values, "values")
    centres, mean_square = sliding_mean(distance, v**2, window, step)
    return centres, np.sqrt(np.maximum(mean_square, 0.0))


def tail_percentile(values: np.ndarray, percentile: float, two_sided: bool) -> np.ndarray:
    """Upper percentile along axis 0, or the larger magnitude of both tails (EN 14363 F1/F2).

    Parameters
    ----------
    values : array_like
        Samples along axis 0 [any unit].
    percentile : float
        Upper percentile F2, e.g. 99.85; the lower one is ``100 - percentile`` [%].
    two_sided : bool
        ``max(|F1|, |F2|)`` instead of F2 alone [-].

    Returns
    -------
    numpy.ndarray
        Shape ``values.shape[1:]`` [unit of ``values``].
    """
    if not two_sided:
        return np.percentile(values, percentile, axis=0)
    # Both tails from one partition of the samples (bitwise the two separate calls' values).
    lower, upper = np.percentile(values, [100.0 - percentile, percentile], axis=0)
    return np.maximum(np.abs(upper), np.abs(lower))


def welch_psd(x: np.ndarray, sample_rate: float, segment: int) -> tuple[np.ndarray, np.ndarray]:
    """One-sided power spectral density by Welch's method, along axis 0.

    Periodic Hann windows of ``segment`` samples overlapping by half, each segment's mean
    removed, ``|FFT|^2 / (fs sum(w^2))`` averaged over segments and doubled except at DC and
    Nyquist: ``scipy.signal.welch``'s defaults (``window="hann"``, ``detrend="constant"``,
    ``scaling="density"``), written with numpy because importing ``scipy.signal`` pulls in
    ``scipy.stats`` (start-up time of every command).

    Parameters
    ----------
    x : array_like
        Signal, time along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    segment : int
        Samples per segment, at most the record length [-].

    Returns
    -------
    frequency : numpy.ndarray
        Frequencies, shape (segment // 2 + 1,) [Hz].
    psd : numpy.ndarray
        PSD, shape (segment // 2 + 1, ...) [unit^2/Hz].
    """
    arr = np.asarray(x, dtype=float)
    n = arr.shape[0]
    seg = int(segment)
    if not 1 <= seg <= n:
        raise InputError(f"Welch segment of {seg} samples does not fit the record of {n}",
                         field="segment")
    step = seg - seg // 2
    starts = np.arange(0, n - seg + 1, step)
    window = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(seg) / seg)
    # Every segment in one FFT call (one call per segment was most of the hunting-frequency
    # estimate's cost); the segments' powers are then added in segment order as before, so the
    # PSD is bitwise the one of the loop.
    flat = arr.reshape(n, -1)
    windows = np.lib.stride_tricks.sliding_window_view(flat, seg, axis=0)
    pieces = np.moveaxis(windows[::step][:starts.size], 2, 1)  # a view: (segment, time, channel)
    pieces = (pieces - pieces.mean(axis=1, keepdims=True)) * window[None, :, None]
    power = np.abs(np.fft.rfft(pieces, axis=1)) ** 2
    total = power[0].copy()
    for later in power[1:]:
        total += later
    total = total.reshape((total.shape[0],) + arr.shape[1:])
    psd = total / (starts.size * sample_rate * np.sum(window**2))
    if seg % 2 == 0:
        psd[1:-1] *= 2.0
    else:
        psd[1:] *= 2.0
    return np.fft.rfftfreq(seg, d=1.0 / sample_rate), psd
