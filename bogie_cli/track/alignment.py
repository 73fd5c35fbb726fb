"""Design alignment of a track as functions of distance: tangents, circular curves, clothoids.

A track is a list of sections. A :class:`Transition` is a clothoid between its neighbours: the
curvature and the cant superelevation both vary linearly with distance from the values at the end
of the previous section to the values at the start of the next one (zero where there is no
neighbour), as in practice (linear cant ramp on a clothoid). A transition between two curves of
opposite hand gives the reverse ("S") curve. Two transitions side by side are ambiguous and
rejected.

Cant is given as the superelevation ``cant`` [m] of the outer rail over the rail-centre distance
``b``; with the conventions of ``docs/CONVENTIONS.md`` the track-plane roll is
``cant_angle = arcsin(e / b)`` with ``e`` the height of the left rail above the right one, so
``e = -cant`` in a left curve and ``e = +cant`` in a right curve.

Outside the defined sections the track continues as tangent without cant, which is only allowed
where the alignment ends (or starts) with zero curvature and zero cant;
:meth:`Alignment.check_covers` raises :class:`~bogie_cli.errors.InputError` otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bogie_cli.errors import InputError
from bogie_cli.units import GRAVITY

#: Standard rail-centre distance for 1435 mm gauge, used to turn cant into an angle [m].
STANDARD_RAIL_CENTRE_DISTANCE = 1.5


@dataclass(frozen=True)
class Tangent:
    """Straight track without cant.

    Parameters
    ----------
    length : float
        Section length [m].
    """

    length: float


@dataclass(frozen=True)
class Curve:
    """Circular curve with constant cant.

    Parameters
    ----------
    radius : float
        Curve radius, positive [m].
    length : float
        Section length [m].
    cant : float
        Superelevation of the outer rail, positive for normal cant [m].
    direction : str
        ``"left"`` or ``"right"``, the side of the curve centre seen in the direction of travel
        [-].
    """

    radius: float
    length: float
    cant: float = 0.0
    direction: str = "left"


@dataclass(frozen=True)
class Transition:
    """Clothoid with a linear cant ramp between the neighbouring sections.

    Parameters
    ----------
    length : float
        Section length [m].
    """

    length: float


Section = Tangent | Curve | Transition


def _positive(value: float, field: str, what: str) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise InputError(f"{what} must be a finite positive number, got {value!r}", field=field)
    return value


def tangent(length: float) -> Tangent:
    """Straight track section.

    Parameters
    ----------
    length : float
        Section length, > 0 [m].
    """
    return Tangent(_positive(length, "length", "tangent length [m]"))


def curve(radius: float, length: float, cant: float = 0.0, direction: str = "left") -> Curve:
    """Circular curve section.

    Parameters
    ----------
    radius : float
        Curve radius, > 0 [m].
    length : float
        Section length, > 0 [m].
    cant : float
        Superelevation of the outer rail (positive = normal cant) [m].
    direction : str
        ``"left"`` or ``"right"`` [-].
    """
    radius = _positive(radius, "radius", "curve radius [m]")
    length = _positive(length, "length", "curve length [m]")
    cant = float(cant)
    if not np.isfinite(cant):
        raise InputError(f"cant [m] must be finite, got {cant!r}", field="cant")
    if direction not in ("left", "right"):
        raise InputError(f"direction must be 'left' or 'right', got {direction!r}",
                         field="direction")
    return Curve(radius, length, cant, direction)


def transition(length: float) -> Transition:
    """Clothoid transition section between its neighbours.

    Parameters
    ----------
    length : float
        Section length, > 0 [m].
    """
    return Transition(_positive(length, "length", "transition length [m]"))


# 24-point Gauss-Legendre rule on [0, 1]; exact for polynomials of degree 47, so the plan
# coordinates of a clothoid (cos/sin of a quadratic phase) are accurate to round-off for any
# heading change met in practice.
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(24)
_GL_NODES = 0.5 * (_GL_NODES + 1.0)
_GL_WEIGHTS = 0.5 * _GL_WEIGHTS


@dataclass(frozen=True)
class Alignment:
    """Resolved alignment: piecewise-linear curvature and superelevation along distance.

    Built by :func:`resolve_alignment`; every method is vectorised over distance.

    Attributes
    ----------
    boundaries : ndarray, shape (m + 1,)
        Track distance of the start of each of the m segments and of the end of the last [m].
    curvature_start, curvature_end : ndarray, shape (m,)
        Curvature at the start and end of each segment, > 0 to the left [1/m].
    superelevation_start, superelevation_end : ndarray, shape (m,)
        Height of the left rail above the right rail at the start and end of each segment [m].
    heading_start : ndarray, shape (m,)
        Heading of the centre line at the start of each segment, relative to the first [rad].
    x_start, y_start : ndarray, shape (m,)
        Plan coordinates of the start of each segment, first tangent along +x [m].
    rail_centre_distance : float
        Distance between rail centres [m].
    """

    boundaries: np.ndarray
    curvature_start: np.ndarray
    curvature_end: np.ndarray
    superelevation_start: np.ndarray
    superelevation_end: np.ndarray
    heading_start: np.ndarray
    x_start: np.ndarray
    y_start: np.ndarray
    rail_centre_distance: float

    @property
    def begin(self) -> float:
        """Track distance where the first section starts [m]."""
        return float(self.boundaries[0])

    @property
    def end(self) -> float:
        """Track distance where the last section ends [m]."""
        return float(self.boundaries[-1])

    def _locate(self, distance):
        s = np.asarray(distance, dtype=float)
        index = np.clip(np.searchsorted(self.boundaries, s, side="right") - 1,
                        0, self.curvature_start.size - 1)
        seg_length = self.boundaries[index + 1] - self.boundaries[index]
        t = s - self.boundaries[index]
        before = s < self.boundaries[0]
        after = s > self.boundaries[-1]
        return s, index, seg_length, t, before, after

    def check_covers(self, first: float, last: float) -> None:
        """Raise unless the alignment is defined (or continues as tangent) on [first, last].

        Parameters
        ----------
        first, last : float
            Track distance range the run needs [m].
        """
        eps = 1e-9 * max(1.0, abs(self.end))
        if last > self.end + eps and (self.curvature_end[-1] != 0.0
                                       or self.superelevation_end[-1] != 0.0):
            raise InputError(
                f"the run needs the track up to s = {last:.3f} m but the sections end at "
                f"s = {self.end:.3f} m on a curve or with cant; add a transition and a tangent "
                "at the end (the track may only continue as tangent past its last section)",
                field="sections")
        if first < self.begin - eps and (self.curvature_start[0] != 0.0
                                          or self.superelevation_start[0] != 0.0):
            raise InputError(
                f"the run needs the track from s = {first:.3f} m but the sections start at "
                f"s = {self.begin:.3f} m on a curve or with cant; start with a tangent",
                field="sections")

    def curvature(self, distance: np.ndarray | float) -> np.ndarray:
        """Curvature of the centre line, > 0 to the left (0 beyond the sections) [1/m].

        Parameters
        ----------
        distance : array_like
            Track distances [m].
        """
        return self._ramp(self.curvature_start, self.curvature_end, distance)

    def superelevation(self, distance: np.ndarray | float) -> np.ndarray:
        """Height of the left rail above the right rail from cant (0 beyond the sections) [m].

        Parameters
        ----------
        distance : array_like
            Track distances [m].
        """
        return self._ramp(self.superelevation_start, self.superelevation_end, distance)

    def _ramp(self, start: np.ndarray, end: np.ndarray, distance) -> np.ndarray:
        """Per-section linear ramp from ``start`` to ``end``, 0 beyond the sections."""
        _, i, length, t, before, after = self._locate(distance)
        value = start[i] + (end[i] - start[i]) * np.clip(t / length, 0.0, 1.0)
        return np.where(before | after, 0.0, value)

    def cant_angle(self, distance: np.ndarray | float) -> np.ndarray:
        """Roll of the track plane, right-hand positive (left rail up), ``arcsin(e / b)`` [rad].

        Parameters
        ----------
        distance : array_like
            Track distances [m].
        """
        return np.arcsin(self.superelevation(distance) / self.rail_centre_distance)

    def heading(self, distance: np.ndarray | float) -> np.ndarray:
        """Heading of the centre line relative to the first section, ``integral of kappa`` [rad].

        Parameters
        ----------
        distance : array_like
            Track distances [m].
        """
        s, i, L, t, before, after = self._locate(distance)
        t = np.clip(t, 0.0, L)
        k0, k1 = self.curvature_start[i], self.curvature_end[i]
        return self.heading_start[i] + k0 * t + (k1 - k0) * t * t / (2.0 * L)

    def lateral_offset_small_angle(self, distance: np.ndarray | float) -> np.ndarray:
        """Small-angle lateral offset from the first tangent, ``double integral of kappa`` [m].

        This is the versine-type offset used in alignment design (e.g. ``L^2 / (6 R)`` at the
        end of a clothoid of length L to radius R that starts on a tangent); exact plan
        coordinates are given by :meth:`plan_coordinates`.

        Parameters
        ----------
        distance : array_like
            Track distances [m].
        """
        s = np.asarray(distance, dtype=float)
        # Offset at each segment start, accumulated with the exact cubic of each segment.
        L_all = np.diff(self.boundaries)
        inc = (self.heading_start * L_all + self.curvature_start * L_all**2 / 2.0
               + (self.curvature_end - self.curvature_start) * L_all**2 / 6.0)
        offset_start = np.concatenate(([0.0], np.cumsum(inc)[:-1]))
        _, i, L, t, before, after = self._locate(s)
        tc = np.clip(t, 0.0, L)
        k0, k1 = self.curvature_start[i], self.curvature_end[i]
        y = (offset_start[i] + self.heading_start[i] * tc + k0 * tc**2 / 2.0
             + (k1 - k0) * tc**3 / (6.0 * L))
        # Straight continuation outside the sections.
        theta = self.heading(s)
        return y + theta * (t - tc)

    def plan_coordinates(self, distance: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Exact plan coordinates (x, y) of the centre line; first tangent along +x from (0, 0).

        Curves use the closed-form arc, clothoids a 24-point Gauss-Legendre rule of
        ``(cos theta, sin theta)`` with the exact quadratic heading.

        Parameters
        ----------
        distance : array_like
            Track distances [m].

        Returns
        -------
        tuple of ndarray
            x and y [m].
        """
        s, i, L, t, before, after = self._locate(distance)
        tc = np.clip(t, 0.0, L)
        dx, dy = _segment_chord(self.heading_start[i], self.curvature_start[i],
                                self.curvature_end[i], L, tc)
        theta = self.heading(s)
        x = self.x_start[i] + dx + np.cos(theta) * (t - tc)
        y = self.y_start[i] + dy + np.sin(theta) * (t - tc)
        return x, y


