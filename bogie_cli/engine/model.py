"""AssembledModel (plain arrays for the kernel) and SimulationOutput (what the engine returns)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from bogie_cli.vehicle.codes import (
    N_TRACK_ROWS,
    TR_AL,
    TR_CANT,
    TR_CL,
    TR_COSCANT,
    TR_DCANT,
    TR_DD_AL,
    TR_DD_CL,
    TR_DD_VL,
    TR_DDCANT,
    TR_DERIV_SHIFT,
    TR_DKAPPA,
    TR_GD,
    TR_HEADING,
    TR_KAPPA,
    TR_LATERAL,
    TR_SINCANT,
    TR_VL,
)
from bogie_cli.vehicle.topology import Topology


def track_arrays(start: float, step: float, curvature, cant_angle, lateral_alignment,
                 vertical_level, cross_level, gauge_deviation) -> np.ndarray:
    """Kernel track table (N_TRACK_ROWS rows) from sampled track data.

    Rows: curvature [1/m], cant angle [rad], lateral alignment, vertical level, cross level,
    gauge deviation [m], heading of the design centre line [rad], its integral [m], d kappa/ds
    [1/m^2], d cant/ds [rad/m], d2 cant/ds2 [rad/m^2], d/ds of the four irregularities [1],
    cos and sin of the cant angle [1], d2/ds2 of alignment, level and cross level [1/m].
    Derivatives are finite differences of the table (``numpy.gradient``).
    """
    kap = np.asarray(curvature, dtype=float)
    n = kap.size
    if n < 2:
        raise ValueError("a track table needs at least two samples")
    trk = np.zeros((N_TRACK_ROWS, n))
    trk[TR_KAPPA] = kap
    trk[TR_CANT] = cant_angle
    trk[TR_AL] = lateral_alignment
    trk[TR_VL] = vertical_level
    trk[TR_CL] = cross_level
    trk[TR_GD] = gauge_deviation
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (kap[1:] + kap[:-1]) * step)])
    trk[TR_HEADING] = heading
    trk[TR_LATERAL] = np.concatenate(
        [[0.0], np.cumsum(0.5 * (heading[1:] + heading[:-1]) * step)])
    trk[TR_DKAPPA] = np.gradient(kap, step)
    trk[TR_DCANT] = np.gradient(trk[TR_CANT], step)
    trk[TR_DDCANT] = np.gradient(trk[TR_DCANT], step)
    for row in (TR_AL, TR_VL, TR_CL, TR_GD):
        trk[row + TR_DERIV_SHIFT] = np.gradient(trk[row], step)
    trk[TR_COSCANT] = np.cos(trk[TR_CANT])
    trk[TR_SINCANT] = np.sin(trk[TR_CANT])
    # Second derivatives: the rail-held wheelset's vertical and roll accelerations V^2 d2/ds2.
    for row, dd in ((TR_AL, TR_DD_AL), (TR_VL, TR_DD_VL), (TR_CL, TR_DD_CL)):
        trk[dd] = np.gradient(trk[row + TR_DERIV_SHIFT], step)
    return trk


def tangent_track(length: float = 1000.0, step: float = 0.25, start: float = -50.0):
    """Perfect tangent track as kernel arrays ``(trk, start, step)`` (no irregularities)."""
    n = int(round(length / step)) + 1
    z = np.zeros(n)
    return track_arrays(start, step, z, z, z, z, z, z), start, step


def _live_track_terms(arrays: dict, trk: np.ndarray) -> dict:
    """Element track terms without those on track rows that are zero over the whole table.

    The element deflections carry terms on the station rows of the design alignment (heading,
    its integral, cant, curvature, cant rate: ``etp*``/``etv*``, counts in ``eidx`` columns
    EL_FULL_TERMS + 1, + 2). On a track without curves or cant every such term adds an exact
    zero; dropping them gives the same deflections (up to the sign of a zero) and saves about
    a third of the element loop on tangent track. Returns the replaced arrays (empty when
    every row is live or the arrays are absent).
    """
    from bogie_cli.vehicle.codes import EL_FULL_TERMS

    if "eidx" not in arrays or "etpr" not in arrays:
        return {}
    dead = ~np.any(trk != 0.0, axis=1)
    if not np.any(dead):
        return {}
    eidx = np.array(arrays["eidx"], copy=True)
    out = {"eidx": eidx}
    for prefix, column in (("etp", EL_FULL_TERMS + 1), ("etv", EL_FULL_TERMS + 2)):
        stn, row, coef = (arrays[prefix + "s"], arrays[prefix + "r"], arrays[prefix + "c"])
        new_stn, new_row, new_coef = np.zeros_like(stn), np.zeros_like(row), np.zeros_like(coef)
        for e in range(eidx.shape[0]):
            live = [k for k in range(int(eidx[e, column])) if not dead[row[e, k]]]
            new_stn[e, :len(live)] = stn[e, live]
            new_row[e, :len(live)] = row[e, live]
            new_coef[e, :len(live)] = coef[e, live]
            eidx[e, column] = len(live)
        out.update({prefix + "s": new_stn, prefix + "r": new_row, prefix + "c": new_coef})
    return out


@dataclass
class AssembledModel:
    """A vehicle on a track as the compiled kernel's arrays.

    Attributes
    ----------
    topology : Topology
        Names and the builder lists (bodies, DOFs, elements, contacts, accelerometers).
    arrays : dict of ndarray
        ``bod, tmap, pmap, minv, eli, elf, ftab, ftab_n, coi, cof, acc`` (see
        ``engine.kernels``).
    trk : ndarray, shape (15, n)
        Track table (see :func:`track_arrays`).
    track_start : float
        Track distance of the first sample [m].
    track_step : float
        Track grid step [m].
    """

    topology: Topology
    arrays: dict
    trk: np.ndarray
    track_start: float
    track_step: float
    extra: dict = field(default_factory=dict)

    @property
    def ndof(self) -> int:
        """Number of independent DOFs."""
        return len(self.topology.dof_names)

    @property
    def nstate(self) -> int:
        """State size: displacements, velocities, internal element states."""
        return 2 * self.ndof + self.topology.n_internal

    @property
    def track_end(self) -> float:
        """Track distance of the last sample [m]."""
        return self.track_start + self.track_step * (self.trk.shape[1] - 1)

    @property
    def body_offsets(self) -> np.ndarray:
        """Longitudinal offsets of the bodies from the vehicle reference [m]."""
        return self.arrays["bod"][:, 4]

    def kernel_model(self):
        """The model as the compiled kernels' one structured argument
        (:data:`bogie_cli.engine.kernels.KernelModel`)."""
        from bogie_cli.contact.kalker import KALKER_TABLE_E3
        from bogie_cli.control.layout import empty_controller_arrays
        from bogie_cli.engine.kernels import KERNEL_MODEL_FIELDS, KernelModel

        values = {"trk": self.trk, "start": float(self.track_start),
                  "step": float(self.track_step), "ndof": int(self.ndof),
                  "ktab": KALKER_TABLE_E3,
                  "trows": np.flatnonzero(np.any(self.trk != 0.0, axis=1)).astype(np.int64)}
        # arrays built before controlled elements existed carry no controller table
        controllers = empty_controller_arrays()
        values.update(_live_track_terms(self.arrays, self.trk))
        return KernelModel(*(values[k] if k in values else self.arrays.get(k, controllers.get(k))
                             for k in KERNEL_MODEL_FIELDS))

    def with_track(self, trk: np.ndarray, start: float, step: float) -> AssembledModel:
        """The same vehicle on another track table."""
        return replace(self, trk=trk, track_start=start, track_step=step)

    def with_arrays(self, **arrays: np.ndarray) -> AssembledModel:
        """The same topology with some arrays replaced (e.g. ``coi`` for linear creep)."""
        new = dict(self.arrays)
        new.update(arrays)
        return replace(self, arrays=new)


@dataclass
class SimulationOutput:
    """Time histories of one run, at the output rate (what post-processors and the HDF5 writer
    consume).

    Attributes
    ----------
    time : ndarray (n,)
        Time from the start of the run [s].
    distance : ndarray (n,)
        Track distance of the vehicle reference point [m].
    displacement, velocity : ndarray (n, ndof)
        Independent DOFs relative to the track frame [m or rad], [m/s or rad/s]; columns named
        by ``dof_names`` (``carbody/lateral_displacement``, ``bogie_0/yaw_angle``,
        ``wheelset_2/lateral_displacement``) with units ``dof_units``.
    carbody_acceleration : ndarray (n, 3, 3)
        Car body floor specific force at the points ``carbody_points`` (front = above bogie 0,
        centre, rear), directions (longitudinal, lateral, vertical) in the car body frame,
        including the quasi-static curving acceleration and the gravity component from car
        body roll (what a passenger feels), minus the static 1 g vertical [m/s^2]. Shape
        (n, 0, 3) for models without a car body.
    bogie_lateral_acceleration : ndarray (n, n_bogies)
        Lateral specific force at the bogie frame centres [m/s^2].
    lateral_force : ndarray (n, n_wheelsets, 2)
        Y, lateral force of the rail on the wheel in track y: creep + normal-force lateral
        component + flange [N]; side 0 = left, 1 = right.
    vertical_force : ndarray (n, n_wheelsets, 2)
        Q, vertical wheel force, static + dynamic, > 0 in compression [N].
    longitudinal_creep_force, lateral_creep_force : ndarray (n, n_wheelsets, 2)
        Creep forces Fx, Fy in the contact plane [N].
    spin_moment : ndarray (n, n_wheelsets, 2)
        Spin creep moment Mz [N m].
    longitudinal_creepage, lateral_creepage : ndarray (n, n_wheelsets, 2)
        Creepages [1].
    spin_creepage : ndarray (n, n_wheelsets, 2)
        Spin creepage [1/m].
    normal_force : ndarray (n, n_wheelsets, 2)
        Normal contact force [N].
    wheel_rail_lateral_displacement : ndarray (n, n_wheelsets, 2)
        Lateral displacement of each wheel relative to its rail (alignment and gauge) [m].
    element_names : list of str
        Suspension element names (``primary_y_0_left``, ``secondary_bump_stop_1``, ...).
    element_force : ndarray (n, n_elements)
        Force of each element along its axis or line, or moment about its axis: the force on
        body j (body i receives the opposite), k d + c d' for a linear element [N or N m].
    element_deflection : ndarray (n, n_elements)
        Deflection (stroke) u_i - u_j of each element along its line [m or rad].
    normal_approach : ndarray (n, n_wheelsets, 2)
        Normal approach of the elastic real-profile contact (models B and C; 0 otherwise) [m].
    second_patch_normal_force : ndarray (n, n_wheelsets, 2) or None
        Normal force of each wheel's second Hertz patch (two-point contact of the elastic
        real-profile contact; None for other contacts) [N]. Then ``normal_force``, the creep
        forces and the creepages are the main patch's, ``lateral_force`` and
        ``vertical_force`` the wheel's totals.
    flange_patch_normal_force, flange_patch_lateral_force, flange_patch_vertical_force :
        ndarray (n, n_wheelsets, 2) or None
        The flange patch (the steeper of the wheel's carrying patches; the only one where a
        single patch carries the wheel): its normal force, and its own Y and Q (rail on wheel,
        track axes, as ``lateral_force``, ``vertical_force``) [N].
    flange_patch_contact_angle : ndarray (n, n_wheelsets, 2) or None
        Contact angle of the flange patch [rad].
    flange_patch_longitudinal_creep_force : ndarray (n, n_wheelsets, 2) or None
        Longitudinal creep force of the flange patch [N].
    second_patch_creep_force_longitudinal, second_patch_creep_force_lateral : ndarray (n,
        n_wheelsets, 2) or None
        Creep forces F_xi, F_eta of the second patch in its contact plane [N].
    second_patch_spin_moment : ndarray (n, n_wheelsets, 2) or None
        Spin moment of the second patch about its normal [N m].
    second_patch_creepage_longitudinal, second_patch_creepage_lateral,
    second_patch_creepage_spin : ndarray (n, n_wheelsets, 2) or None
        Creepages of the second patch [1, 1, 1/m] (0 where it carries no load): with its creep
        forces, its share of the wear number T gamma (thesis Eq. 14).
    static_axle_load : float
        Static vertical axle load [N].
    total_mass : float
        Vehicle mass [kg].
    speed : float
        Vehicle speed [m/s].
    status : str
        ``"ok"`` or ``"failed"``.
    reason : str
        Why a failed run was stopped (empty when ok).
    """

    time: np.ndarray
    distance: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    dof_names: list
    dof_units: list
    carbody_acceleration: np.ndarray
    carbody_points: list
    bogie_lateral_acceleration: np.ndarray
    lateral_force: np.ndarray
    vertical_force: np.ndarray
    longitudinal_creep_force: np.ndarray
    lateral_creep_force: np.ndarray
    spin_moment: np.ndarray
    longitudinal_creepage: np.ndarray
    lateral_creepage: np.ndarray
    spin_creepage: np.ndarray
    normal_force: np.ndarray
    wheel_rail_lateral_displacement: np.ndarray
    wheelset_names: list
    static_axle_load: float
    total_mass: float
    speed: float
    status: str = "ok"
    reason: str = ""
    internal_states: np.ndarray | None = None
    element_names: list = field(default_factory=list)
    element_force: np.ndarray | None = None
    element_deflection: np.ndarray | None = None
    normal_approach: np.ndarray | None = None
    second_patch_normal_force: np.ndarray | None = None
    flange_patch_normal_force: np.ndarray | None = None
    flange_patch_lateral_force: np.ndarray | None = None
    flange_patch_vertical_force: np.ndarray | None = None
    flange_patch_contact_angle: np.ndarray | None = None
    flange_patch_longitudinal_creep_force: np.ndarray | None = None
    second_patch_creep_force_longitudinal: np.ndarray | None = None
    second_patch_creep_force_lateral: np.ndarray | None = None
    second_patch_spin_moment: np.ndarray | None = None
    second_patch_creepage_longitudinal: np.ndarray | None = None
    second_patch_creepage_lateral: np.ndarray | None = None
    second_patch_creepage_spin: np.ndarray | None = None

    def dof(self, name: str) -> np.ndarray:
        """Displacement history of a named DOF, e.g. ``"wheelset_0/lateral_displacement"``."""
        return self.displacement[:, self.dof_names.index(name)]

    def dof_velocity(self, name: str) -> np.ndarray:
        """Velocity history of a named DOF [m/s or rad/s]."""
        return self.velocity[:, self.dof_names.index(name)]
