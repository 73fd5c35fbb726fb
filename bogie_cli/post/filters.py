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

import contextlib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from bogie_cli.errors import InputError

#: Filter designs and responses on FFT grids, by their exact inputs. Every design of a study
#: filters records of one length at one sample rate, and none of these depends on the record:
#: computed once per process, they are reused bitwise (issue 10 item 4). Oldest dropped first.
_DESIGNS: dict[tuple, Any] = {}
#: Entries kept (each is at most a few FFT grids of complex values) [1].
_DESIGNS_KEPT = 64


def _designed(key: tuple, compute: Callable[[], Any]) -> Any:
    value = _DESIGNS.get(key)
    if value is None:
        value = compute()
        if isinstance(value, np.ndarray):
            value.setflags(write=False)  # shared by every later call
        while len(_DESIGNS) >= _DESIGNS_KEPT:
            _DESIGNS.pop(next(iter(_DESIGNS)))
        _DESIGNS[key] = value
    return value

#: Memos of the active :func:`sharing_spectra` blocks (innermost last).
_SHARED: list[dict] = []


@contextlib.contextmanager
def sharing_spectra() -> Iterator[None]:
    """Within this block, a record weighted several times is transformed once.

    The comfort metrics weight each floor direction three times (EN 12299 N_MV, Sperling,
    ISO 2631; Wd on the lateral record twice): inside the block :func:`apply_weighting` keeps
    the spectrum of each padded record and each weighted signal, keyed by the record's memory
    (address, shape, strides) and every other input, and returns them again, read-only. The
    memo holds the records themselves, so no address is reused by another array while it
    lives; it is dropped when the block ends. The values are those of separate calls, bitwise.
    The records must not be changed inside the block.
    """
    _SHARED.append({})
    try:
        yield
    finally:
        _SHARED.pop()


def _memory_key(arr: np.ndarray) -> tuple:
    return (arr.__array_interface__["data"][0], arr.shape, arr.strides, arr.dtype.str)


