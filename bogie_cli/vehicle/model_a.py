"""Model A (thesis Fig. 1): car body and two bogie frames with 6 DOF each, four wheelsets with
lateral displacement and yaw (26 DOF). Wheelset roll follows thesis Eq. 1, phi = (lambda/b) y
relative to the rails plus the cross level; wheelset height follows the vertical level, so the
primary vertical suspension carries the vertical track excitation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bogie_cli.units import GRAVITY
from bogie_cli.vehicle.codes import TR_AL, TR_CL, TR_VL
from bogie_cli.vehicle.topology import ContactParameters, Topology


@dataclass
class ModelAParameters:
    """Model A data, SI units (defaults: Manchester benchmark vehicle 1, REFERENCES 1.1).

    Masses [kg], inertias (roll, pitch, yaw) [kg m^2], lengths [m], stiffnesses [N/m] or
    [N m/rad], dampings [N s/m]. Primary values are per axle box, secondary per side.
    """

    carbody_mass: float = 32000.0
    carbody_inertia: tuple = (56800.0, 1.97e6, 1.97e6)
    carbody_height: float = 1.8
    frame_mass: float = 2615.0
    frame_inertia: tuple = (1722.0, 1476.0, 3067.0)
    frame_height: float = 0.6
    wheelset_mass: float = 1813.0
    wheelset_inertia: tuple = (1120.0, 112.0, 1120.0)
    half_wheelbase: float = 1.28
    half_bogie_distance: float = 9.5
    primary_half_spacing: float = 1.0
    secondary_half_spacing: float = 1.0
    primary_height: float = 0.46
    secondary_height: float = 0.8275
    floor_height: float = 1.2
    primary: dict = field(default_factory=lambda: {
        "x": (31391e3, 15e3), "y": (3884e3, 2e3), "z": (1220e3, 4e3)})
    secondary: dict = field(default_factory=lambda: {
        "x": (160e3, 0.0), "y": (160e3, 32e3), "z": (430e3, 20e3)})
    secondary_yaw_stiffness: float = 10.5e3
    anti_roll_stiffness: float = 940e3
    contact: ContactParameters = field(default_factory=ContactParameters)


def build_model_a(p: ModelAParameters, name: str = "model_a") -> Topology:
    """Topology of model A from its parameters."""
    topo = Topology(name=name)
    cp = p.contact
    r0 = cp.rolling_radius
    car = topo.add_body("carbody", p.carbody_mass, p.carbody_inertia, 0.0, p.carbody_height)
    frames = []
    for k, sign in enumerate((1.0, -1.0)):
        frames.append(topo.add_body(f"bogie_{k}", p.frame_mass, p.frame_inertia,
                                    sign * p.half_bogie_distance, p.frame_height))
    total = p.carbody_mass + 2 * p.frame_mass + 4 * p.wheelset_mass
    wheel_load = total * GRAVITY / 8.0
    topo.static_axle_load = 2.0 * wheel_load
    a = p.half_wheelbase
    d1, d2 = p.primary_half_spacing, p.secondary_half_spacing
    index = 0
    for k, fr in enumerate(frames):
        frame_offset = topo.bodies[fr][4]
        for sign in (1.0, -1.0):
            ws = topo.add_body(f"wheelset_{index}", p.wheelset_mass, p.wheelset_inertia,
                               frame_offset + sign * a, r0, dofs=("y", "yaw"))
            jy = len(topo.dof_names) - 2
            # Thesis Eq. 1: roll follows the lateral displacement relative to the rails
            # (kinematic only: the rails carry the roll reaction through the normal forces).
            topo.couple(ws, "roll", jy, cp.conicity / cp.half_contact_distance, 0.0)
            topo.prescribe(ws, "roll", TR_AL, -cp.conicity / cp.half_contact_distance)
            topo.prescribe(ws, "roll", TR_CL, 0.5 / cp.rail_half_distance)
            topo.prescribe(ws, "z", TR_VL, 1.0)
            for side, sy in (("left", d1), ("right", -d1)):
                pf = (sign * a, sy, p.primary_height - p.frame_height)
                pw = (0.0, sy, p.primary_height - r0)
                for axis in ("x", "y", "z"):
                    kk, cc = p.primary[axis]
                    topo.spring_damper(f"primary_{axis}_{index}_{side}", fr, pf, ws, pw, axis,
                                       kk, cc)
            topo.contact(f"wheelset_{index}", ws, cp, wheel_load)
            index += 1
        for side, sy in (("left", d2), ("right", -d2)):
            pc = (frame_offset, sy, p.secondary_height - p.carbody_height)
            pb = (0.0, sy, p.secondary_height - p.frame_height)
            for axis in ("x", "y", "z"):
                kk, cc = p.secondary[axis]
                topo.spring_damper(f"secondary_{axis}_{k}_{side}", car, pc, fr, pb, axis, kk, cc)
            topo.torsion(f"secondary_yaw_{k}_{side}", car, fr, "yaw", p.secondary_yaw_stiffness)
        topo.torsion(f"anti_roll_{k}", car, fr, "roll", p.anti_roll_stiffness)
    zf = p.floor_height - p.carbody_height
    topo.accelerometer("carbody_floor_front", car, (p.half_bogie_distance, 0.0, zf))
    topo.accelerometer("carbody_floor_centre", car, (0.0, 0.0, zf))
    topo.accelerometer("carbody_floor_rear", car, (-p.half_bogie_distance, 0.0, zf))
    for k, fr in enumerate(frames):
        topo.accelerometer(f"bogie_{k}", fr, (0.0, 0.0, 0.0))
    return topo
