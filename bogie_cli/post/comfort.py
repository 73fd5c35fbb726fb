"""Ride comfort from carbody floor accelerations (thesis section 3.1, Eq. 2-4, Table 2).

All functions take accelerations sampled uniformly in time along axis 0 [m/s^2]. Directions of
``floor_acceleration`` follow the track frame of docs/CONVENTIONS.md: axis 2 index 0
longitudinal (x), 1 lateral (y), 2 vertical (z).

Frequency weighting is done with :func:`bogie_cli.post.filters.apply_weighting` (FFT
convolution with the exact analog weighting) unless ``filter_method="iir"`` is passed.
"""

from __future__ import annotations

import math

import numpy as np

from bogie_cli.errors import InputError
from bogie_cli.post.common import Metric, RecordTooShort, as_array, welch_psd
from bogie_cli.post.filters import apply_weighting, sharing_spectra, sperling_magnitude

__all__ = [
    "rms",
    "weighted_rms",
    "sperling_wz",
    "sperling_wz_spectral",
    "iso2631_weighted_rms",
    "nmv_simplified",
    "comfort_class",
    "comfort_metrics",
    "NMV_BLOCK_DURATION",
]

NMV_BLOCK_DURATION = 5.0  # EN 12299 simplified method: rms over consecutive 5 s blocks [s]
_SPERLING_CONSTANT = 4.42  # thesis Eq. 3; equals (100 sqrt(2))^0.3 = 4.417 to 3 digits [1]


def rms(acceleration: np.ndarray) -> np.ndarray:
    """Unweighted RMS over the record, thesis Eq. 2.

    Parameters
    ----------
    acceleration : array_like
        Acceleration, time along axis 0 [m/s^2].

    Returns
    -------
    numpy.ndarray
        RMS per channel (axis 0 removed) [m/s^2].
    """
    a = as_array(acceleration, "acceleration")
    return np.sqrt(np.mean(a**2, axis=0))


def weighted_rms(acceleration: np.ndarray, sample_rate: float, weighting: str,
                 filter_method: str = "fft") -> np.ndarray:
    """RMS over the record of the frequency-weighted acceleration.

    Parameters
    ----------
    acceleration : array_like
        Acceleration, time along axis 0 [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    weighting : str
        Weighting name, e.g. ``"Wd"`` (see :mod:`bogie_cli.post.filters`) [-].
    filter_method : {"fft", "iir"}
        Realisation of the weighting filter [-].

    Returns
    -------
    numpy.ndarray
        Weighted RMS per channel [m/s^2].
    """
    weighted = apply_weighting(acceleration, sample_rate, weighting, method=filter_method)
    return np.sqrt(np.mean(weighted**2, axis=0))


def _direction_weighting(direction: str) -> str:
    if direction == "lateral":
        return "By"
    if direction == "vertical":
        return "Bz"
    raise InputError(f"Sperling direction must be 'lateral' or 'vertical', got '{direction}'",
                     field="direction")


def sperling_wz(acceleration: np.ndarray, sample_rate: float, direction: str,
                filter_method: str = "fft") -> np.ndarray:
    """Sperling ride index Wz = 4.42 a_w,rms^0.3, thesis Eq. 3.

    ``a_w`` is the acceleration weighted with By (lateral) or Bz (vertical), REFERENCES 5.3,
    in m/s^2; the constant 4.42 = (100 sqrt 2)^0.3 turns the rms into Sperling's peak amplitude
    in cm/s^2, so Eq. 3 equals the spectral form of :func:`sperling_wz_spectral`.

    Parameters
    ----------
    acceleration : array_like
        Floor acceleration in one direction, time along axis 0 [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    direction : {"lateral", "vertical"}
        Direction of the acceleration [-].
    filter_method : {"fft", "iir"}
        Realisation of the weighting filter [-].

    Returns
    -------
    numpy.ndarray
        Wz per channel [1].
    """
    a_w = weighted_rms(acceleration, sample_rate, _direction_weighting(direction), filter_method)
    return _SPERLING_CONSTANT * a_w**0.3


def sperling_wz_spectral(acceleration: np.ndarray, sample_rate: float, direction: str,
                         block_duration: float = NMV_BLOCK_DURATION) -> np.ndarray:
    """Sperling Wz from the spectrum, Wz = [2 int (100 B)^2 P_aa df]^0.15 (REFERENCES 5.3).

    ``P_aa`` is the one-sided PSD of the acceleration [(m/s^2)^2/Hz], estimated by Welch's
    method with Hann windows of ``block_duration`` and 50 % overlap (mean removed per window).

    Parameters
    ----------
    acceleration : array_like
        Acceleration in one direction, time along axis 0 [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    direction : {"lateral", "vertical"}
        Direction [-].
    block_duration : float
        Welch window length [s].

    Returns
    -------
    numpy.ndarray
        Wz per channel [1].

    Raises
    ------
    RecordTooShort
        If the record is shorter than one window.
    """
    a = as_array(acceleration, "acceleration")
    _direction_weighting(direction)
    n_seg = int(round(block_duration * sample_rate))
    if a.shape[0] < n_seg:
        raise RecordTooShort(f"the record lasts {a.shape[0] / sample_rate:.3g} s but the spectral "
                             f"Sperling index needs at least one {block_duration:g} s window",
                             field="acceleration")
    f, p = welch_psd(a, sample_rate, n_seg)
    b = sperling_magnitude(f, direction).reshape((-1,) + (1,) * (a.ndim - 1))
    df = f[1] - f[0]
    return (2.0 * np.sum((100.0 * b) ** 2 * p, axis=0) * df) ** 0.15


