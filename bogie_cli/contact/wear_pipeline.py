"""Wear post-processor core (thesis Sect. 3.3.4, Fig. 6): arrays of wheelset motion in, contact
quantities out. No file access here; the wear indices (thesis Eq. 13, 16) are computed from
these arrays with :mod:`post.wear` in :mod:`bogie_cli.wear_postprocessor` (``contact`` may not
import ``post``).

For every stored sample and every wheel: the ECF-A contact search (:mod:`contact.ecfa`, previous
solution as the initial guess; each side with its own wheel and rail profiles, the rails moved,
rolled and curved by the track quantities, :func:`rail_offsets`), the creepages (thesis Eq. 15,
24, 26; :mod:`contact.creepage`), the normal force from the penetration by Hertz
(:mod:`contact.hertz`, approach-force law with the curvatures at the contact point), the creep
forces by FASTSIM (:mod:`contact.fastsim`), the energy dissipation per contact (thesis Eq. 14).

Wheelsets simulated without vertical and roll freedom (model A) are first put in rigid contact
on the real profiles by :func:`place_rigid_wheelset` (one compiled pass over the samples, warm
started, through the tread-flange jump); its contact records are those of the pipeline.
:func:`rigid_contact_states` is the former whole-history Newton, kept as the reference of the
tests and of ``bench/wear_postprocessor.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from bogie_cli.contact.creepage import creepages_nb
from bogie_cli.contact.ecfa import (
    MAX_CONTACTS,
    RAIL_STATE,
    RECORD,
    ContactSearchSettings,
    ProfileSpline,
    TrackGeometry,
    _station_gap_yawed_nb,
    newton_contact_nb,
    rotation_matrix_nb,
    scan_seeds_nb,
    search_wheelset_history,
    wheel_contacts_nb,
)
from bogie_cli.contact.fastsim import (
    BOUND_PARABOLIC,
    SCHEME_STRIPS_RICHARDSON,
    fastsim_forces_nb,
)
from bogie_cli.contact.hertz import _axis_ratio_nb, elliptic_integrals_nb
from bogie_cli.contact.kalker import KALKER_TABLE_E3
from bogie_cli.errors import InputError

__all__ = [
    "STATE_QUANTITIES",
    "TRACK_QUANTITIES",
    "WearSettings",
    "WearPipelineResult",
    "RigidPlacement",
    "rail_offsets",
    "place_rigid_wheelset",
    "rigid_contact_states",
    "run_wear_pipeline",
]

#: Order of the wheelset states (columns of ``states``) as stored by the engine.
STATE_QUANTITIES = (
    "longitudinal_displacement",
    "lateral_displacement",
    "vertical_displacement",
    "yaw_angle",
    "roll_angle",
    "pitch_angle",
    "longitudinal_velocity",
    "lateral_velocity",
    "vertical_velocity",
    "yaw_rate",
    "roll_rate",
    "pitch_rate",
)
#: Order of the track quantities (columns of ``track``) at each wheelset.
TRACK_QUANTITIES = (
    "lateral_alignment",
    "vertical_level",
    "cross_level",
    "gauge_deviation",
    "curvature",
    "cant_angle",
)


@dataclass(frozen=True)
class WearSettings:
    """Material, friction and discretisation of the post-processor.

    Attributes
    ----------
    friction : float
        Coefficient of friction mu [-].
    shear_modulus : float
        Combined shear modulus G (82 GPa in the Manchester benchmark) [Pa].
    poisson_ratio : float
        Poisson's ratio nu [-].
    wear_coefficient : float
        Archard wear coefficient k (default as ``post.wear.DEFAULT_WEAR_COEFFICIENT``) [-].
    hardness : float
        Hardness H of the softer material (default as ``post.wear.DEFAULT_HARDNESS``) [Pa].
    grid : tuple of int
        FASTSIM discretisation (nx, ny) of the ``strips_richardson`` scheme (strips with nx and
        2 nx elements, extrapolated; :mod:`bogie_cli.contact.fastsim`); ``(0, 0)``, the
        default, adapts it to each contact's a/b (within 1 % of a fine-grid FASTSIM for
        0.2 <= a/b <= 5; the former 20 x 20 strips were 2.5-3.8 % off with spin) [-].
    search : ContactSearchSettings
        Numerical settings of the contact search.
    warm_start : bool
        Previous solution as initial guess (thesis Fig. 6) [-].
    """

    friction: float = 0.3
    shear_modulus: float = 82.0e9
    poisson_ratio: float = 0.28
    wear_coefficient: float = 1.0e-4
    hardness: float = 2.6e9
    grid: tuple = (0, 0)
    search: ContactSearchSettings = field(default_factory=ContactSearchSettings)
    warm_start: bool = True

    def check(self) -> None:
        """Raise :class:`InputError` for non-physical settings."""
        checks = (
            (self.friction, "friction", 0.0, 2.0),
            (self.shear_modulus, "shear_modulus", 1.0e6, 1.0e13),
            (self.poisson_ratio, "poisson_ratio", 0.0, 0.5),
            (self.wear_coefficient, "wear_coefficient", 0.0, 1.0),
            (self.hardness, "hardness", 1.0e6, 1.0e12),
        )
        for value, name, lo, hi in checks:
            if not (math.isfinite(value) and lo <= value <= hi):
                raise InputError(f"{name} must be between {lo:g} and {hi:g} (SI units), got "
                                 f"{value!r}", field=name)
        nx, ny = self.grid
        if (int(nx), int(ny)) != (0, 0) and not (2 <= int(nx) <= 400 and 2 <= int(ny) <= 400):
            raise InputError(f"FASTSIM grid must be 0 0 (adapted to a/b) or two integers "
                             f"between 2 and 400, got {self.grid!r}", field="grid")


@dataclass
class WearPipelineResult:
    """Contact and wear quantities; per-contact arrays have shape (n, n_wheelsets, 2, 2).

    Axis 2 is the side (0 left, 1 right), axis 3 the contact on that wheel (0 tread side,
    1 second contact, e.g. flange). Attribute ``arrays`` maps a name to ``(array, units,
    description)``; ``metrics`` maps a metric name to ``(value, units, method)``.
    """

    arrays: dict
    metrics: dict
    newton_solves: int
    contact_solutions: int


def rail_offsets(track: np.ndarray, geometry: TrackGeometry,
                 right: TrackGeometry | None = None) -> np.ndarray:
    """Rail state of each wheel's side frame from the track irregularities and curvature.

    The wheelset coordinates are relative to the design track frame; the irregularities move the
    rails: left rail lateral ``+ alignment + gauge_deviation/2``, right rail (mirrored side
    frame) ``- alignment + gauge_deviation/2``; heights ``level +- cross_level/2``. These
    displacements are those of each rail's reference point, the point the centred wheelset
    touches (:meth:`TrackGeometry.rail_contact_point`), so gauge and cross level are measured
    between the rail contact points.

    Cross level also rolls the rail heads with the sleepers: by the cross-level angle
    ``asin(cross_level / d)``, ``d`` the lateral distance between the two rail contact points
    (right-hand about x, left rail up for positive cross level, as ``cant_angle`` in
    docs/CONVENTIONS.md). Each rail head turns by that angle about its reference point; in the
    side frames this is an inclination change of ``+angle`` on the left and ``-angle`` on the
    right (mirrored frame). A track rolled rigidly with the wheelset therefore gives the
    contact of the unrolled case (tests/unit/test_ecfa_sides.py).

    Plan curvature: each rail is a curve of curvature ``kappa / (1 - sigma kappa a)`` (``a``
    the rail's lateral distance from the track centre line, ``sigma`` +1 left, -1 right),
    ``sigma`` times that in the side frame; see :mod:`bogie_cli.contact.ecfa` for the size of
    the effect.

    Parameters
    ----------
    track : ndarray, shape (n, 6)
        Columns of :data:`TRACK_QUANTITIES` [m, m, m, m, 1/m, rad].
    geometry : TrackGeometry
        Nominal placement of the left side (of both unless ``right`` is given) [m].
    right : TrackGeometry, optional
        Nominal placement of the right side [m].

    Returns
    -------
    ndarray, shape (n, 2, 4)
        Per side, columns :data:`bogie_cli.contact.ecfa.RAIL_STATE`: rail profile origin
        (lateral, vertical) [m], rail roll [rad], plan curvature [1/m], in the side frame.
    """
    track = np.asarray(track, dtype=float)
    sides = (geometry, right if right is not None else geometry)
    pivots = [g.rail_contact_point() for g in sides]
    out = np.empty((track.shape[0], 2, len(RAIL_STATE)))
    align, level, cross, gauge = track[:, 0], track[:, 1], track[:, 2], track[:, 3]
    kappa = track[:, 4]
    out[:, 0, 0] = sides[0].rail_lateral + align + 0.5 * gauge
    out[:, 1, 0] = sides[1].rail_lateral - align + 0.5 * gauge
    out[:, 0, 1] = sides[0].rail_vertical + level + 0.5 * cross
    out[:, 1, 1] = sides[1].rail_vertical + level - 0.5 * cross
    distance = pivots[0][0] + pivots[1][0]
    angle = np.arcsin(np.clip(cross / distance, -1.0, 1.0))
    for side, sign in ((0, 1.0), (1, -1.0)):
        roll = sign * angle
        # Turn the origin about the (displaced) pivot: o' = o + (Rx(roll) - I)(o - p), with
        # cos - 1 = -2 sin^2(roll/2) (no cancellation); zero roll leaves o bit for bit.
        dy = sides[side].rail_lateral - pivots[side][0]
        dz = sides[side].rail_vertical - pivots[side][1]
        cm1 = -2.0 * np.sin(0.5 * roll) ** 2
        sn = np.sin(roll)
        out[:, side, 0] += cm1 * dy - sn * dz
        out[:, side, 1] += sn * dy + cm1 * dz
        out[:, side, 2] = roll
        out[:, side, 3] = sign * kappa / (1.0 - sign * kappa * pivots[side][0])
    return out


@njit(cache=True)
def _hertz_shape_nb(curvature_x, curvature_y):
    """Axis ratio and elliptic integrals of a Hertz contact, the costly part of
    :func:`bogie_cli.contact.hertz.hertz_contact_nb` (a bisection), which depends on the
    curvatures only: ``(k, K, (K - E) / m)`` [-]."""
    if curvature_x <= curvature_y:
        k = _axis_ratio_nb(curvature_x, curvature_y)
    else:
        k = _axis_ratio_nb(curvature_y, curvature_x)
    if k >= 1.0:
        return k, 0.5 * math.pi, 0.25 * math.pi
    big_k, _, k_minus_e = elliptic_integrals_nb(k)
    m = (1.0 - k) * (1.0 + k)
    return k, big_k, k_minus_e / m


@njit(cache=True)
def _hertz_from_shape_nb(curvature_x, curvature_y, normal_force, combined_modulus, k, big_k,
                         kme_over_m):
    """``(a, b, delta)`` of :func:`bogie_cli.contact.hertz.hertz_contact_nb` from
    :func:`_hertz_shape_nb`, with its arithmetic (bit for bit: tests/unit/
    test_ecfa_pipeline.py), so that the stiffness and the semi-axes of one contact share one
    bisection [m, m, m]."""
    curv_long = curvature_x if curvature_x <= curvature_y else curvature_y
    a_long = (3.0 * normal_force * kme_over_m / (2.0 * math.pi * combined_modulus
                                                  * curv_long)) ** (1.0 / 3.0)
    a_short = k * a_long
    if normal_force > 0.0:
        p0 = 1.5 * normal_force / (math.pi * a_long * a_short)
    else:
        p0 = 0.0
    delta = p0 * a_short * big_k / combined_modulus
    if curvature_x <= curvature_y:
        return a_long, a_short, delta
    return a_short, a_long, delta


@njit(cache=True)
def _contact_forces_nb(records, states, track, speed, nominal_radius, stored_normal,
                       combined_modulus, shear_modulus, poisson_ratio, friction, nx, ny, table,
                       out):
    """Creepage, Hertz and FASTSIM for every record of one wheelset (numba).

    ``out[t, side, k, :]`` = ``[in_contact, x, y, z, nx, ny, nz, normal_force, a, b, xi, eta,
    phi, fx, fy, mz, energy]`` in the track frame (right side mirrored back).
    """
    n = records.shape[0]
    point = np.empty(3)
    wheel_point = np.empty(3)
    normal = np.empty(3)
    centre = np.empty(3)
    velocity = np.empty(3)
    weights = np.zeros(records.shape[2])
    shape = np.zeros((records.shape[2], 3))  # per contact: _hertz_shape_nb
    for t in range(n):
        for side in range(2):
            sign = 1.0 if side == 0 else -1.0
            # Normal forces by Hertz from the penetration (or shares of a stored wheel force).
            for k in range(records.shape[2]):
                weights[k] = 0.0
            total = 0.0
            for k in range(records.shape[2]):
                rec = records[t, side, k]
                if rec[17] > 0.0 and rec[4] > 0.0:
                    shape[k, 0], shape[k, 1], shape[k, 2] = _hertz_shape_nb(rec[14], rec[15])
                    stiffness = _hertz_from_shape_nb(rec[14], rec[15], 1.0, combined_modulus,
                                                     shape[k, 0], shape[k, 1],
                                                     shape[k, 2])[2] ** -1.5
                    weights[k] = stiffness * rec[4] ** 1.5
                    total += weights[k]
            for k in range(records.shape[2]):
                rec = records[t, side, k]
                o = out[t, side, k]
                for i in range(o.size):
                    o[i] = 0.0
                if weights[k] <= 0.0:
                    continue
                force = weights[k]
                if stored_normal.shape[0] > 0:
                    force = stored_normal[t, side] * weights[k] / total
                    if not force > 0.0:
                        continue
                a, b, _ = _hertz_from_shape_nb(rec[14], rec[15], force, combined_modulus,
                                               shape[k, 0], shape[k, 1], shape[k, 2])
                point[0] = rec[5]
                point[1] = sign * rec[6]
                point[2] = rec[7]
                normal[0] = rec[8]
                normal[1] = sign * rec[9]
                normal[2] = rec[10]
                centre[0] = states[t, 0]
                centre[1] = states[t, 1]
                centre[2] = states[t, 2]
                velocity[0] = states[t, 6]
                velocity[1] = states[t, 7]
                velocity[2] = states[t, 8]
                spin_rate = speed / nominal_radius + states[t, 11]
                # Velocity of the wheel's material point: the wheel surface point, which lies
                # the penetration below the rail point along the normal (Eq. 22-23); using the
                # rail point would add a spurious longitudinal creepage penetration / r0.
                for i in range(3):
                    wheel_point[i] = point[i] - rec[4] * normal[i]
                xi, eta, phi = creepages_nb(wheel_point, normal, centre, velocity, states[t, 3],
                                            states[t, 4], states[t, 9], states[t, 10],
                                            spin_rate, speed, track[t, 4])
                fx, fy, mz = fastsim_forces_nb(a, b, force, friction, xi, eta, phi,
                                               shear_modulus, poisson_ratio, nx, ny,
                                               BOUND_PARABOLIC, SCHEME_STRIPS_RICHARDSON, 1.1,
                                               table)
                o[0] = 1.0
                o[1] = point[0]
                o[2] = point[1]
                o[3] = point[2]
                o[4] = normal[0]
                o[5] = normal[1]
                o[6] = normal[2]
                o[7] = force
                o[8] = a
                o[9] = b
                o[10] = xi
                o[11] = eta
                o[12] = phi
                o[13] = fx
                o[14] = fy
                o[15] = mz
                # Thesis Eq. 14 with the forces on the wheel opposing the slip: dissipation >= 0.
                o[16] = -(fx * xi + fy * eta + mz * phi)


def run_wear_pipeline(
    time: np.ndarray,
    speed: float,
    states: np.ndarray,
    track: np.ndarray,
    wheel: ProfileSpline,
    rail: ProfileSpline,
    geometry: TrackGeometry,
    settings: WearSettings | None = None,
    stored_normal_force: np.ndarray | None = None,
    *,
    right: tuple | None = None,
    records: dict | None = None,
) -> WearPipelineResult:
    """Run the wear post-processor of thesis Fig. 6 on stored wheelset motion.

    Parameters
    ----------
    time : ndarray, shape (n,)
        Sample instants, strictly increasing [s].
    speed : float
        Reference speed V [m/s].
    states : ndarray, shape (n_wheelsets, n, 12)
        Wheelset states in the order of :data:`STATE_QUANTITIES`, relative to the track frame;
        ``pitch_rate`` is the perturbation of the nominal spin ``V/r0`` [m, rad, m/s, rad/s].
    track : ndarray, shape (n_wheelsets, n, 6)
        Track quantities at each wheelset, order of :data:`TRACK_QUANTITIES` [m, 1/m, rad].
    wheel, rail : ProfileSpline
        Left profiles (of both sides unless ``right`` is given) in the side frame (from
        :func:`bogie_cli.contact.ecfa.contact_setup`) [m].
    geometry : TrackGeometry
        Placement of the left wheel and rail (of both unless ``right`` is given) [m].
    settings : WearSettings, optional
        Friction, material and discretisation.
    stored_normal_force : ndarray, shape (n_wheelsets, n, 2), optional
        Normal force per wheel from the simulation (the thesis' alternative to Hertz); if
        given, it is shared between the contacts of a wheel in proportion to their Hertz
        forces [N].
    right : tuple, optional
        ``(wheel, rail, geometry)`` of the right side, e.g.
        :attr:`bogie_cli.contact.ecfa.ContactSetup.right`; default the left ones. The nominal
        spin ``V / r0`` uses the mean of the two tape-circle radii.
    records : dict, optional
        Wheelset index -> contact records ``(n, 2, MAX_CONTACTS, 18)`` already found at these
        states (:attr:`RigidPlacement.records`); the search is not repeated for them.

    Returns
    -------
    WearPipelineResult
        Arrays and metrics.
    """
    settings = settings or WearSettings()
    settings.check()
    time = np.asarray(time, dtype=float)
    states = np.asarray(states, dtype=float)
    track = np.asarray(track, dtype=float)
    if states.ndim != 3 or states.shape[2] != len(STATE_QUANTITIES):
        raise InputError(f"states must have shape (n_wheelsets, n, {len(STATE_QUANTITIES)})",
                         field="states")
    n_ws, n, _ = states.shape
    if time.shape != (n,) or n < 2 or np.any(np.diff(time) <= 0.0):
        raise InputError(f"time must be {n} strictly increasing instants [s]", field="time")
    if track.shape != (n_ws, n, len(TRACK_QUANTITIES)):
        raise InputError(f"track must have shape ({n_ws}, {n}, {len(TRACK_QUANTITIES)})",
                         field="track")
    if not (math.isfinite(speed) and speed > 0.0):
        raise InputError(f"speed must be a positive number of m/s, got {speed!r}", field="speed")
    if not (np.all(np.isfinite(states)) and np.all(np.isfinite(track))):
        raise InputError("stored states and track quantities must be finite", field="states")
    right = right if right is not None else (wheel, rail, geometry)
    nominal_radius = 0.5 * (geometry.nominal_rolling_radius + right[2].nominal_rolling_radius)
    combined = settings.shear_modulus / (1.0 - settings.poisson_ratio)  # E* = G/(1-nu)
    out = np.zeros((n, n_ws, 2, MAX_CONTACTS, 17))
    newton = 0
    nx, ny = (int(v) for v in settings.grid)
    for w in range(n_ws):
        poses = np.array(states[w][:, :6])
        # Wheels are surfaces of revolution: the contact geometry does not depend on the pitch
        # angle (it only shifts s2w), so it is set to 0; a stored accumulated rotation angle
        # would otherwise push s2w out of its range. The spin uses the pitch *rate*.
        poses[:, 5] = 0.0
        if records is not None and w in records:
            found = np.asarray(records[w], dtype=float)
            if found.shape != (n, 2, MAX_CONTACTS, RECORD):
                raise InputError(f"records of wheelset {w} must have shape "
                                 f"({n}, 2, {MAX_CONTACTS}, {RECORD})", field="records")
        else:
            offsets = rail_offsets(track[w], geometry, right[2])
            found, solves = search_wheelset_history(poses, offsets, wheel, rail, geometry,
                                                    settings.search, settings.warm_start,
                                                    right=right)
            newton += solves
        if stored_normal_force is None:
            stored = np.zeros((0, 2))
        else:
            stored = np.ascontiguousarray(np.asarray(stored_normal_force, dtype=float)[w])
        block = np.zeros((n, 2, MAX_CONTACTS, 17))
        _contact_forces_nb(found, np.ascontiguousarray(states[w]),
                           np.ascontiguousarray(track[w]), float(speed),
                           nominal_radius, stored, combined,
                           settings.shear_modulus, settings.poisson_ratio, settings.friction,
                           nx, ny, KALKER_TABLE_E3, block)
        out[:, w] = block
        # Profile coordinates from the search records (side frame = profile coordinates).
        if w == 0:
            profile_coords = np.zeros((n, n_ws, 2, MAX_CONTACTS, 4))
        profile_coords[:, w, :, :, 0] = found[:, :, :, 2]
        profile_coords[:, w, :, :, 1] = found[:, :, :, 16]
        profile_coords[:, w, :, :, 2] = found[:, :, :, 11]
        profile_coords[:, w, :, :, 3] = found[:, :, :, 13]
    in_contact = out[..., 0] > 0.0
    mask = np.where(in_contact, 1.0, np.nan)
    arrays = {
        "in_contact": (in_contact, "1", "contact with positive penetration (thesis Eq. 23)"),
        "contact_point_x": (out[..., 1], "m", "contact point on the rail, track frame x"),
        "contact_point_y": (out[..., 2], "m", "contact point on the rail, track frame y (left)"),
        "contact_point_z": (out[..., 3], "m", "contact point on the rail, track frame z (up)"),
        "wheel_profile_coordinate": (profile_coords[..., 0] * mask, "m",
                                     "s1w: wheel profile coordinate from the tape circle, "
                                     "outward positive"),
        "rail_profile_coordinate": (profile_coords[..., 1] * mask, "m",
                                    "s2r: rail coordinate, outward distance from the track "
                                    "centre line"),
        "rolling_radius": (profile_coords[..., 2] * mask, "m", "wheel radius g(s1w) at the "
                           "contact point"),
        "contact_angle": (profile_coords[..., 3] * mask, "rad", "angle of the rail normal from "
                          "the vertical, positive towards the track centre"),
        "normal_force": (out[..., 7], "N", "normal force, Hertz from the penetration"),
        "semi_axis_x": (out[..., 8], "m", "Hertz semi-axis a, rolling direction"),
        "semi_axis_y": (out[..., 9], "m", "Hertz semi-axis b, lateral"),
        "creepage_longitudinal": (out[..., 10], "1", "nu_xi, thesis Eq. 15/24"),
        "creepage_lateral": (out[..., 11], "1", "nu_eta, thesis Eq. 15/24"),
        "creepage_spin": (out[..., 12], "1/m", "phi, thesis Eq. 15/26"),
        "creep_force_longitudinal": (out[..., 13], "N", "FASTSIM F_xi on the wheel"),
        "creep_force_lateral": (out[..., 14], "N", "FASTSIM F_eta on the wheel"),
        "spin_moment": (out[..., 15], "N m", "FASTSIM M on the wheel about the normal"),
        "energy_dissipation": (out[..., 16], "N", "thesis Eq. 14 (energy per unit distance, "
                               ">= 0 with forces opposing slip)"),
    }
    return WearPipelineResult(arrays, {}, newton, int(n * n_ws * 2))


def rigid_contact_states(
    time: np.ndarray,
    states: np.ndarray,
    track: np.ndarray,
    wheel: ProfileSpline,
    rail: ProfileSpline,
    geometry: TrackGeometry,
    settings: WearSettings | None = None,
    depth: float = 1.0e-6,
    iterations: int = 4,
    *,
    right: tuple | None = None,
) -> tuple[np.ndarray, float]:
    """Put a wheelset in rigid contact with its irregular rails at every sample (former path).

    Superseded by :func:`place_rigid_wheelset` (same solution, 3 times faster, and it finds
    flange contact past the tread-flange jump, where this one fails); kept as its reference.
    For wheelsets whose simulation had no vertical and roll freedom (model A's conical
    kinematics, the rigid table contact of the single wheelset), the height and roll are
    found here on the real profiles: both wheels ``depth`` into their rails, as moved by
    alignment, level, cross level and gauge deviation (:func:`rail_offsets`), so that every
    sample has a contact on each wheel and the normal forces can come from the simulation.
    Newton on ``(z, roll)`` for all samples at once: each iteration runs the compiled history
    search once and corrects with the rigid-body Jacobian of the deepest contact of each
    wheel, ``d pen / d q = -n . d p / d q`` (``n`` the outward rail normal, ``p`` the contact
    point, both in the side frame). The rates are the time derivatives of the corrected
    height and roll (they carry the level and cross-level rates that a table in y misses).

    Parameters
    ----------
    time : ndarray, shape (n,)
        Instants [s].
    states : ndarray, shape (n, 12)
        One wheelset's states (order of :data:`STATE_QUANTITIES`); height and roll are the
        first guess (e.g. the 2-D table plus level and cross level) [m, rad, m/s, rad/s].
    track : ndarray, shape (n, 6)
        Track quantities at the wheelset (order of :data:`TRACK_QUANTITIES`).
    wheel, rail : ProfileSpline
        Left profiles in the side frame [m].
    geometry : TrackGeometry
        Left placement [m].
    settings : WearSettings, optional
        Search settings.
    depth : float
        Penetration of both wheels [m]; small against the Hertz approach (~0.1 mm), so the
        contact geometry is the rigid one.
    iterations : int
        Newton iterations [-].
    right : tuple, optional
        ``(wheel, rail, geometry)`` of the right side (default: the left ones).

    Returns
    -------
    states : ndarray, shape (n, 12)
        Copy with height, roll and their rates replaced [m, rad, m/s, rad/s].
    residual : float
        Largest ``|penetration - depth|`` left on any wheel [m].
    """
    settings = settings or WearSettings()
    out = np.array(states, dtype=float)
    time = np.asarray(time, dtype=float)
    right_geometry = None if right is None else right[2]
    offsets = rail_offsets(track, geometry, right_geometry)
    tolerance = 1.0e-10
    active = np.arange(out.shape[0])  # samples still being corrected
    final_error = np.zeros(out.shape[0])
    residual = np.inf
    iterations = max(int(iterations), 1)
    for iteration in range(iterations + 1):
        poses = np.array(out[active, :6])
        poses[:, 5] = 0.0  # surfaces of revolution: pitch does not change the geometry
        records, _ = search_wheelset_history(poses, np.ascontiguousarray(offsets[active]), wheel,
                                             rail, geometry, settings.search, True, right=right)
        m = active.size
        rows = np.arange(m)
        jac = np.zeros((m, 2, 2))
        error = np.zeros((m, 2))
        for side, sign in ((0, 1.0), (1, -1.0)):
            rec = records[:, side]
            penetration = np.where(rec[:, :, 17] > 0, rec[:, :, 4], -np.inf)
            best = np.argmax(penetration, axis=1)
            if not np.all(np.isfinite(penetration[rows, best])):
                raise InputError("the wear post-processor found no contact candidate on the "
                                 f"{'left' if side == 0 else 'right'} wheel for a rigid "
                                 "wheelset: the stored lateral displacement leaves the "
                                 "profiles.", field="lateral_displacement")
            r = rec[rows, best]
            # side frame: centre (x, sign y, z), roll sign*phi; d p / d z = e_z,
            # d p / d phi = sign * e_x x (p - c) = sign * (0, -(p_z - z), p_y - sign y)
            arm_y = r[:, 6] - sign * out[active, 1]
            arm_z = r[:, 7] - out[active, 2]
            jac[:, side, 0] = -r[:, 10]
            jac[:, side, 1] = -sign * (-r[:, 9] * arm_z + r[:, 10] * arm_y)
            error[:, side] = r[:, 4] - depth
        sample_error = np.max(np.abs(error), axis=1)
        final_error[active] = sample_error  # converged samples keep the error they left with
        residual = float(np.max(final_error))
        if residual < tolerance or iteration == iterations:
            break
        keep = sample_error >= tolerance
        step = np.linalg.solve(jac[keep], -error[keep][:, :, None])[:, :, 0]
        active = active[keep]
        out[active, 2] += step[:, 0]
        out[active, 4] += step[:, 1]
    if out.shape[0] > 1:
        out[:, 8] = np.gradient(out[:, 2], time)
        out[:, 10] = np.gradient(out[:, 4], time)
    return out, residual


@njit(cache=True)
def _refine_station_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                       wheel_coef, rail_knots, rail_coef, w, half_width, beta0, curvature):
    """Minimum of the vertical gap over the wheel profile within ``w +- half_width``.

    Golden-section search on :func:`bogie_cli.contact.ecfa._station_gap_yawed_nb` to 1 um;
    returns ``(w, gap, x, s2r, beta)`` at the best station [m, m, m, m, rad].
    """
    ratio = 0.5 * (math.sqrt(5.0) - 1.0)
    lo = max(w - half_width, wheel_knots[0])
    hi = min(w + half_width, wheel_knots[wheel_knots.size - 1])
    a = hi - ratio * (hi - lo)
    b = lo + ratio * (hi - lo)
    ga = _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                               wheel_knots, wheel_coef, rail_knots, rail_coef, a, beta0,
                               curvature)[0]
    gb = _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                               wheel_knots, wheel_coef, rail_knots, rail_coef, b, beta0,
                               curvature)[0]
    while hi - lo > 1.0e-6:
        if ga <= gb:
            hi = b
            b = a
            gb = ga
            a = hi - ratio * (hi - lo)
            ga = _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z,
                                       inclination, wheel_knots, wheel_coef, rail_knots,
                                       rail_coef, a, beta0, curvature)[0]
        else:
            lo = a
            a = b
            ga = gb
            b = lo + ratio * (hi - lo)
            gb = _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z,
                                       inclination, wheel_knots, wheel_coef, rail_knots,
                                       rail_coef, b, beta0, curvature)[0]
    best = a if ga <= gb else b
    gap, x, u, beta = _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z,
                                            inclination, wheel_knots, wheel_coef, rail_knots,
                                            rail_coef, best, beta0, curvature)
    return best, gap, x, u, beta


@njit(cache=True)
def _rigid_history_nb(poses, rails, wheel_offsets, inclinations, wheel_knots, wheel_coef,
                      rail_knots, rail_coef, tolerance, max_iterations, jump_distance,
                      distinct_distance, scan_step, probe_step, probe_gap,
                      min_lateral_curvature, depth, residual_tolerance, outer_iterations,
                      warm_start, out_pose, out_records, out_error):
    """Rigid placement of one wheelset over its history (numba; see place_rigid_wheelset).

    ``out_pose[t] = (z, roll)``, ``out_records[t]`` the contact records of the full search at
    that pose, ``out_error[t]`` the largest ``|penetration - depth|`` left (inf: no contact
    candidate on a wheel even from the vertical-gap fallback). Returns the Newton solves.
    """
    n = poses.shape[0]
    tracked = np.zeros((2, 3, 4))
    n_tracked = np.zeros(2, dtype=np.int64)
    centre = np.empty(3)
    err = np.zeros(2)
    jac = np.zeros((2, 2))
    seeds = np.empty((3, 4))
    trial = np.empty(4)
    total = 0
    dz_prev = 0.0
    droll_prev = 0.0
    for t in range(n):
        z = poses[t, 2]
        roll = poses[t, 4]
        if warm_start:
            # The previous sample's correction of its first guess: the table misses the
            # irregular rails' gauge and the yaw, which change little from sample to sample.
            z += dz_prev
            roll += droll_prev
        full = False
        worst = np.inf
        for _ in range(outer_iterations):
            lost = False
            for side in range(2):
                sign = 1.0 if side == 0 else -1.0
                centre[0] = poses[t, 0]
                centre[1] = sign * poses[t, 1]
                centre[2] = z
                rot = rotation_matrix_nb(sign * poses[t, 3], sign * roll, 0.0)
                rec = out_records[t, side]
                n_tracked[side], n_newton = wheel_contacts_nb(
                    centre, rot, wheel_offsets[side], rails[t, side, 0], rails[t, side, 1],
                    inclinations[side] + rails[t, side, 2], wheel_knots[side],
                    wheel_coef[side], rail_knots[side], rail_coef[side], tracked[side],
                    n_tracked[side], True, tolerance, max_iterations, jump_distance,
                    distinct_distance, scan_step, probe_step, probe_gap, min_lateral_curvature,
                    rec, rails[t, side, 3], full)
                total += n_newton
                best = -1
                best_pen = -np.inf
                for k in range(rec.shape[0]):
                    if rec[k, 17] > 0.0 and rec[k, 4] > best_pen:
                        best = k
                        best_pen = rec[k, 4]
                if best >= 0:
                    # d pen / d q = -n . d p / d q, side frame: d p / d z = e_z,
                    # d p / d roll = sign * e_x x (p - c) (as rigid_contact_states).
                    arm_y = rec[best, 6] - centre[1]
                    arm_z = rec[best, 7] - z
                    jac[side, 0] = -rec[best, 10]
                    jac[side, 1] = -sign * (-rec[best, 9] * arm_z + rec[best, 10] * arm_y)
                    err[side] = best_pen - depth
                    continue
                # No converged contact. Near the tread-flange jump the wheel passes over the
                # conformal flange root, where Eq. 22 has a saddle but no contact, and the
                # flange-face contact sits low on the gauge face in a basin a fraction of a
                # millimetre wide: seed Newton at the scan's minima refined on the wheel
                # profile; failing that, close the smallest vertical gap (the contacts are
                # found once the wheel is that close).
                incl = inclinations[side] + rails[t, side, 2]
                n_seeds = scan_seeds_nb(centre, rot, wheel_offsets[side], rails[t, side, 0],
                                        rails[t, side, 1], incl, wheel_knots[side],
                                        wheel_coef[side], rail_knots[side], rail_coef[side],
                                        scan_step, seeds, rails[t, side, 3])
                if n_seeds == 0:
                    err[0] = np.inf
                    break
                beta0 = math.atan2(-rot[2, 0], rot[2, 2])
                gap = 1.0e9
                for k in range(n_seeds):
                    w_k, gap_k, x_k, u_k, beta_k = _refine_station_nb(
                        centre, rot, wheel_offsets[side], rails[t, side, 0], rails[t, side, 1],
                        incl, wheel_knots[side], wheel_coef[side], rail_knots[side],
                        rail_coef[side], seeds[k, 2], scan_step, beta0, rails[t, side, 3])
                    if k == 0:
                        gap = gap_k
                        w_best = w_k
                    trial[0] = x_k
                    trial[1] = u_k
                    trial[2] = w_k
                    trial[3] = beta_k
                    ok, _, _ = newton_contact_nb(trial, centre, rot, wheel_offsets[side],
                                                 rails[t, side, 0], rails[t, side, 1], incl,
                                                 wheel_knots[side], wheel_coef[side],
                                                 rail_knots[side], rail_coef[side], tolerance,
                                                 max_iterations, rails[t, side, 3])
                    total += 1
                    if ok:
                        for i in range(4):
                            tracked[side, 0, i] = trial[i]
                        n_tracked[side] = 1
                        break
                if n_tracked[side] > 0:
                    n_tracked[side], n_newton = wheel_contacts_nb(
                        centre, rot, wheel_offsets[side], rails[t, side, 0],
                        rails[t, side, 1], incl, wheel_knots[side], wheel_coef[side],
                        rail_knots[side], rail_coef[side], tracked[side], n_tracked[side], True,
                        tolerance, max_iterations, jump_distance, distinct_distance, scan_step,
                        probe_step, probe_gap, min_lateral_curvature, rec, rails[t, side, 3],
                        False)
                    total += n_newton
                    best = -1
                    best_pen = -np.inf
                    for k in range(rec.shape[0]):
                        if rec[k, 17] > 0.0 and rec[k, 4] > best_pen:
                            best = k
                            best_pen = rec[k, 4]
                    if best >= 0:
                        arm_y = rec[best, 6] - centre[1]
                        arm_z = rec[best, 7] - z
                        jac[side, 0] = -rec[best, 10]
                        jac[side, 1] = -sign * (-rec[best, 9] * arm_z + rec[best, 10] * arm_y)
                        err[side] = best_pen - depth
                        continue
                lost = True
                jac[side, 0] = -1.0
                jac[side, 1] = -sign * (wheel_offsets[side] + w_best)
                err[side] = -gap - depth
            worst = max(abs(err[0]), abs(err[1]))
            if not math.isfinite(worst):
                break
            if worst < residual_tolerance and not lost:
                if full:
                    break
                # Converged on the followed contacts: probe at this pose for a contact that
                # arose elsewhere on the wheel (e.g. the flange); done if none is deeper.
                full = True
                continue
            full = False
            det = jac[0, 0] * jac[1, 1] - jac[0, 1] * jac[1, 0]
            if abs(det) > 1.0e-12 * (abs(jac[0, 0] * jac[1, 1]) + abs(jac[0, 1] * jac[1, 0])):
                step_z = (-err[0] * jac[1, 1] + err[1] * jac[0, 1]) / det
                step_roll = (-jac[0, 0] * err[1] + jac[1, 0] * err[0]) / det
            else:
                step_z = -0.5 * (err[0] / jac[0, 0] + err[1] / jac[1, 0])
                step_roll = 0.0
            # Steps of at most 1 mm / 2 mrad, so that the contact cannot jump far per step.
            scale = 1.0
            if abs(step_z) * scale > 1.0e-3:
                scale = 1.0e-3 / abs(step_z)
            if abs(step_roll) * scale > 2.0e-3:
                scale = 2.0e-3 / abs(step_roll)
            z += scale * step_z
            roll += scale * step_roll
        out_pose[t, 0] = z
        out_pose[t, 1] = roll
        out_error[t] = worst
        if math.isfinite(worst):
            dz_prev = z - poses[t, 2]
            droll_prev = roll - poses[t, 4]
    return total


@dataclass
class RigidPlacement:
    """Result of :func:`place_rigid_wheelset`.

    Attributes
    ----------
    states : ndarray, shape (n, 12)
        Copy of the states with height, roll and their rates replaced [m, rad, m/s, rad/s].
    records : ndarray, shape (n, 2, MAX_CONTACTS, 18)
        Contact records of the full ECF-A search at the placed pose (side frame, see
        :func:`bogie_cli.contact.ecfa.contact_frame_nb`), to pass to
        :func:`run_wear_pipeline` as ``records``.
    error : ndarray, shape (n,)
        Largest ``|penetration - depth|`` left per sample (inf: no contact found) [m].
    newton_solves : int
        Newton solves of the contact search [-].
    """

    states: np.ndarray
    records: np.ndarray
    error: np.ndarray
    newton_solves: int

    @property
    def residual(self) -> float:
        """Largest ``|penetration - depth|`` over the samples [m]."""
        return float(np.max(self.error)) if self.error.size else 0.0


def place_rigid_wheelset(
    time: np.ndarray,
    states: np.ndarray,
    track: np.ndarray,
    wheel: ProfileSpline,
    rail: ProfileSpline,
    geometry: TrackGeometry,
    settings: WearSettings | None = None,
    depth: float = 1.0e-6,
    iterations: int = 12,
    *,
    right: tuple | None = None,
    tolerance: float = 1.0e-10,
    warm_start: bool = True,
) -> RigidPlacement:
    """Put a wheelset in rigid contact with its irregular rails, sample by sample.

    The same placement as :func:`rigid_contact_states` (both wheels ``depth`` into their
    rails on the real profiles, Newton on ``(z, roll)`` with the rigid-body Jacobian of the
    deepest contact of each wheel), organised for speed and for flange contact:

    * one compiled loop over the samples; each sample starts from its first guess plus the
      previous sample's correction (``warm_start``), and the contacts are followed from the
      previous iterate by Newton alone (:func:`bogie_cli.contact.ecfa.wheel_contacts_nb`
      with ``probe=False``); the full search (probe for new contacts, e.g. the flange) runs
      once at the converged pose, and a deeper contact found there restarts the iteration;
      its records are the result (no further search is needed);
    * where a wheel has no converged contact at all (near the tread-flange jump the wheel
      passes over the conformal flange root, where Eq. 22 has no solution while the wheel is
      off the rail), its smallest vertical gap from the scan is closed instead, so the
      placement reaches the two-point or flange position of the rigid 2-D table;
    * steps are limited to 1 mm and 2 mrad.

    Parameters
    ----------
    time : ndarray, shape (n,)
        Instants [s].
    states : ndarray, shape (n, 12)
        One wheelset's states (order of :data:`STATE_QUANTITIES`); height and roll are the
        first guess (e.g. the 2-D table plus level and cross level) [m, rad, m/s, rad/s].
    track : ndarray, shape (n, 6)
        Track quantities at the wheelset (order of :data:`TRACK_QUANTITIES`).
    wheel, rail : ProfileSpline
        Left profiles in the side frame [m].
    geometry : TrackGeometry
        Left placement [m].
    settings : WearSettings, optional
        Search settings.
    depth : float
        Penetration of both wheels [m].
    iterations : int
        Newton iterations per sample, the final probe included [-].
    right : tuple, optional
        ``(wheel, rail, geometry)`` of the right side (default: the left ones).
    tolerance : float
        Convergence on ``|penetration - depth|`` of both wheels [m].
    warm_start : bool
        Start each sample with the previous sample's correction [-].

    Returns
    -------
    RigidPlacement
        States, contact records, residual per sample and Newton solves.
    """
    settings = settings or WearSettings()
    search = settings.search
    time = np.asarray(time, dtype=float)
    out = np.array(states, dtype=float)
    wheel_r, rail_r, geometry_r = right if right is not None else (wheel, rail, geometry)
    offsets = np.ascontiguousarray(rail_offsets(track, geometry, geometry_r))
    poses = np.ascontiguousarray(out[:, :6])
    n = poses.shape[0]
    pose = np.zeros((n, 2))
    records = np.zeros((n, 2, MAX_CONTACTS, RECORD))
    error = np.zeros(n)

    def pair(a, b):
        return (np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float))

    solves = _rigid_history_nb(
        poses, offsets, np.array([geometry.wheel_offset, geometry_r.wheel_offset]),
        np.array([geometry.rail_inclination, geometry_r.rail_inclination]),
        pair(wheel.knots, wheel_r.knots), pair(wheel.coefficients, wheel_r.coefficients),
        pair(rail.knots, rail_r.knots), pair(rail.coefficients, rail_r.coefficients),
        search.tolerance, int(search.max_iterations), search.jump_distance,
        search.distinct_distance, search.scan_step, search.probe_step, search.probe_gap,
        search.min_lateral_curvature, float(depth), float(tolerance),
        max(int(iterations), 2), bool(warm_start), pose, records, error)
    out[:, 2] = pose[:, 0]
    out[:, 4] = pose[:, 1]
    if n > 1:
        out[:, 8] = np.gradient(out[:, 2], time)
        out[:, 10] = np.gradient(out[:, 4], time)
    return RigidPlacement(out, records, error, int(solves))