def _segment_chord(theta0, k0, k1, L, t):
    """Chord (dx, dy) from a segment start to distance t along it [m] (vectorised)."""
    theta0, k0, k1, L, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                                 for a in (theta0, k0, k1, L, t)))
    tau = t[..., None] * _GL_NODES
    phase = theta0[..., None] + k0[..., None] * tau + ((k1 - k0) / (2.0 * L))[..., None] * tau**2
    dx = t * (np.cos(phase) @ _GL_WEIGHTS)
    dy = t * (np.sin(phase) @ _GL_WEIGHTS)
    # Constant curvature: closed-form arc (exact for any length); kappa t -> 0 gives a line.
    arc = (k0 == k1) & (np.abs(k0 * t) > 1e-6)
    if np.any(arc):
        k = np.where(arc, k0, 1.0)
        dx = np.where(arc, (np.sin(theta0 + k * t) - np.sin(theta0)) / k, dx)
        dy = np.where(arc, (np.cos(theta0) - np.cos(theta0 + k * t)) / k, dy)
    return dx, dy


def _end_values(section: Section, b: float, index: int) -> tuple[float, float]:
    """Curvature [1/m] and left-rail-up superelevation [m] of a tangent or curve."""
    if isinstance(section, Tangent):
        return 0.0, 0.0
    if abs(section.cant) >= b:
        raise InputError(
            f"cant {section.cant} m must be smaller than the rail-centre distance {b} m",
            field=f"sections.{index}.cant")
    sign = 1.0 if section.direction == "left" else -1.0
    return sign / section.radius, -sign * section.cant