def iso2631_weighted_rms(acceleration: np.ndarray, sample_rate: float, direction: str,
                         filter_method: str = "fft") -> np.ndarray:
    """ISO 2631-1 basic method: weighted RMS over the record, Wd horizontal, Wk vertical.

    Parameters
    ----------
    acceleration : array_like
        Acceleration in one direction, time along axis 0 [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    direction : {"longitudinal", "lateral", "vertical"}
        Direction [-].
    filter_method : {"fft", "iir"}
        Realisation of the weighting filter [-].

    Returns
    -------
    numpy.ndarray
        Weighted RMS per channel [m/s^2].
    """
    if direction in ("longitudinal", "lateral"):
        name = "Wd"
    elif direction == "vertical":
        name = "Wk"
    else:
        raise InputError("ISO 2631 direction must be 'longitudinal', 'lateral' or 'vertical', "
                         f"got '{direction}'", field="direction")
    return weighted_rms(acceleration, sample_rate, name, filter_method)


def _block_p95(weighted: np.ndarray, sample_rate: float, block_duration: float,
               percentile: float = 95.0) -> np.ndarray:
    n_block = int(round(block_duration * sample_rate))
    n_blocks = weighted.shape[0] // n_block
    if n_blocks < 1:
        raise RecordTooShort(
            f"the record lasts {weighted.shape[0] / sample_rate:.3g} s but EN 12299 N_MV needs at "
            f"least one {block_duration:g} s block", field="floor_acceleration")
    blocks = weighted[: n_blocks * n_block].reshape((n_blocks, n_block) + weighted.shape[1:])
    block_rms = np.sqrt(np.mean(blocks**2, axis=1))
    return np.percentile(block_rms, percentile, axis=0)


def nmv_simplified(floor_acceleration: np.ndarray, sample_rate: float,
                   block_duration: float = NMV_BLOCK_DURATION,
                   filter_method: str = "fft", percentile: float = 95.0) -> np.ndarray:
    """EN 12299 mean comfort, simplified method, thesis Eq. 4.

    N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2) with Wd (thesis Wad) on x and y and Wb
    (thesis Wab) on z. Each a_P95 is the 95th percentile (linear interpolation between order
    statistics, ``numpy.percentile``) of the rms values of consecutive, non-overlapping
    ``block_duration`` blocks of the weighted signal; a trailing partial block is dropped.
    The standard's 5-minute evaluation periods (REFERENCES 5.2, [U]) are not imposed: the whole
    record is one period.

    Parameters
    ----------
    floor_acceleration : array_like
        Shape (n_samples, n_points, 3), axis 2 = x, y, z [m/s^2].
    sample_rate : float
        Sample rate [Hz].
    block_duration : float
        Length of the rms blocks [s].
    filter_method : {"fft", "iir"}
        Realisation of the weighting filters [-].
    percentile : float
        Percentile of the block rms values (95 in EN 12299) [%].

    Returns
    -------
    numpy.ndarray
        N_MV per point, shape (n_points,) [1].

    Raises
    ------
    RecordTooShort
        If the record is shorter than one block (no fallback: a 95th percentile of nothing is
        not a comfort index).
    """
    a = as_array(floor_acceleration, "floor_acceleration", ndim=3, last=3)
    n_block = int(round(block_duration * sample_rate))
    if a.shape[0] < n_block:
        _block_p95(a[:, :, 0], sample_rate, block_duration)  # raises RecordTooShort
    p95_x = _block_p95(apply_weighting(a[:, :, 0], sample_rate, "Wd", filter_method),
                       sample_rate, block_duration, percentile)
    p95_y = _block_p95(apply_weighting(a[:, :, 1], sample_rate, "Wd", filter_method),
                       sample_rate, block_duration, percentile)
    p95_z = _block_p95(apply_weighting(a[:, :, 2], sample_rate, "Wb", filter_method),
                       sample_rate, block_duration, percentile)
    return 6.0 * np.sqrt(p95_x**2 + p95_y**2 + p95_z**2)


