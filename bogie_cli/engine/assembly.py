"""Assembly: the one place a validated vehicle (pydantic) and a track become kernel arrays."""

from __future__ import annotations

from typing import Any

import numpy as np

from bogie_cli.engine.model import AssembledModel, tangent_track, track_arrays
from bogie_cli.errors import InputError
from bogie_cli.vehicle.model_a import ModelAParameters, build_model_a
from bogie_cli.vehicle.topology import ContactParameters, Topology
from bogie_cli.vehicle.wheelset import build_wheelset


def contact_parameters(contact: Any, rail_half_distance: float = 0.75) -> ContactParameters:
    """Contact parameters from a validated ``ContactConfig``."""
    return ContactParameters(
        rolling_radius=contact.rolling_radius,
        conicity=contact.conicity,
        half_contact_distance=contact.half_contact_distance,
        f11=contact.creep_coefficient_longitudinal,
        f22=contact.creep_coefficient_lateral,
        f23=contact.creep_coefficient_spin_lateral,
        f33=contact.creep_coefficient_spin,
        friction_coefficient=contact.friction_coefficient,
        law=contact.creep_law,
        gravitational_stiffness=contact.gravitational_stiffness,
        spin_creep=contact.spin_creep,
        flange_clearance=contact.flange.clearance,
        flange_stiffness=contact.flange.stiffness,
        normal_contact=contact.normal_contact,
        hertz_coefficient=contact.hertz_coefficient,
        normal_damping=contact.normal_damping,
        rail_half_distance=rail_half_distance,
        contact_angle=contact.contact_angle,
    )


def _sd(block: Any) -> dict:
    return {axis: (getattr(block, name).stiffness, getattr(block, name).damping)
            for axis, name in (("x", "longitudinal"), ("y", "lateral"), ("z", "vertical"))}


def build_topology(vehicle: Any, rail_half_distance: float = 0.75,
                   contact_table: Any = None) -> Topology:
    """Topology of a validated vehicle (``VehicleConfig`` or one of its members).

    ``contact_table`` (a ``ContactTable``) is required when ``contact.normal_contact`` is
    ``table`` (single wheelset only).
    """
    v = getattr(vehicle, "root", vehicle)
    cp = contact_parameters(v.contact, rail_half_distance)
    if cp.normal_contact == "table":
        if contact_table is None:
            raise InputError("contact.normal_contact: table needs a contact table built from "
                             "wheel and rail profiles", field="vehicle.contact.normal_contact")
        if v.model != "wheelset":
            raise InputError("real-profile contact tables are supported for the single "
                             "wheelset only (model A uses conical contact, thesis Eq. 1)",
                             field="vehicle.contact.normal_contact")
        cp.normal_contact = "rigid"  # replaced by "table" in build_wheelset
    if v.model == "model_a":
        if cp.normal_contact != "rigid":
            raise InputError("model A supports only contact.normal_contact: rigid (its "
                             "wheelsets have lateral and yaw DOF, thesis Eq. 1)",
                             field="vehicle.contact.normal_contact")
        g = v.geometry
        p = ModelAParameters(
            carbody_mass=v.carbody.mass,
            carbody_inertia=(v.carbody.roll_inertia, v.carbody.pitch_inertia,
                             v.carbody.yaw_inertia),
            carbody_height=v.carbody.cg_height,
            frame_mass=v.bogie_frame.mass,
            frame_inertia=(v.bogie_frame.roll_inertia, v.bogie_frame.pitch_inertia,
                           v.bogie_frame.yaw_inertia),
            frame_height=v.bogie_frame.cg_height,
            wheelset_mass=v.wheelset.mass,
            wheelset_inertia=(v.wheelset.roll_inertia, v.wheelset.pitch_inertia,
                              v.wheelset.yaw_inertia),
            half_wheelbase=g.half_wheelbase,
            half_bogie_distance=g.half_bogie_distance,
            primary_half_spacing=g.primary_half_spacing,
            secondary_half_spacing=g.secondary_half_spacing,
            primary_height=g.primary_height,
            secondary_height=g.secondary_height,
            floor_height=g.floor_height,
            primary=_sd(v.primary),
            secondary=_sd(v.secondary),
            secondary_yaw_stiffness=v.secondary.yaw_stiffness,
            anti_roll_stiffness=v.secondary.anti_roll_stiffness,
            contact=cp,
        )
        return build_model_a(p, name=v.name)
    if v.model == "wheelset":
        w = v.wheelset
        return build_wheelset(
            w.mass, (w.roll_inertia, w.pitch_inertia, w.yaw_inertia), cp, v.static_axle_load,
            support=v.support, lateral_stiffness=v.restraint.lateral_stiffness,
            yaw_stiffness=v.restraint.yaw_stiffness,
            lateral_damping=v.restraint.lateral_damping,
            yaw_damping=v.restraint.yaw_damping, primary=_sd(v.primary),
            primary_half_spacing=v.primary_half_spacing, frame=v.frame, name=v.name,
            contact_table=contact_table if v.contact.normal_contact == "table" else None)
    raise InputError(f"unknown vehicle model {v.model!r}; expected model_a or wheelset",
                     field="vehicle.model")


def assemble(vehicle: Any, track: Any = None, contact_table: Any = None) -> AssembledModel:
    """Assemble a validated vehicle on a track.

    Parameters
    ----------
    vehicle : VehicleConfig or Topology
        Validated vehicle, or an already built topology.
    track : TrackTables or None
        Sampled track (``bogie_cli.track.tables.TrackTables`` or any object with the same
        fields); None gives 1 km of perfect tangent track.
    contact_table : ContactTable or None
        Real-profile contact geometry for ``contact.normal_contact: table``.

    Returns
    -------
    AssembledModel
    """
    rail_half = 0.75
    if track is not None:
        rail_half = 0.5 * float(getattr(track, "rail_centre_distance", 1.5))
    topo = vehicle if isinstance(vehicle, Topology) else build_topology(vehicle, rail_half,
                                                                        contact_table)
    if track is None:
        trk, start, step = tangent_track()
    else:
        start, step = float(track.start), float(track.step)
        if not step > 0:
            raise InputError(f"track step must be > 0 m, got {step}", field="track.step")
        trk = track_arrays(start, step, track.curvature, track.cant_angle,
                           track.lateral_alignment, track.vertical_level, track.cross_level,
                           track.gauge_deviation)
    arrays = topo.arrays()
    if not np.all(np.isfinite(arrays["minv"])):
        raise InputError("the vehicle's mass matrix is singular", field="vehicle")
    return AssembledModel(topology=topo, arrays=arrays, trk=trk, track_start=start,
                          track_step=step)