def resolve_alignment(sections: list[Section], rail_centre_distance: float = 1.5,
                      start: float = 0.0) -> Alignment:
    """Turn a list of sections into a piecewise-linear :class:`Alignment`.

    Parameters
    ----------
    sections : list of Tangent, Curve or Transition
        The sections in the direction of travel.
    rail_centre_distance : float
        Distance between rail centres used for cant, 1.5 for standard gauge [m].
    start : float
        Track distance where the first section starts [m].

    Returns
    -------
    Alignment
        The resolved alignment.
    """
    b = _positive(rail_centre_distance, "rail_centre_distance", "rail_centre_distance [m]")
    if len(sections) == 0:
        raise InputError("the track needs at least one section", field="sections")
    for k, sec in enumerate(sections):
        if not isinstance(sec, Tangent | Curve | Transition):
            raise InputError(f"unknown section {sec!r}", field=f"sections.{k}")
        _positive(sec.length, f"sections.{k}.length", "section length [m]")
        if isinstance(sec, Curve):
            _positive(sec.radius, f"sections.{k}.radius", "curve radius [m]")
            if sec.direction not in ("left", "right"):
                raise InputError("direction must be 'left' or 'right'",
                                 field=f"sections.{k}.direction")
    n = len(sections)
    k0 = np.zeros(n)
    k1 = np.zeros(n)
    e0 = np.zeros(n)
    e1 = np.zeros(n)
    for k, sec in enumerate(sections):
        if isinstance(sec, Transition):
            prev = sections[k - 1] if k > 0 else None
            nxt = sections[k + 1] if k + 1 < n else None
            if isinstance(prev, Transition) or isinstance(nxt, Transition):
                raise InputError(
                    "two transitions side by side: a transition joins the tangent or curve "
                    "before it to the one after it; merge them or put a section between",
                    field=f"sections.{k}")
            k0[k], e0[k] = (0.0, 0.0) if prev is None else _end_values(prev, b, k - 1)
            k1[k], e1[k] = (0.0, 0.0) if nxt is None else _end_values(nxt, b, k + 1)
        else:
            k0[k], e0[k] = _end_values(sec, b, k)
            k1[k], e1[k] = k0[k], e0[k]
    lengths = np.array([float(sec.length) for sec in sections])
    boundaries = float(start) + np.concatenate(([0.0], np.cumsum(lengths)))
    heading = np.concatenate(([0.0], np.cumsum(lengths * (k0 + k1) / 2.0)))[:-1]
    dx, dy = _segment_chord(heading, k0, k1, lengths, lengths)
    x_start = np.concatenate(([0.0], np.cumsum(dx)))[:-1]
    y_start = np.concatenate(([0.0], np.cumsum(dy)))[:-1]
    return Alignment(boundaries, k0, k1, e0, e1, heading, x_start, y_start, b)


