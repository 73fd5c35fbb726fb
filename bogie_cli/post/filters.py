"""Frequency weightings for ride comfort and the filters used by the safety post-processor.

Analog weightings are written in the factorised form of ISO 2631-1 / EN 12299 (REFERENCES 5.1,
5.2; thesis Eq. 5)::

    H(s) = Hh(s) Hl(s) Ht(s) Hs(s)
    Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)                    band-limiting high-pass
    Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)                   band-limiting low-pass
    Ht = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)     acceleration-velocity transition
    Hs = K (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)   upward step (monic form)

The thesis' band-pass ``Wa`` (Eq. 5-a) is ``Hh Hl``; its ``Wd`` and ``Wb`` (Eq. 5-b, 5-c) are
``Ht`` and ``Ht Hs`` without band limiting, so the thesis' ``Wad = Wa x Wd`` and
``Wab = Wa x Wb`` are the complete EN 12299 weightings ``Wd`` and ``Wb`` of REFERENCES 5.2.
The thesis writes Hs normalised (``K (1 + s/(Q5 w5) + s^2/w5^2) / (...)`` with K = 0.4); that
equals the monic form with ``K = 0.4 w6^2 / w5^2 = 1.024``, which is what is stored here.

Digital filtering: every factor is one analog biquad, discretised by the bilinear transform with
the factor's own characteristic frequency prewarped (capped at a quarter of the sample rate, so a
band-limit above Nyquist never produces an infinite warp). The result is a cascade of
second-order sections applied causally with ``scipy.signal.sosfilt``. The default realisation in
:func:`apply_weighting` is instead an FFT convolution with the exact analog response (no
warping near Nyquist); both start from the steady state of the first sample.

The Sperling weighting ``Bz`` (REFERENCES 5.3) is given only as a magnitude. With ``p = s/(2 pi)``
the minimum-phase rational function
``0.588 (sqrt(1.911) p + 0.25 p^2) / (1 + 1.563 p + 0.277 p^2 + 0.0368 p^3)`` has exactly that
magnitude on ``p = j f`` (expand ``|N(jf)|^2`` and ``|D(jf)|^2``); it is stable (Routh:
0.277 * 1.563 > 0.0368), so it is used as the Sperling filter. ``By = 1.25 Bz``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from bogie_cli.errors import InputError

__all__ = [
    "Weighting",
    "WEIGHTINGS",
    "get_weighting",
    "analog_response",
    "weighting_magnitude",
    "sperling_magnitude",
    "digital_sos",
    "minimum_sample_rate",
    "apply_weighting",
    "lowpass",
    "bandpass",
]

_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)
_START_PAD_DURATION = 10.0  # odd-reflection padding: 18 time constants of the 0.4 Hz pole [s]


@dataclass(frozen=True)
class Weighting:
    """Parameters of one analog frequency weighting in the Hh Hl Ht Hs factorisation.

    Parameters
    ----------
    name : str
        Name of the weighting, e.g. ``"Wk"``.
    source : str
        Standard and document it follows.
    f1 : float or None
        High-pass corner of the band limiting; ``None`` for no high-pass [Hz].
    f2 : float or None
        Low-pass corner of the band limiting; ``None`` for no low-pass [Hz].
    f3 : float or None
        Numerator corner of the a-v transition Ht; ``None`` for a constant numerator [Hz].
    f4 : float or None
        Denominator corner of Ht; ``None`` for no transition [Hz].
    q4 : float
        Quality factor of the Ht denominator [1].
    f5, f6 : float or None
        Numerator and denominator corners of the upward step Hs; ``None`` for no step [Hz].
    q5, q6 : float
        Quality factors of the Hs numerator and denominator [1].
    gain : float
        Gain K of the monic form (Hs -> K at high frequency) [1].
    upper_band : float
        Upper end of the frequency band the standard evaluates; the digital filter needs a
        Nyquist frequency at least this high [Hz].
    q1, q2 : float
        Quality factors of the band-limiting high- and low-pass [1].
    """

    name: str
    source: str
    f1: float | None
    f2: float | None
    f3: float | None
    f4: float | None
    q4: float = 0.63
    f5: float | None = None
    f6: float | None = None
    q5: float = 1.0
    q6: float = 1.0
    gain: float = 1.0
    upper_band: float = 80.0
    q1: float = _Q_BUTTERWORTH
    q2: float = _Q_BUTTERWORTH

    def analog_sections(self) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """Analog factors as ``(b, a, f_char)`` with polynomials in s [rad/s] and f_char [Hz]."""
        sections: list[tuple[np.ndarray, np.ndarray, float]] = []
        tau = 2.0 * math.pi
        if self.f1 is not None:
            w1 = tau * self.f1
            sections.append((np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / self.q1, w1**2]),
                             self.f1))
        if self.f2 is not None:
            w2 = tau * self.f2
            sections.append((np.array([0.0, 0.0, w2**2]), np.array([1.0, w2 / self.q2, w2**2]),
                             self.f2))
        if self.f4 is not None:
            w4 = tau * self.f4
            # Ht multiplied through by w4^2: (w4^2 / w3) (s + w3) / (s^2 + w4 s / Q4 + w4^2).
            if self.f3 is None:
                b = np.array([0.0, 0.0, w4**2])
            else:
                w3 = tau * self.f3
                b = np.array([0.0, w4**2 / w3, w4**2])
            sections.append((b, np.array([1.0, w4 / self.q4, w4**2]), self.f4))
        if self.f5 is not None and self.f6 is not None:
            w5, w6 = tau * self.f5, tau * self.f6
            sections.append((np.array([1.0, w5 / self.q5, w5**2]),
                             np.array([1.0, w6 / self.q6, w6**2]), math.sqrt(self.f5 * self.f6)))
        if not sections:
            raise InputError(f"weighting '{self.name}' has no factor", field="weighting")
        # The gain rides on the first section.
        b0, a0, f0 = sections[0]
        sections[0] = (b0 * self.gain, a0, f0)
        return sections


# REFERENCES 5.1 (ISO 2631-1, [V]) and 5.2 (EN 12299 via comfpy/PyRidy, [S]).
WEIGHTINGS: dict[str, Weighting] = {
    "Wk": Weighting("Wk", "ISO 2631-1 vertical", 0.4, 100.0, 12.5, 12.5, 0.63,
                    2.37, 3.35, 0.91, 0.91, 1.0),
    "Wd": Weighting("Wd", "ISO 2631-1 / EN 12299 horizontal", 0.4, 100.0, 2.0, 2.0, 0.63),
    "Wc": Weighting("Wc", "ISO 2631-1 / EN 12299 seat back", 0.4, 100.0, 8.0, 8.0, 0.63),
    # EN 12299 Wb with the comfpy/PyRidy Q factors (Q4 0.63, Q5 = Q6 = 0.8). Whether EN 12299:2009
    # really uses these, or the ISO 2631-4 / BS 6841 values below, is open (REFERENCES 5.2 [U]).
    "Wb": Weighting("Wb", "EN 12299 vertical (comfpy/PyRidy Q factors)", 0.4, 100.0, 16.0, 16.0,
                    0.63, 2.5, 4.0, 0.8, 0.8, 0.4 * 4.0**2 / 2.5**2),
    # bs6841bandlimit.m lists Q1 = Q2 = 0.71, i.e. 1/sqrt(2) rounded; the exact value reproduces
    # the REFERENCES 5.2 row to 4 digits, 0.71 does not (0.3355 instead of 0.3342 at 0.5 Hz).
    "Wb_iso2631_4": Weighting("Wb_iso2631_4", "ISO 2631-4 / BS 6841 vertical", 0.4, 100.0,
                              16.0, 16.0, 0.55, 2.5, 4.0, 0.9, 0.95, 0.4 * 4.0**2 / 2.5**2),
    "Wp": Weighting("Wp", "EN 12299 floor, standing", None, 100.0, 2.0, 2.0, 0.63),
    # Thesis Eq. 5-a: the band-pass alone.
    "Wa": Weighting("Wa", "EN 12299 band limiting (thesis Eq. 5-a)", 0.4, 100.0, None, None),
}
# Thesis Eq. 4-5 names: Wad = Wa x Wd(Ht only) and Wab = Wa x Wb(Ht Hs) are the complete Wd, Wb.
WEIGHTINGS["Wad"] = WEIGHTINGS["Wd"]
WEIGHTINGS["Wab"] = WEIGHTINGS["Wb"]

_SPERLING_NUM = np.array([0.25, math.sqrt(1.911), 0.0])  # in p = s / (2 pi), highest power first
_SPERLING_DEN = np.array([0.0368, 0.277, 1.563, 1.0])
_SPERLING_UPPER_BAND = 30.0  # Sperling's evaluation band is 0.5-30 Hz [Hz]


def get_weighting(name: str) -> Weighting | str:
    """Look up a weighting by name (``Wk Wd Wc Wb Wb_iso2631_4 Wp Wa Wad Wab By Bz``).

    Parameters
    ----------
    name : str
        Weighting name [-].

    Returns
    -------
    Weighting or str
        The parameter object, or the string ``"By"``/``"Bz"`` for the Sperling weightings.
    """
    if name in ("By", "Bz"):
        return name
    try:
        return WEIGHTINGS[name]
    except KeyError:
        known = ", ".join(sorted([*WEIGHTINGS, "By", "Bz"]))
        raise InputError(f"unknown weighting '{name}'; expected one of {known}",
                         field="weighting") from None


def sperling_magnitude(frequency: np.ndarray | float, direction: str = "vertical") -> np.ndarray:
    """Sperling weighting |B(f)| (REFERENCES 5.3; By = 1.25 Bz).

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz].
    direction : {"vertical", "lateral"}
        ``"vertical"`` for Bz, ``"lateral"`` for By [-].

    Returns
    -------
    numpy.ndarray
        Weighting factors [1].
    """
    f = np.asarray(frequency, dtype=float)
    bz = 0.588 * np.sqrt((1.911 * f**2 + (0.25 * f**2) ** 2)
                         / ((1.0 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2))
    return bz * _sperling_factor(direction)


def _sperling_factor(direction: str) -> float:
    if direction in ("vertical", "Bz"):
        return 1.0
    if direction in ("lateral", "By"):
        return 1.25
    raise InputError(f"Sperling direction must be 'vertical' or 'lateral', got '{direction}'",
                     field="direction")


def analog_response(name: str, frequency: np.ndarray | float) -> np.ndarray:
    """Complex analog response H(j 2 pi f) of a weighting.

    Parameters
    ----------
    name : str
        Weighting name (see :func:`get_weighting`) [-].
    frequency : array_like
        Frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        Complex response [1].
    """
    f = np.asarray(frequency, dtype=float)
    w = get_weighting(name)
    if isinstance(w, str):
        p = 1j * f
        h = 0.588 * np.polyval(_SPERLING_NUM, p) / np.polyval(_SPERLING_DEN, p)
        return h * _sperling_factor(w)
    s = 2j * math.pi * f
    h = np.ones_like(s)
    for b, a, _ in w.analog_sections():
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def weighting_magnitude(name: str, frequency: np.ndarray | float) -> np.ndarray:
    """Analog weighting factor |H(j 2 pi f)|.

    Parameters
    ----------
    name : str
        Weighting name (see :func:`get_weighting`) [-].
    frequency : array_like
        Frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        Weighting factors [1].
    """
    return np.abs(analog_response(name, frequency))


def minimum_sample_rate(name: str) -> float:
    """Lowest sample rate accepted for a weighting: twice the upper end of its band.

    ISO 2631-1 and EN 12299 evaluate up to 80 Hz, Sperling up to 30 Hz; below this rate part of
    the band the standard weights is missing from the record.

    Parameters
    ----------
    name : str
        Weighting name [-].

    Returns
    -------
    float
        Minimum sample rate [Hz].
    """
    w = get_weighting(name)
    upper = _SPERLING_UPPER_BAND if isinstance(w, str) else w.upper_band
    return 2.0 * upper


def _bilinear_section(b: np.ndarray, a: np.ndarray, f_char: float, fs: float) -> np.ndarray:
    """One analog biquad -> one digital SOS row, prewarped at min(f_char, fs/4)."""
    f_p = min(f_char, 0.25 * fs)
    fs_eff = math.pi * f_p / math.tan(math.pi * f_p / fs)
    bz, az = signal.bilinear(b, a, fs=fs_eff)
    bz = np.concatenate([np.zeros(3 - bz.size), bz]) if bz.size < 3 else bz
    az = np.concatenate([np.zeros(3 - az.size), az]) if az.size < 3 else az
    return np.concatenate([bz / az[0], az / az[0]])


def digital_sos(name: str, sample_rate: float) -> np.ndarray:
    """Second-order sections of the digital weighting filter at a sample rate.

    Parameters
    ----------
    name : str
        Weighting name (see :func:`get_weighting`) [-].
    sample_rate : float
        Sample rate of the signal [Hz].

    Returns
    -------
    numpy.ndarray
        Array of shape (n_sections, 6) for ``scipy.signal.sosfilt`` [-].
    """
    _check_sample_rate(sample_rate, minimum_sample_rate(name), f"weighting {name}")
    w = get_weighting(name)
    fs = float(sample_rate)
    if isinstance(w, str):
        # Sperling: 3rd-order denominator in p = s/(2 pi); split into a biquad and a first-order
        # section through zpk, prewarped at the 5.7 Hz centre of its main resonance.
        tau = 2.0 * math.pi
        num = 0.588 * _sperling_factor(w) * _SPERLING_NUM * np.array([tau**-2, tau**-1, 1.0])
        den = _SPERLING_DEN * np.array([tau**-3, tau**-2, tau**-1, 1.0])
        f_p = min(5.7, 0.25 * fs)
        fs_eff = math.pi * f_p / math.tan(math.pi * f_p / fs)
        z, p, k = signal.tf2zpk(num, den)
        zd, pd, kd = signal.bilinear_zpk(z, p, k, fs_eff)
        return signal.zpk2sos(zd, pd, kd)
    return np.vstack([_bilinear_section(b, a, f, fs) for b, a, f in w.analog_sections()])


def _check_sample_rate(sample_rate: float, required: float, what: str) -> None:
    if not np.isfinite(sample_rate) or sample_rate <= 0.0:
        raise InputError(f"sample rate must be a positive number of Hz, got {sample_rate}",
                         field="sample_rate")
    if sample_rate < required:
        raise InputError(
            f"sample rate {sample_rate:g} Hz is too low for {what}: at least {required:g} Hz is "
            "needed so that the frequency band it evaluates lies below the Nyquist frequency",
            field="sample_rate")


def _as_signal(x: np.ndarray, name: str = "signal") -> np.ndarray:
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0 or arr.shape[0] < 2:
        raise InputError(f"{name} must have at least two samples along axis 0, got shape "
                         f"{arr.shape}", field=name)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains NaN or infinite values", field=name)
    return arr


def apply_weighting(x: np.ndarray, sample_rate: float, name: str,
                    method: str = "fft") -> np.ndarray:
    """Filter a sampled signal with a weighting.

    Two realisations of the same analog weighting:

    ``"fft"`` (default)
        Linear convolution done in the frequency domain: the record (minus its first sample) is
        zero-padded by at least 30 s and multiplied by the exact analog response H(j 2 pi f) at
        every bin. No frequency warping, so the weighting is exact up to Nyquist; the padding
        keeps the circular wrap-around below 1e-6 of the signal for the 0.4 Hz band limit.
    ``"iir"``
        The bilinear-transformed second-order sections of :func:`digital_sos`, applied causally
        as a measuring instrument would (within 1 % of the analog gain below about fs/10).

    Start-up: the record is preceded by its odd reflection about the first sample (up to 10 s,
    as ``scipy.signal.filtfilt`` pads), and the filter starts from the steady state of the first
    padded sample. The filter then enters the record as if it had been running: value and slope
    are continuous at the start, a constant offset (quasi-static curving acceleration) does not
    excite the high-pass, and a sine is continued exactly. The start-up transient of the
    simulation itself is not removed; drop it from the record before calling.

    Parameters
    ----------
    x : array_like
        Signal sampled along axis 0, any trailing shape [any unit].
    sample_rate : float
        Sample rate [Hz].
    name : str
        Weighting name (see :func:`get_weighting`) [-].
    method : {"fft", "iir"}
        Realisation [-].

    Returns
    -------
    numpy.ndarray
        Weighted signal, same shape and unit as ``x``.

    Raises
    ------
    InputError
        If the sample rate is below :func:`minimum_sample_rate`, the method is unknown or the
        signal is not finite.
    """
    arr = _as_signal(x)
    if method not in ("fft", "iir"):
        raise InputError(f"filter method must be 'fft' or 'iir', got '{method}'", field="method")
    _check_sample_rate(sample_rate, minimum_sample_rate(name), f"weighting {name}")
    n_pad = int(min(arr.shape[0] - 1, round(_START_PAD_DURATION * sample_rate)))
    padded = np.concatenate([2.0 * arr[:1] - arr[n_pad:0:-1], arr], axis=0)
    if method == "iir":
        sos = digital_sos(name, sample_rate)
        zi = signal.sosfilt_zi(sos)
        zi = zi.reshape(zi.shape + (1,) * (arr.ndim - 1)) * padded[0][None, None, ...]
        y, _ = signal.sosfilt(sos, padded, axis=0, zi=zi)
        return y[n_pad:]
    return _fft_weighting(padded, sample_rate, name)[n_pad:]


def _fft_weighting(arr: np.ndarray, sample_rate: float, name: str) -> np.ndarray:
    n = arr.shape[0]
    n_fft = int(2 ** math.ceil(math.log2(n + int(30.0 * sample_rate))))
    offset = arr[0]
    spectrum = np.fft.rfft(arr - offset, n=n_fft, axis=0)
    h = analog_response(name, np.fft.rfftfreq(n_fft, d=1.0 / sample_rate))
    y = np.fft.irfft(spectrum * h.reshape((-1,) + (1,) * (arr.ndim - 1)), n=n_fft, axis=0)[:n]
    # The offset passes with the DC gain (0 for weightings with a high-pass, 1 for Wp).
    return y + offset * float(np.real(analog_response(name, 0.0)))


def _butterworth_check(sample_rate: float, highest: float, what: str) -> None:
    # A corner at or above Nyquist cannot be realised; ask for a 10 % margin.
    _check_sample_rate(sample_rate, 2.2 * highest, what)


def lowpass(x: np.ndarray, sample_rate: float, cutoff: float = 20.0, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (forward-backward, so the magnitude is |H_butter|^2).

    Used for the EN 14363 20 Hz filtering of forces. Because the filter runs forward and
    backward, the gain is ``1 / (1 + (f / cutoff)^(2 order))`` and 0.5 at the cutoff, and the
    phase is zero, so peaks stay where they were along the track.

    Parameters
    ----------
    x : array_like
        Signal sampled along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    cutoff : float
        Cutoff frequency [Hz].
    order : int
        Order of the Butterworth prototype (applied twice) [-].

    Returns
    -------
    numpy.ndarray
        Filtered signal, same shape and unit as ``x``.
    """
    arr = _as_signal(x)
    _butterworth_check(sample_rate, cutoff, f"a {cutoff:g} Hz low-pass")
    sos = signal.butter(order, cutoff, btype="lowpass", fs=sample_rate, output="sos")
    return signal.sosfiltfilt(sos, arr, axis=0, padtype="odd", padlen=_padlen(arr, sos))


