"""Unit helpers. SI inside; these exist only for file readers and display code.

Every constant converts *to* SI: ``value_in_si = value * MM``.
"""

from __future__ import annotations

import math

MM = 1.0e-3  # [m per mm]
KM_PER_H = 1.0 / 3.6  # [m/s per km/h]
KN = 1.0e3  # [N per kN]
DEG = math.pi / 180.0  # [rad per degree]
GRAVITY = 9.81  # standard gravitational acceleration used throughout EN 14363 work [m/s^2]


def kmh_to_ms(speed_kmh: float) -> float:
    """Convert a speed from km/h to m/s [m/s]."""
    return speed_kmh * KM_PER_H


def ms_to_kmh(speed_ms: float) -> float:
    """Convert a speed from m/s to km/h [km/h]."""
    return speed_ms / KM_PER_H