def equilibrium_cant(speed: np.ndarray | float, radius: np.ndarray | float,
                     rail_centre_distance: float = STANDARD_RAIL_CENTRE_DISTANCE,
                     gravity: float = GRAVITY) -> np.ndarray:
    """Cant that balances the centripetal acceleration, ``b V^2 / (g R)`` (railway practice).

    This is the small-angle form of EN 13803 practice, ``11.8 V^2 / R`` with V in km/h, R in m
    and the result in mm for b = 1.5 m.

    Parameters
    ----------
    speed : array_like
        Vehicle speed [m/s].
    radius : array_like
        Curve radius, > 0 [m].
    rail_centre_distance : float
        Distance between rail centres [m].
    gravity : float
        Gravitational acceleration [m/s^2].
    """
    return rail_centre_distance * np.asarray(speed, float) ** 2 / (gravity
                                                                   * np.asarray(radius, float))


def cant_deficiency(speed: np.ndarray | float, radius: np.ndarray | float,
                    cant: np.ndarray | float,
                    rail_centre_distance: float = STANDARD_RAIL_CENTRE_DISTANCE,
                    gravity: float = GRAVITY) -> np.ndarray:
    """Cant deficiency ``I = b V^2 / (g R) - D`` (negative: cant excess) [m].

    Parameters
    ----------
    speed : array_like
        Vehicle speed [m/s].
    radius : array_like
        Curve radius, > 0 [m].
    cant : array_like
        Applied cant D (superelevation of the outer rail) [m].
    rail_centre_distance : float
        Distance between rail centres [m].
    gravity : float
        Gravitational acceleration [m/s^2].
    """
    return equilibrium_cant(speed, radius, rail_centre_distance, gravity) - np.asarray(cant,
                                                                                      float)


def balancing_speed(radius: np.ndarray | float, cant: np.ndarray | float,
                    rail_centre_distance: float = STANDARD_RAIL_CENTRE_DISTANCE,
                    gravity: float = GRAVITY) -> np.ndarray:
    """Speed with zero cant deficiency, ``sqrt(g R D / b)`` [m/s].

    Parameters
    ----------
    radius : array_like
        Curve radius, > 0 [m].
    cant : array_like
        Applied cant D, >= 0 [m].
    rail_centre_distance : float
        Distance between rail centres [m].
    gravity : float
        Gravitational acceleration [m/s^2].
    """
    return np.sqrt(gravity * np.asarray(radius, float) * np.asarray(cant, float)
                   / rail_centre_distance)


def track_plane_lateral_acceleration(speed: np.ndarray | float, curvature: np.ndarray | float,
                                     cant_angle: np.ndarray | float,
                                     gravity: float = GRAVITY) -> np.ndarray:
    """Lateral pseudo-acceleration felt in the track plane, ``-V^2 kappa cos(phi) - g sin(phi)``.

    Sign convention of ``docs/CONVENTIONS.md``: + to the left. In a left curve with normal cant
    it is negative (outwards) above the balancing speed (cant deficiency) and positive below it
    (cant excess).

    Parameters
    ----------
    speed : array_like
        Vehicle speed [m/s].
    curvature : array_like
        Track curvature, > 0 to the left [1/m].
    cant_angle : array_like
        Track-plane roll, right-hand positive [rad].
    gravity : float
        Gravitational acceleration [m/s^2].
    """
    v = np.asarray(speed, float)
    phi = np.asarray(cant_angle, float)
    return -(v**2) * np.asarray(curvature, float) * np.cos(phi) - gravity * np.sin(phi)