def bandpass(x: np.ndarray, sample_rate: float, low: float, high: float,
             order: int = 2) -> np.ndarray:
    """Zero-phase Butterworth band-pass (forward-backward; magnitude |H_butter|^2).

    Used for the EN 14363 stability filter f0 +- 2 Hz. ``order`` is that of the low-pass
    prototype, so each pass has order ``2 order``; the gain is 1 at ``sqrt(low high)`` and 0.5 at
    ``low`` and ``high``.

    Parameters
    ----------
    x : array_like
        Signal sampled along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    low, high : float
        Lower and upper band edges [Hz].
    order : int
        Prototype order [-].

    Returns
    -------
    numpy.ndarray
        Filtered signal, same shape and unit as ``x``.
    """
    arr = _as_signal(x)
    if not 0.0 < low < high:
        raise InputError(f"band-pass edges must satisfy 0 < low < high, got {low:g}, {high:g} Hz",
                         field="frequency")
    _butterworth_check(sample_rate, high, f"a {low:g}-{high:g} Hz band-pass")
    sos = signal.butter(order, [low, high], btype="bandpass", fs=sample_rate, output="sos")
    return signal.sosfiltfilt(sos, arr, axis=0, padtype="odd", padlen=_padlen(arr, sos))


def _padlen(arr: np.ndarray, sos: np.ndarray) -> int:
    # scipy's default pad (3 * 2 * n_sections) is tiny; pad with up to a tenth of the record.
    return int(min(arr.shape[0] - 1, max(6 * sos.shape[0], arr.shape[0] // 10)))
