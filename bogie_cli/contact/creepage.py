"""Creepages at a wheel/rail contact from the wheelset motion (thesis Eq. 15, 24 and 26).

The creepages are the velocity of the wheel's material point at the contact relative to the
rail's, divided by the reference speed V and resolved in the rail's contact frame
(thesis Eq. 15):

    nu_xi  = (v_w - v_r) . t1 / V,   nu_eta = (v_w - v_r) . t2 / V,
    phi    = (omega_w - omega_r) . n / V,

with ``t1`` along the rail (forward), ``n`` the rail's outward unit normal and
``t2 = n x t1`` (to the left in the tangent plane). The rail is fixed in space (``v_r = 0``,
``omega_r = 0``). The wheel point's velocity is that of thesis Eq. 24, written here as the rigid
body formula ``v_w = v_frame(c) + dR/dt + omega_rel x (c - R)`` (Eq. 24 is this cross product
written out with the contact point's lateral position a_k and the rolling radius r_k). The
wheelset's coordinates are relative to a track frame moving at the speed V along the track
centre line and turning with it at ``V kappa`` about z (curvature kappa, positive to the left):
a point fixed in that frame at ``c`` moves at ``V x + V kappa z x c``. The wheelset's angular
velocity relative to the frame follows from the rates of the Euler angles of thesis Eq. 21
(yaw psi about z, then roll phi about the new x, then pitch theta about the new y):

    omega_rel = psi' z + phi' Rz(psi) x + theta' Rz(psi) Rx(phi) y,

whose projection on the contact normal is the spin of thesis Eq. 26. ``theta'`` here is the
*total* spin rate of the axle (nominal ``V/r0`` plus its perturbation).

Sign convention: creepage is the slip of the wheel over the rail, so the creep forces on the
wheel from :func:`bogie_cli.contact.fastsim.fastsim_forces_nb` oppose it (``F = -f11 nu`` for
small creepages).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["creepages_nb", "creepages"]


@njit(cache=True)
def creepages_nb(point, normal, centre, centre_velocity, yaw, roll, yaw_rate, roll_rate,
                 spin_rate, speed, curvature):
    """Longitudinal, lateral and spin creepage at one contact (numba kernel).

    Parameters
    ----------
    point : ndarray, shape (3,)
        Contact point in the track frame (x forward, y left, z up) [m].
    normal : ndarray, shape (3,)
        Unit outward normal of the rail at the contact, track frame [-].
    centre : ndarray, shape (3,)
        Wheelset centre ``R`` in the track frame [m].
    centre_velocity : ndarray, shape (3,)
        ``dR/dt`` relative to the track frame [m/s].
    yaw : float
        Yaw angle psi [rad].
    roll : float
        Roll angle phi [rad].
    yaw_rate : float
        d psi/dt relative to the track frame [rad/s].
    roll_rate : float
        d phi/dt [rad/s].
    spin_rate : float
        Total pitch rate of the axle d theta/dt, about V/r0 when rolling forward [rad/s].
    speed : float
        Reference speed V of the track frame [m/s].
    curvature : float
        Track curvature at the wheelset, positive to the left [1/m].

    Returns
    -------
    tuple of float
        ``(nu_xi [-], nu_eta [-], phi [1/m])``.
    """
    cs = math.cos(yaw)
    ss = math.sin(yaw)
    cf = math.cos(roll)
    sf = math.sin(roll)
    omega_frame = speed * curvature
    # omega_rel = yaw' z + roll' Rz x + theta' Rz Rx y  (angular velocity of the Eq. 21 angles)
    wx = roll_rate * cs - spin_rate * ss * cf
    wy = roll_rate * ss + spin_rate * cs * cf
    wz = yaw_rate + spin_rate * sf
    rx = point[0] - centre[0]
    ry = point[1] - centre[1]
    rz = point[2] - centre[2]
    # Frame velocity at the point: V x + Omega z x c  (Omega z x c = (-Omega c_y, Omega c_x, 0)).
    vx = speed - omega_frame * point[1] + centre_velocity[0] + (wy * rz - wz * ry)
    vy = omega_frame * point[0] + centre_velocity[1] + (wz * rx - wx * rz)
    vz = centre_velocity[2] + (wx * ry - wy * rx)
    # Rail frame: t1 = x (straight rail at the contact, rail not rotated about z), t2 = n x t1.
    nx = normal[0]
    ny = normal[1]
    nz = normal[2]
    t2x = 0.0
    t2y = nz
    t2z = -ny
    # t1 orthogonal to n within the plane containing x: remove the normal component of x.
    t1x = 1.0 - nx * nx
    t1y = -nx * ny
    t1z = -nx * nz
    norm1 = math.sqrt(t1x * t1x + t1y * t1y + t1z * t1z)
    t1x /= norm1
    t1y /= norm1
    t1z /= norm1
    norm2 = math.sqrt(t2y * t2y + t2z * t2z)
    t2y /= norm2
    t2z /= norm2
    nu_xi = (vx * t1x + vy * t1y + vz * t1z) / speed
    nu_eta = (vx * t2x + vy * t2y + vz * t2z) / speed
    spin = (wx * nx + wy * ny + (wz + omega_frame) * nz) / speed
    return nu_xi, nu_eta, spin


def creepages(point, normal, centre, centre_velocity, yaw, roll, yaw_rate, roll_rate,
              spin_rate, speed, curvature=0.0):
    """Creepages for many contacts (numpy front end of :func:`creepages_nb`).

    Parameters
    ----------
    point, normal, centre, centre_velocity : array_like, shape (..., 3)
        As in :func:`creepages_nb` [m], [-], [m], [m/s].
    yaw, roll : array_like, shape (...)
        Wheelset angles [rad].
    yaw_rate, roll_rate, spin_rate : array_like, shape (...)
        Angular rates; ``spin_rate`` is the total axle pitch rate [rad/s].
    speed : float or array_like
        Reference speed V [m/s].
    curvature : float or array_like
        Track curvature, positive to the left [1/m].

    Returns
    -------
    tuple of ndarray
        ``(nu_xi [-], nu_eta [-], phi [1/m])``, shape (...).
    """
    p = np.asarray(point, dtype=float)
    shape = p.shape[:-1]
    arrays3 = [np.broadcast_to(np.asarray(a, dtype=float), shape + (3,)).reshape(-1, 3)
               for a in (point, normal, centre, centre_velocity)]
    scalars = [np.broadcast_to(np.asarray(a, dtype=float), shape).ravel()
               for a in (yaw, roll, yaw_rate, roll_rate, spin_rate, speed, curvature)]
    out = np.empty((arrays3[0].shape[0], 3))
    _creepages_many(*arrays3, *scalars, out)
    return tuple(out[:, i].reshape(shape) for i in range(3))


@njit(cache=True)
def _creepages_many(point, normal, centre, velocity, yaw, roll, yaw_rate, roll_rate, spin_rate,
                    speed, curvature, out):
    for i in range(point.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = creepages_nb(
            point[i], normal[i], centre[i], velocity[i], yaw[i], roll[i], yaw_rate[i],
            roll_rate[i], spin_rate[i], speed[i], curvature[i])