def comfort_class(nmv: float) -> str:
    """Comfort class of thesis Table 2 (EN 12299).

    Parameters
    ----------
    nmv : float
        Mean comfort index N_MV [1].

    Returns
    -------
    str
        ``"very comfortable"`` (< 1), ``"comfortable"`` (< 2), ``"medium"`` (< 4),
        ``"uncomfortable"`` (< 5) or ``"very uncomfortable"``.
    """
    if not math.isfinite(nmv) or nmv < 0.0:
        raise InputError(f"N_MV must be a finite non-negative number, got {nmv}", field="nmv")
    for bound, label in ((1.0, "very comfortable"), (2.0, "comfortable"), (4.0, "medium"),
                         (5.0, "uncomfortable")):
        if nmv < bound:
            return label
    return "very uncomfortable"


def _metric(values: np.ndarray, names: list[str], units: str, method: str,
            classification: str | None = None) -> Metric:
    per_point = {name: float(v) for name, v in zip(names, values, strict=True)}
    return Metric(float(np.max(values)), units, method + "; maximum over the floor points",
                  per_point=per_point, classification=classification)


def comfort_metrics(floor_acceleration: np.ndarray, sample_rate: float,
                    point_names: list[str] | None = None,
                    filter_method: str = "fft",
                    block_duration: float = NMV_BLOCK_DURATION,
                    percentile: float = 95.0) -> dict[str, Metric]:
    """All comfort metrics of the thesis for a set of carbody floor points.

    Parameters
    ----------
    floor_acceleration : array_like
        Shape (n_samples, n_points, 3); axis 2 = longitudinal, lateral, vertical [m/s^2].
    sample_rate : float
        Sample rate; at least 160 Hz for the ISO 2631 / EN 12299 weightings [Hz].
    point_names : list of str or None
        One name per point; default ``point0``, ``point1``, ... [-].
    filter_method : {"fft", "iir"}
        Realisation of the weighting filters [-].
    block_duration : float
        Length of the EN 12299 N_MV rms blocks (5 s in the standard) [s].
    percentile : float
        Percentile of the block rms values for N_MV (95 in the standard) [%].

    Returns
    -------
    dict of str to Metric
        ``rms_lateral``, ``rms_vertical`` (thesis Eq. 2) [m/s^2]; ``wz_lateral``,
        ``wz_vertical`` (thesis Eq. 3) [1]; ``iso2631_lateral`` (Wd), ``iso2631_vertical``
        (Wk) [m/s^2]; ``nmv`` (thesis Eq. 4, with the Table 2 class of the worst point) [1].
        Each value is the maximum over the points; ``per_point`` holds every point.

    Raises
    ------
    InputError
        Wrong shape, non-finite values, too low a sample rate, or mismatched names.
    RecordTooShort
        Record shorter than one 5 s N_MV block.
    """
    a = as_array(floor_acceleration, "floor_acceleration", ndim=3, last=3)
    n_points = a.shape[1]
    names = [f"point{i}" for i in range(n_points)] if point_names is None else list(point_names)
    if len(names) != n_points:
        raise InputError(f"{len(names)} point names given for {n_points} floor points",
                         field="point_names")
    # Each direction is weighted three times (N_MV, Sperling, ISO 2631): one spectrum each.
    with sharing_spectra():
        return _comfort_values(a, names, sample_rate, filter_method, block_duration, percentile)


def _comfort_values(a: np.ndarray, names: list[str], sample_rate: float, filter_method: str,
                    block_duration: float, percentile: float) -> dict[str, Metric]:
    lat, vert = a[:, :, 1], a[:, :, 2]
    nmv = nmv_simplified(a, sample_rate, block_duration=block_duration,
                         filter_method=filter_method, percentile=percentile)
    return {
        "rms_lateral": _metric(rms(lat), names, "m/s^2", "RMS of the lateral floor acceleration "
                               "over the record (thesis Eq. 2)"),
        "rms_vertical": _metric(rms(vert), names, "m/s^2", "RMS of the vertical floor "
                                "acceleration over the record (thesis Eq. 2)"),
        "wz_lateral": _metric(sperling_wz(lat, sample_rate, "lateral", filter_method), names, "1",
                              "Sperling Wz = 4.42 a_w,rms^0.3, By weighting (thesis Eq. 3)"),
        "wz_vertical": _metric(sperling_wz(vert, sample_rate, "vertical", filter_method), names,
                               "1", "Sperling Wz = 4.42 a_w,rms^0.3, Bz weighting (thesis Eq. 3)"),
        "iso2631_lateral": _metric(iso2631_weighted_rms(lat, sample_rate, "lateral",
                                                        filter_method), names, "m/s^2",
                                   "ISO 2631-1 basic method, Wd-weighted RMS over the record"),
        "iso2631_vertical": _metric(iso2631_weighted_rms(vert, sample_rate, "vertical",
                                                         filter_method), names, "m/s^2",
                                    "ISO 2631-1 basic method, Wk-weighted RMS over the record"),
        "nmv": _metric(nmv, names, "1", "EN 12299 N_MV, simplified method (thesis Eq. 4), Wd on "
                       f"x and y, Wb on z, {block_duration:g} s RMS blocks, "
                       f"{percentile:g}th percentile",
                       classification=comfort_class(float(np.max(nmv)))),
    }
