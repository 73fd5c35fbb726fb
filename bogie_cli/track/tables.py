"""Track tables: the sampled track the time-domain engine consumes.

Every quantity is sampled on one uniform grid of track distance ``s`` (the curvilinear abscissa
of the track centre line, in the direction of travel). The engine interpolates these arrays
linearly at each body's nominal track position (``s_body = V t + offset_body``), so the grid step
must resolve the shortest irregularity wavelength (see ``bogie_cli.track.irregularities``).

Sign conventions follow ``docs/CONVENTIONS.md``: y to the left, z up; curvature > 0 for a curve
to the left; ``cant_angle`` is the right-hand roll of the track plane about x (left rail up is
positive), so a left curve with normal cant has ``cant_angle < 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Names of the sampled arrays of :class:`TrackTables`, in a fixed order.
TABLE_FIELDS = (
    "curvature",
    "cant_angle",
    "lateral_alignment",
    "vertical_level",
    "cross_level",
    "gauge_deviation",
)


@dataclass(frozen=True)
class TrackTables:
    """Design geometry and irregularities of one track, sampled on a uniform distance grid.

    Attributes
    ----------
    start : float
        Track distance of the first sample [m].
    step : float
        Uniform grid step [m].
    curvature : ndarray, shape (n,)
        Curvature of the design alignment, > 0 for a curve to the left [1/m].
    cant_angle : ndarray, shape (n,)
        Roll of the design track plane, right-hand positive about x (left rail up) [rad].
    lateral_alignment : ndarray, shape (n,)
        Lateral irregularity of the mean rail position, + left [m].
    vertical_level : ndarray, shape (n,)
        Vertical irregularity of the mean rail height, + up [m].
    cross_level : ndarray, shape (n,)
        Cross-level irregularity, left rail height minus right rail height [m].
    gauge_deviation : ndarray, shape (n,)
        Gauge minus nominal gauge, + wider [m].
    nominal_gauge : float
        Nominal track gauge (e.g. 1.435 for standard gauge) [m].
    rail_centre_distance : float
        Distance between rail centres used to convert cant to an angle (1.5 for standard
        gauge) [m].
    """

    start: float
    step: float
    curvature: np.ndarray
    cant_angle: np.ndarray
    lateral_alignment: np.ndarray
    vertical_level: np.ndarray
    cross_level: np.ndarray
    gauge_deviation: np.ndarray
    nominal_gauge: float
    rail_centre_distance: float

    def __post_init__(self) -> None:
        # Programming-error guard (users never build this directly): all arrays on one grid.
        n = np.shape(self.curvature)[0]
        for name in TABLE_FIELDS:
            array = getattr(self, name)
            if np.ndim(array) != 1 or np.shape(array)[0] != n:
                raise ValueError(f"TrackTables.{name} must have shape ({n},)")
        if not self.step > 0.0:
            raise ValueError("TrackTables.step must be positive")
        if n < 2:
            raise ValueError("TrackTables needs at least two samples")

    @property
    def size(self) -> int:
        """Number of samples n [1]."""
        return int(np.shape(self.curvature)[0])

    @property
    def distance(self) -> np.ndarray:
        """Track distance of each sample, ``start + step * arange(n)`` [m]."""
        return self.start + self.step * np.arange(self.size, dtype=float)

    @property
    def length(self) -> float:
        """Distance between the first and the last sample [m]."""
        return self.step * (self.size - 1)

    @property
    def end(self) -> float:
        """Track distance of the last sample [m]."""
        return self.start + self.length

    def sample(self, distance: np.ndarray | float) -> dict[str, np.ndarray]:
        """Interpolate every table linearly at the given track distances (vectorised).

        Distances outside ``[start, end]`` take the value of the nearest end sample (the tables
        are meant to cover the whole run; this is for post-processing and plotting).

        Parameters
        ----------
        distance : array_like
            Track distances to sample at [m].

        Returns
        -------
        dict of str to ndarray
            One array per name in :data:`TABLE_FIELDS`, shaped like ``distance``, in the units
            of the attribute of that name ([1/m], [rad] or [m]).
        """
        s = np.asarray(distance, dtype=float)
        position = np.clip((s - self.start) / self.step, 0.0, self.size - 1.0)
        index = np.minimum(position.astype(np.int64), self.size - 2)
        weight = position - index
        out = {}
        for name in TABLE_FIELDS:
            array = getattr(self, name)
            out[name] = (1.0 - weight) * array[index] + weight * array[index + 1]
        return out

    def radius_at(self, distance: np.ndarray | float) -> np.ndarray:
        """Signed radius of the design alignment, ``1 / curvature`` (inf on tangent track).

        Parameters
        ----------
        distance : array_like
            Track distances to sample at [m].

        Returns
        -------
        ndarray
            Radius, positive for a curve to the left, negative to the right, ``inf`` where the
            interpolated curvature is zero [m].
        """
        kappa = self.sample(distance)["curvature"]
        with np.errstate(divide="ignore"):
            radius = np.where(kappa != 0.0, 1.0 / np.where(kappa != 0.0, kappa, 1.0), np.inf)
        return radius

    def rail_irregularities(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-rail irregularities from the track-centre channels (side 0 = left, 1 = right).

        ``lateral[:, 0] = lateral_alignment + gauge_deviation / 2`` (left rail moves left when
        the gauge widens), ``lateral[:, 1] = lateral_alignment - gauge_deviation / 2``,
        ``vertical[:, 0] = vertical_level + cross_level / 2``,
        ``vertical[:, 1] = vertical_level - cross_level / 2``.

        Returns
        -------
        lateral : ndarray, shape (n, 2)
            Lateral rail displacement, + left [m].
        vertical : ndarray, shape (n, 2)
            Vertical rail displacement, + up [m].
        """
        half_gauge = 0.5 * self.gauge_deviation
        half_cross = 0.5 * self.cross_level
        lateral = np.column_stack((self.lateral_alignment + half_gauge,
                                   self.lateral_alignment - half_gauge))
        vertical = np.column_stack((self.vertical_level + half_cross,
                                    self.vertical_level - half_cross))
        return lateral, vertical
