"""Contact table: wheel/rail contact geometry of a wheelset as functions of its lateral shift.

Produced by the contact-geometry pre-processor (``contact.geometry``) from real profiles,
consumed by the time-domain engine (the single-wheelset model and, later, models B and C), as
GENSYS's KPF and SIMPACK's profile tables are. Every array is sampled on the uniform grid
``lateral_displacement`` of the wheelset relative to the track centre line, at zero yaw. Side
index 0 = left, 1 = right.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ContactTable:
    """Tabulated rigid-contact geometry of one wheelset on one track.

    Attributes
    ----------
    lateral_displacement : ndarray, shape (n,)
        Uniform grid of wheelset lateral displacement y, left positive [m].
    rolling_radius : ndarray, shape (n, 2)
        Rolling radius of each wheel at its contact point [m].
    contact_angle : ndarray, shape (n, 2)
        Angle between the contact normal and the track's vertical axis, positive when the normal on
        the wheel leans towards the track centre line (the flange side) [rad].
    wheel_contact_lateral : ndarray, shape (n, 2)
        Lateral coordinate of the contact point in wheelset coordinates, left positive [m].
    rail_contact_lateral : ndarray, shape (n, 2)
        Lateral coordinate of the contact point on each rail in track coordinates, left
        positive [m].
    wheelset_roll : ndarray, shape (n,)
        Rigid-contact roll angle of the wheelset, right-hand positive about x [rad].
    wheelset_vertical : ndarray, shape (n,)
        Rigid-contact vertical displacement of the wheelset centre, up positive [m].
    curvature_longitudinal : ndarray, shape (n, 2)
        Hertz curvature sum A (rolling direction) at the contact point [1/m].
    curvature_lateral : ndarray, shape (n, 2)
        Hertz curvature sum B (lateral direction) at the contact point [1/m].
    two_point_contact : ndarray of bool, shape (n, 2)
        True where a second, separate contact point exists within the penetration tolerance.
    nominal_rolling_radius : float
        Rolling radius of both wheels at y = 0 [m].
    description : str
        Human-readable provenance (profiles, gauge, inclination, back-to-back spacing).
    """

    lateral_displacement: np.ndarray
    rolling_radius: np.ndarray
    contact_angle: np.ndarray
    wheel_contact_lateral: np.ndarray
    rail_contact_lateral: np.ndarray
    wheelset_roll: np.ndarray
    wheelset_vertical: np.ndarray
    curvature_longitudinal: np.ndarray
    curvature_lateral: np.ndarray
    two_point_contact: np.ndarray
    nominal_rolling_radius: float
    description: str = ""

    @property
    def rolling_radius_difference(self) -> np.ndarray:
        """Left minus right rolling radius, Delta r(y) [m]."""
        return self.rolling_radius[:, 0] - self.rolling_radius[:, 1]
