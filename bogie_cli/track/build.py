"""Build :class:`~bogie_cli.track.tables.TrackTables` from plain values (no pydantic here).

``bogie_cli.config.track.build_track_tables`` is the thin adapter from the validated schema to
:func:`build_tables`; physics code and tests can call :func:`build_tables` directly.

Decisions
---------
* Grid: ``n = ceil(length / step) + 1`` samples from ``start``, so the last sample is at or just
  beyond ``start + length``.
* Past the defined sections the track continues as tangent without cant, which is allowed only
  where the alignment ends (starts) with zero curvature and zero cant (i.e. on a tangent or a
  transition back to tangent); otherwise :class:`~bogie_cli.errors.InputError` is raised, because
  jumping from a curve to straight track would be a geometry the user did not ask for.
* Irregularities are added to the design geometry; an optional raised-cosine fade-in over
  ``0 <= s <= fade_in`` (zero before ``s = 0``) lets a run start on an undisturbed track.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bogie_cli.errors import InputError
from bogie_cli.track.alignment import Section, resolve_alignment
from bogie_cli.track.irregularities import CHANNELS, DEFAULT_PERIOD, synthesise_irregularities
from bogie_cli.track.measured import read_measured_irregularities, resample_measured
from bogie_cli.track.tables import TrackTables


@dataclass(frozen=True)
class PsdIrregularitySpec:
    """Irregularities synthesised from a named spectrum.

    Parameters
    ----------
    spectrum : str
        ``"erri_b176"`` or ``"fra"`` [-].
    level : str or int
        ``"low"``/``"high"`` (ERRI B176) or class 1-6 (FRA) [-].
    wavelength_min, wavelength_max : float
        Wavelength band [m].
    seed : int or None
        Seed overriding the run's seed [1].
    period : float
        Period of the realisation [m].
    scale : float
        Factor on every channel [1].
    fade_in : float
        Raised-cosine fade-in length from s = 0 [m].
    channels : tuple of str
        Enabled channels [-].
    """

    spectrum: str
    level: str | int
    wavelength_min: float = 3.0
    wavelength_max: float = 150.0
    seed: int | None = None
    period: float = DEFAULT_PERIOD
    scale: float = 1.0
    fade_in: float = 0.0
    channels: tuple[str, ...] = CHANNELS


@dataclass(frozen=True)
class MeasuredIrregularitySpec:
    """Irregularities read from a measured CSV file.

    Parameters
    ----------
    file : str or Path
        CSV file; relative paths resolve against ``base_dir`` of :func:`build_tables` [-].
    units : str
        ``"m"`` or ``"mm"`` for the irregularity columns [-].
    scale : float
        Factor on every channel [1].
    fade_in : float
        Raised-cosine fade-in length from s = 0 [m].
    channels : tuple of str
        Enabled channels [-].
    """

    file: str | Path
    units: str = "m"
    scale: float = 1.0
    fade_in: float = 0.0
    channels: tuple[str, ...] = field(default=CHANNELS)


def fade_in_factor(distance: np.ndarray, fade_in: float) -> np.ndarray:
    """Raised-cosine ramp: 0 for s <= 0, ``(1 - cos(pi s / L)) / 2`` up to L, then 1 [1].

    Parameters
    ----------
    distance : ndarray
        Track distances [m].
    fade_in : float
        Ramp length L; 0 means no ramp [m].
    """
    s = np.asarray(distance, dtype=float)
    if fade_in <= 0.0:
        return np.ones_like(s)
    x = np.clip(s / fade_in, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * x))


def build_tables(sections: Sequence[Section], length: float, step: float, seed: int, *,
                 start: float = 0.0, gauge: float = 1.435, rail_centre_distance: float = 1.5,
                 irregularities: PsdIrregularitySpec | MeasuredIrregularitySpec | None = None,
                 base_dir: str | Path | None = None) -> TrackTables:
    """Sample a track (alignment plus irregularities) on a uniform grid.

    Parameters
    ----------
    sections : sequence of Tangent, Curve, Transition
        Alignment sections in the direction of travel; the first starts at s = 0.
    length : float
        Distance the tables must cover from ``start`` [m].
    step : float
        Grid step [m].
    seed : int
        Seed of the run (used unless the PSD spec overrides it) [1].
    start : float
        Track distance of the first sample; negative to cover wheelsets behind the leading
        one at t = 0 [m].
    gauge : float
        Nominal gauge [m].
    rail_centre_distance : float
        Distance between rail centres used for cant [m].
    irregularities : PsdIrregularitySpec, MeasuredIrregularitySpec or None
        Irregularity source; None for an ideal track.
    base_dir : str or Path, optional
        Folder against which a relative measured-file path is resolved.

    Returns
    -------
    TrackTables
        The sampled track.
    """
    if not (np.isfinite(step) and step > 0.0):
        raise InputError(f"track grid step must be positive, got {step!r} m", field="step")
    if not (np.isfinite(length) and length > 0.0):
        raise InputError(f"track length must be positive, got {length!r} m", field="length")
    n = math.ceil(length / step - 1e-9) + 1
    s = float(start) + step * np.arange(n, dtype=float)
    alignment = resolve_alignment(list(sections), rail_centre_distance)
    alignment.check_covers(float(s[0]), float(s[-1]))

    if irregularities is None:
        irr = {name: np.zeros(n) for name in CHANNELS}
    elif isinstance(irregularities, PsdIrregularitySpec):
        spec = irregularities
        if step > spec.wavelength_min / 2.0:
            raise InputError(
                f"the track grid step {step} m cannot represent wavelengths down to "
                f"{spec.wavelength_min} m (needs step <= wavelength_min / 2; about a tenth is "
                "advisable)", field="irregularities.wavelength_min")
        irr = synthesise_irregularities(
            spec.spectrum, spec.level, s, seed if spec.seed is None else spec.seed,
            spec.wavelength_min, spec.wavelength_max, spec.period, spec.scale, spec.channels)
        irr = {k: v * fade_in_factor(s, spec.fade_in) for k, v in irr.items()}
    elif isinstance(irregularities, MeasuredIrregularitySpec):
        spec = irregularities
        path = Path(spec.file)
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        distance, values = read_measured_irregularities(path, spec.units, spec.channels)
        values = {k: v for k, v in values.items() if k in spec.channels}
        irr = resample_measured(distance, values, s, file=str(path))
        factor = spec.scale * fade_in_factor(s, spec.fade_in)
        irr = {k: v * factor for k, v in irr.items()}
    else:
        raise InputError(f"unknown irregularity specification {irregularities!r}",
                         field="irregularities")

    return TrackTables(
        start=float(s[0]), step=float(step),
        curvature=alignment.curvature(s), cant_angle=alignment.cant_angle(s),
        lateral_alignment=irr["lateral_alignment"], vertical_level=irr["vertical_level"],
        cross_level=irr["cross_level"], gauge_deviation=irr["gauge_deviation"],
        nominal_gauge=float(gauge), rail_centre_distance=float(rail_centre_distance))