__all__ = [
    "sharing_spectra",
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
    "butterworth_sos",
    "sos_response",
    "describe_lowpass",
    "describe_bandpass",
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
    from scipy import signal  # lazily: scipy.signal imports scipy.stats (start-up time)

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
        from scipy import signal  # lazily, as in _bilinear_section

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
    memo = _SHARED[-1] if _SHARED else None
    record = _memory_key(arr) if memo is not None else None
    key = ("weighted", record, float(sample_rate), name, method, id(WEIGHTINGS.get(name)))
    if memo is not None and key in memo:
        return memo[key][1]
    n_pad = int(min(arr.shape[0] - 1, round(_START_PAD_DURATION * sample_rate)))
    if method == "fft":
        weighted = _fft_weighting(np.concatenate([2.0 * arr[:1] - arr[n_pad:0:-1], arr], axis=0),
                                  sample_rate, name,
                                  None if memo is None else (memo, arr, record, n_pad))[n_pad:]
        if memo is not None:
            weighted.setflags(write=False)
            memo[key] = (arr, weighted)
        return weighted
    padded = np.concatenate([2.0 * arr[:1] - arr[n_pad:0:-1], arr], axis=0)
    if method == "iir":
        from scipy import signal  # lazily, as in _bilinear_section

        sos = digital_sos(name, sample_rate)
        zi = signal.sosfilt_zi(sos)
        zi = zi.reshape(zi.shape + (1,) * (arr.ndim - 1)) * padded[0][None, None, ...]
        y, _ = signal.sosfilt(sos, padded, axis=0, zi=zi)
        return y[n_pad:]
    raise AssertionError(method)  # checked above


def _fft_weighting(arr: np.ndarray, sample_rate: float, name: str,
                   shared: tuple | None = None) -> np.ndarray:
    n = arr.shape[0]
    n_fft = int(2 ** math.ceil(math.log2(n + int(30.0 * sample_rate))))
    offset = arr[0]
    # The padded record's spectrum, once per record inside sharing_spectra (its key: the
    # unpadded record, the padding, the transform length).
    key = None if shared is None else ("spectrum", shared[2], shared[3], n_fft)
    spectrum = shared[0][key][1] if shared is not None and key in shared[0] else None
    if spectrum is None:
        spectrum = np.fft.rfft(arr - offset, n=n_fft, axis=0)
        if shared is not None:
            shared[0][key] = (shared[1], spectrum)
    weighting = id(WEIGHTINGS.get(name))  # a weighting registered again is designed again
    h = _designed(("analog", name, weighting, n_fft, sample_rate),
                  lambda: analog_response(name, np.fft.rfftfreq(n_fft, d=1.0 / sample_rate)))
    y = np.fft.irfft(spectrum * h.reshape((-1,) + (1,) * (arr.ndim - 1)), n=n_fft, axis=0)[:n]
    # The offset passes with the DC gain (0 for weightings with a high-pass, 1 for Wp).
    dc = _designed(("analog dc", name, weighting),
                   lambda: float(np.real(analog_response(name, 0.0))))
    return y + offset * dc


# -- zero-phase Butterworth filters of the safety post-processor (EN 14363) -----------------------

#: Per-pass power gain at an applied -3 dB point of a forward-backward filter: the amplitude of
#: the applied filter is |H|^2, so |H|^2 = 1/sqrt(2) there, i.e. a prototype frequency ratio of
#: (sqrt(2) - 1)^(1/(2 order)) instead of 1.
_HALF_POWER_EXCESS = math.sqrt(2.0) - 1.0
_TAIL_DECAY = 1.0e-8  # impulse-response level at which the zero-phase pad is long enough [1]


def _zero_phase_ratio(order: int) -> float:
    return _HALF_POWER_EXCESS ** (1.0 / (2.0 * order))


def _check_order(order: int) -> int:
    if isinstance(order, bool) or int(order) != order or not 1 <= int(order) <= 10:
        raise InputError(f"Butterworth order must be an integer from 1 to 10, got {order}",
                         field="order")
    return int(order)


def butterworth_sos(order: int, corners: float | tuple[float, float], sample_rate: float,
                    btype: str = "lowpass", zero_phase: bool = True) -> np.ndarray:
    """Digital Butterworth filter as second-order sections, designed in closed form.

    Bilinear transform of the analog Butterworth prototype (poles
    ``exp(j pi (2k + n + 1) / (2n))``) with the corners prewarped, ``W = tan(pi f / fs)``, so
    the digital magnitude is exactly ``1 / sqrt(1 + (W / Wc)^(2 n))`` (low-pass) or
    ``1 / sqrt(1 + ((W^2 - Wl Wh) / (B W))^(2 n))`` (band-pass, ``B = Wh - Wl``), as
    ``scipy.signal.butter`` designs it, without importing ``scipy.signal``.

    With ``zero_phase`` the corners are the -3 dB points of the filter *as applied forward and
    backward* (amplitude |H|^2): the low-pass corner ``Wc`` and the band-pass width ``B`` are
    divided by ``(sqrt(2) - 1)^(1/(2n))`` (0.896 for n = 4, 0.803 for n = 2), so that
    ``|H|^2 = 1/sqrt(2)`` at the given frequencies. Without it they are the -3 dB points of one
    pass (the textbook Butterworth), and a forward-backward pass is -6 dB there.

    Parameters
    ----------
    order : int
        Order of the low-pass prototype; a band-pass has ``2 order`` poles [-].
    corners : float or tuple of float
        Cut-off (low-pass) or ``(low, high)`` band edges [Hz].
    sample_rate : float
        Sample rate [Hz].
    btype : {"lowpass", "bandpass"}
        Filter type [-].
    zero_phase : bool
        Place the corners for forward-backward application [-].

    Returns
    -------
    numpy.ndarray
        Sections of shape (n_sections, 6), rows ``[b0 b1 b2 1 a1 a2]`` [-].
    """
    n = _check_order(order)
    fs = float(sample_rate)
    ratio = _zero_phase_ratio(n) if zero_phase else 1.0
    prototype = np.exp(1j * math.pi * (2.0 * np.arange(n) + n + 1.0) / (2.0 * n))
    if btype == "lowpass":
        wc = math.tan(math.pi * float(corners) / fs) / ratio
        poles = wc * prototype
        n_zeros_dc = 0
        w_ref = 0.0
    elif btype == "bandpass":
        low, high = (float(c) for c in corners)  # type: ignore[union-attr]
        wl, wh = math.tan(math.pi * low / fs), math.tan(math.pi * high / fs)
        w0_sq, width = wl * wh, (wh - wl) / ratio
        # Low-pass -> band-pass: s -> (s^2 + W0^2) / (B s); each prototype pole p gives the
        # two roots of s^2 - p B s + W0^2.
        root = np.sqrt((prototype * width) ** 2 - 4.0 * w0_sq + 0j)
        poles = np.concatenate([0.5 * (prototype * width + root),
                                0.5 * (prototype * width - root)])
        n_zeros_dc = n
        w_ref = 2.0 * math.atan(math.sqrt(w0_sq))
    else:
        raise InputError(f"filter type must be 'lowpass' or 'bandpass', got '{btype}'",
                         field="btype")
    z_poles = (1.0 + poles) / (1.0 - poles)
    sections = _pair_sections(z_poles, n_zeros_dc)
    # Unit gain at DC (low-pass) or at the centre frequency (band-pass).
    sections[0, :3] /= abs(_sos_at(sections, np.array([w_ref]))[0])
    return sections


def _pair_sections(z_poles: np.ndarray, n_zeros_dc: int) -> np.ndarray:
    """Group digital poles into conjugate pairs; zeros at z = 1 (n_zeros_dc of them) and -1."""
    upper = sorted((p for p in z_poles if p.imag > 1e-12), key=lambda p: -abs(p))
    real = sorted((p.real for p in z_poles if abs(p.imag) <= 1e-12), key=lambda r: -abs(r))
    denominators = [[1.0, -2.0 * p.real, abs(p) ** 2] for p in upper]
    while len(real) >= 2:
        r1, r2 = real.pop(0), real.pop(0)
        denominators.append([1.0, -(r1 + r2), r1 * r2])
    if real:
        denominators.append([1.0, -real.pop(0), 0.0])
    n_poles = z_poles.size
    # Interleaved, so that every band-pass section gets one zero at DC and one at Nyquist.
    n_nyquist = n_poles - n_zeros_dc
    zeros = [1.0, -1.0] * min(n_zeros_dc, n_nyquist) + [1.0] * max(0, n_zeros_dc - n_nyquist) \
        + [-1.0] * max(0, n_nyquist - n_zeros_dc)
    rows = []
    for den in denominators:
        order = 2 if den[2] != 0.0 or len(zeros) >= 2 else 1
        taken, zeros = zeros[:order], zeros[order:]
        num = np.poly(taken) if taken else np.array([1.0])
        num = np.concatenate([num, np.zeros(3 - num.size)])
        rows.append(np.concatenate([num, den]))
    return np.array(rows, dtype=float)


def _sos_at(sos: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Complex response of second-order sections at digital frequencies omega [rad/sample]."""
    zi = np.exp(-1j * np.asarray(omega, dtype=float))
    h = np.ones(zi.shape, dtype=complex)
    for b0, b1, b2, a0, a1, a2 in sos:
        h *= (b0 + b1 * zi + b2 * zi**2) / (a0 + a1 * zi + a2 * zi**2)
    return h


def sos_response(sos: np.ndarray, frequency: np.ndarray | float, sample_rate: float) -> np.ndarray:
    """Complex response of second-order sections at frequencies (one causal pass).

    Parameters
    ----------
    sos : numpy.ndarray
        Sections, shape (n_sections, 6) [-].
    frequency : array_like
        Frequencies [Hz].
    sample_rate : float
        Sample rate [Hz].

    Returns
    -------
    numpy.ndarray
        Complex gain [1]; the forward-backward (zero-phase) gain is its squared magnitude.
    """
    f = np.asarray(frequency, dtype=float)
    return _sos_at(sos, 2.0 * math.pi * f / float(sample_rate))


def _tail_samples(sos: np.ndarray) -> int:
    """Samples after which the impulse response of the slowest pole is below _TAIL_DECAY."""
    radius = 0.0
    for _, _, _, _, a1, a2 in sos:
        radius = max(radius, float(np.max(np.abs(np.roots([1.0, a1, a2] if a2 else [1.0, a1])))))
    if radius <= 0.0:
        return 1
    return int(math.ceil(math.log(_TAIL_DECAY) / math.log(min(radius, 1.0 - 1e-12))))


def _zero_phase(arr: np.ndarray, sos: np.ndarray, sample_rate: float, dc_gain: float
                ) -> np.ndarray:
    """Apply |H|^2 of the sections (zero phase) in the frequency domain.

    The record is extended at both ends by its odd reflection (``scipy.signal.filtfilt``'s
    ``padtype="odd"``), as long as the impulse response needs to decay to 1e-8 (at most the
    record length); the straight line through the two ends of the extension is taken out
    before the zero-padded FFT (so the padding meets no jump) and put back with the DC gain (a
    zero-phase filter passes a line with its DC gain, its impulse response being symmetric).
    In the interior this equals forward-backward filtering with the sections to 1e-8.
    """
    n = arr.shape[0]
    sections = (sos.tobytes(), sos.shape)
    tail = _designed(("tail", *sections), lambda: _tail_samples(sos))
    pad = int(min(n - 1, tail))
    ext = np.concatenate([2.0 * arr[:1] - arr[pad:0:-1], arr,
                          2.0 * arr[-1:] - arr[-2:-pad - 2:-1]], axis=0)
    m = ext.shape[0]
    shape = (-1,) + (1,) * (arr.ndim - 1)
    ramp = np.linspace(0.0, 1.0, m).reshape(shape)
    line = ext[:1] + (ext[-1:] - ext[:1]) * ramp
    n_fft = int(2 ** math.ceil(math.log2(m + tail + 1)))
    spectrum = np.fft.rfft(ext - line, n=n_fft, axis=0)
    gain = _designed(("zero phase", *sections, n_fft, sample_rate),
                     lambda: np.abs(sos_response(sos, np.fft.rfftfreq(n_fft, d=1.0 / sample_rate),
                                                 sample_rate)) ** 2)
    y = np.fft.irfft(spectrum * gain.reshape(shape), n=n_fft, axis=0)[:m] + dc_gain * line
    return y[pad:pad + n]


def _butterworth_check(sample_rate: float, highest: float, what: str) -> None:
    # A corner at or above Nyquist cannot be realised; ask for a 10 % margin.
    _check_sample_rate(sample_rate, 2.2 * highest, what)


def lowpass(x: np.ndarray, sample_rate: float, cutoff: float = 20.0, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass whose applied response is -3 dB at ``cutoff``.

    Used for the EN 14363 20 Hz filtering of forces and accelerations. The filter is the
    bilinear Butterworth of :func:`butterworth_sos` (``order`` poles), applied forward and
    backward (here in the frequency domain, see :func:`_zero_phase`), so the applied gain is
    ``|H|^2 = 1 / (1 + (W / Wc)^(2 order))`` with zero phase (peaks stay where they were along
    the track), and ``Wc`` is placed so that this is ``1/sqrt(2)`` (-3 dB) at ``cutoff``
    (a textbook design at ``cutoff`` would be -3 dB at 0.896 ``cutoff`` as applied, 17.9 Hz for
    20 Hz and order 4).

    Parameters
    ----------
    x : array_like
        Signal sampled along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    cutoff : float
        Applied -3 dB frequency [Hz].
    order : int
        Order of the Butterworth prototype (applied twice) [-].

    Returns
    -------
    numpy.ndarray
        Filtered signal, same shape and unit as ``x``.
    """
    arr = _as_signal(x)
    _butterworth_check(sample_rate, cutoff, f"a {cutoff:g} Hz low-pass")
    sos = _designed(("butterworth", order, cutoff, sample_rate, "lowpass"),
                    lambda: butterworth_sos(order, cutoff, sample_rate, "lowpass"))
    return _zero_phase(arr, sos, float(sample_rate), 1.0)


def bandpass(x: np.ndarray, sample_rate: float, low: float, high: float,
             order: int = 2) -> np.ndarray:
    """Zero-phase Butterworth band-pass whose applied response is -3 dB at ``low`` and ``high``.

    Used for the EN 14363 stability filter f0 +- 2 Hz and the 0.4-10 Hz car body band.
    ``order`` is that of the low-pass prototype, so each pass has ``2 order`` poles; applied
    forward and backward the gain is 1 at ``sqrt(low high)`` (in warped frequency) and
    ``1/sqrt(2)`` at ``low`` and ``high`` (:func:`butterworth_sos` with ``zero_phase``).

    Parameters
    ----------
    x : array_like
        Signal sampled along axis 0 [any unit].
    sample_rate : float
        Sample rate [Hz].
    low, high : float
        Applied -3 dB band edges [Hz].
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
    sos = _designed(("butterworth", order, (low, high), sample_rate, "bandpass"),
                    lambda: butterworth_sos(order, (low, high), sample_rate, "bandpass"))
    return _zero_phase(arr, sos, float(sample_rate), 0.0)


def describe_lowpass(cutoff: float, order: int = 4) -> str:
    """Text for a metric's ``method``: the low-pass as :func:`lowpass` applies it."""
    return (f"{cutoff:g} Hz low-pass (Butterworth order {order}, bilinear, applied forward and "
            f"backward: zero phase, -3 dB at {cutoff:g} Hz as applied)")


def describe_bandpass(low: float, high: float, order: int = 2) -> str:
    """Text for a metric's ``method``: the band-pass as :func:`bandpass` applies it."""
    return (f"{low:.3g}-{high:.3g} Hz band-pass (Butterworth, {2 * order} poles, bilinear, "
            f"applied forward and backward: zero phase, -3 dB at the band edges as applied)")
