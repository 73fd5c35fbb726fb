"""Semi-active primary dampers in a vehicle topology, and their recorded outputs.

:func:`apply_semi_active` turns the primary dampers chosen by ``vehicle.semi_active`` (per
direction and axle box, models A, B and C) into controlled ``E_MR_DAMPER`` elements
(:meth:`bogie_cli.vehicle.topology.Topology.controlled_damper`): damper model and parameter
set, control law, sensors. Primary elements are named ``primary_<axis>_<wheelset>_<side>``
with the bogie frame as body i (the law's upper mass) and the wheelset or axle box as body j.

:func:`controlled_outputs` reads back the damper force [N], stroke [m], command [1] and
absorbed power F x' [W] of every controlled element from a run's internal states (the
controller states are stored at every output sample, as sampled: the engine's anti-alias
filter of the element outputs does not apply to them).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from bogie_cli.control.dampers import D_BOUC_WEN, bouc_wen_preyield_stiffness
from bogie_cli.control.laws import (
    LAW_SIGNALS,
    S_AS,
    S_AU,
    S_VREL,
    S_VS,
    S_VU,
    S_XREL,
    S_XS,
    S_XU,
    law_code,
    law_parameters,
)
from bogie_cli.control.layout import (
    CS_COMMAND,
    CS_FORCE,
    CS_POWER,
    CS_RATE,
    CS_STROKE,
    Q_ACCELERATION,
    Q_DISPLACEMENT,
    Q_VELOCITY,
    SRC_BODY,
    SRC_ELEMENT,
    SRC_POINT_I,
    SRC_POINT_J,
)
from bogie_cli.control.parameters import MODEL_CODES, SHIPPED_SET, load_damper_set
from bogie_cli.control.sensors import sensor_parameters
from bogie_cli.errors import InputError

_PRIMARY = re.compile(r"^primary_([xyz])_(\d+)_(left|right)$")
# Bouc-Wen pre-yield stiffness must be resolved by the explicit step (dampers module note).
MAX_BOUC_WEN_STEP = 2.0e-3  # [s]


def _signals(measure_at: str, frame: int, lower: int) -> list:
    upper = (SRC_BODY, frame) if measure_at == "bodies" else (SRC_POINT_I, -1)
    below = (SRC_BODY, lower) if measure_at == "bodies" else (SRC_POINT_J, -1)
    return [(S_XS, *upper, Q_DISPLACEMENT), (S_VS, *upper, Q_VELOCITY),
            (S_AS, *upper, Q_ACCELERATION), (S_XU, *below, Q_DISPLACEMENT),
            (S_VU, *below, Q_VELOCITY), (S_AU, *below, Q_ACCELERATION),
            (S_XREL, SRC_ELEMENT, -1, Q_DISPLACEMENT), (S_VREL, SRC_ELEMENT, -1, Q_VELOCITY)]


def _noise(sensor: Any, quantity: int) -> float:
    return {Q_DISPLACEMENT: sensor.displacement_noise, Q_VELOCITY: sensor.velocity_noise,
            Q_ACCELERATION: sensor.acceleration_noise}[quantity]


def apply_semi_active(topology: Any, vehicle: Any, solver: Any, seed: int,
                      scenario_file: str | None = None) -> int:
    """Replace the primary dampers chosen by ``vehicle.semi_active`` by controlled dampers.

    Parameters
    ----------
    topology : Topology
        Built vehicle topology, modified in place.
    vehicle : VehicleConfig
        Validated vehicle (its ``semi_active`` list; absent or empty changes nothing).
    solver : SolverConfig
        Solver settings: the fixed time step sets the sensor delays in steps [s].
    seed : int
        Scenario seed of the sensor noise [1].
    scenario_file : str or None
        Scenario file (relative damper-set paths, error messages).

    Returns
    -------
    int
        Number of controlled elements added.

    Raises
    ------
    InputError
        For a missing time step, an adaptive solver, an unknown axle box, a damper set
        without the named damper or model, or an element chosen twice.
    """
    entries = list(getattr(getattr(vehicle, "root", vehicle), "semi_active", None) or [])
    if not entries:
        return 0
    file = str(scenario_file) if scenario_file else None
    if solver is None or solver.time_step is None:
        raise InputError("semi-active dampers need a fixed solver.time_step (the controller "
                         "samples once per step; at most 2e-3 s for bouc_wen).", file=file,
                         field="solver.time_step")
    if getattr(solver, "method", "rk4") != "rk4":
        raise InputError("semi-active dampers need solver.method: rk4 (their discrete "
                         "states advance once per fixed step).", file=file,
                         field="solver.method")
    h = float(solver.time_step)
    primaries = {}
    for index, name in enumerate(topology.element_names):
        match = _PRIMARY.match(name)
        if match:
            axis, wheelset, side = match.groups()
            primaries[(axis, f"{wheelset}_{side}")] = index
    boxes = sorted({box for _, box in primaries})
    taken: dict[int, int] = {}
    base = Path(file).resolve().parent if file else Path.cwd()
    sets: dict[Path, dict] = {}
    channel = 0
    for k, entry in enumerate(entries):
        where = f"vehicle.semi_active.{k}"
        path = SHIPPED_SET if entry.damper_set is None else (base / entry.damper_set)
        if path not in sets:
            try:
                sets[path] = load_damper_set(path)
            except InputError as error:
                raise InputError(f"damper set {entry.damper_set}: {error.message}", file=file,
                                 field=f"{where}.damper_set") from None
        chosen = boxes if entry.axle_boxes == "all" else list(entry.axle_boxes)
        for box in chosen:
            if box not in boxes:
                raise InputError(f"unknown axle box '{box}'; expected one of "
                                 f"{', '.join(boxes)} or all.", file=file,
                                 field=f"{where}.axle_boxes")
        for axis in entry.directions:
            set_name = entry.set_names.get(axis)
            models = sets[path].get(set_name) if set_name else None
            if models is None or entry.damper_model not in models or "two_state" not in models:
                raise InputError(f"the damper set has no damper '{set_name}' with the "
                                 f"{entry.damper_model} and two_state models (direction "
                                 f"{axis}).", file=file, field=f"{where}.set_names")
            row = models[entry.damper_model]
            if entry.damper_model == "bouc_wen" and h > MAX_BOUC_WEN_STEP:
                stiffness = bouc_wen_preyield_stiffness(row, 1.0)
                raise InputError(f"solver.time_step {h:g} s is too long for the bouc_wen "
                                 f"damper (pre-yield stiffness {stiffness:.3g} N/m); use "
                                 f"{MAX_BOUC_WEN_STEP:g} s or less.", file=file,
                                 field="solver.time_step")
            two = models["two_state"]
            lp = entry.law_parameters
            lrow = law_parameters(float(two[0]), float(two[1]), gain=lp.gain, ratio=lp.ratio,
                                  threshold=lp.threshold, stiffness=lp.stiffness,
                                  deadband=lp.deadband)
            for box in chosen:
                e = primaries.get((axis, box))
                if e is None:
                    continue
                if e in taken:
                    raise InputError(f"the primary damper {topology.element_names[e]} is "
                                     f"chosen by semi_active entries {taken[e]} and {k}.",
                                     file=file, field=f"{where}.axle_boxes")
                taken[e] = k
                frame, lower = topology.eli[e][1], topology.eli[e][2]
                used = LAW_SIGNALS[law_code(entry.law)]
                sensors = []
                for signal, source, body, quantity in _signals(entry.measure_at, frame, lower):
                    # every signal keeps its noise channel whether the law reads it or not,
                    # so a sensor's draws do not depend on which other signals are sampled
                    if signal in used:
                        sensors.append((signal, source, body, quantity, sensor_parameters(
                            entry.sensor.delay, h, _noise(entry.sensor, quantity),
                            entry.sensor.lowpass_time_constant, seed, channel)))
                    channel += 1
                try:
                    topology.controlled_damper(e, MODEL_CODES[entry.damper_model], row,
                                               law_code(entry.law), lrow, sensors)
                except ValueError as error:
                    raise InputError(str(error), file=file, field=where) from None
    return len(taken)


def controlled_outputs(model: Any, output: Any) -> dict[str, dict[str, np.ndarray]]:
    """Damper force, stroke, command and absorbed power of every controlled element.

    Parameters
    ----------
    model : AssembledModel
        The assembled model of the run.
    output : SimulationOutput
        The run's outputs (``internal_states`` hold the controller states).

    Returns
    -------
    dict
        Element name -> ``force`` [N] (damper only, positive in tension), ``stroke`` [m],
        ``stroke_rate`` [m/s], ``command`` [1], ``power`` [W] (F x', positive when the damper
        dissipates),
        ``voltage`` [V] (Bouc-Wen filtered voltage u, NaN for other models).
    """
    topo = model.topology
    result: dict[str, dict[str, np.ndarray]] = {}
    states = output.internal_states
    if states is None:
        return result
    for ints, _floats in topo.controllers:
        damper, _law, element, offset = ints[0], ints[1], ints[2], ints[3]
        name = topo.element_names[element]
        block = states[:, offset:]
        result[name] = {
            "force": block[:, CS_FORCE].copy(), "stroke": block[:, CS_STROKE].copy(),
            "stroke_rate": block[:, CS_RATE].copy(),
            "command": block[:, CS_COMMAND].copy(), "power": block[:, CS_POWER].copy(),
            "voltage": (block[:, 2].copy() if damper == D_BOUC_WEN
                        else np.full(block.shape[0], np.nan)),
        }
    return result


def write_controlled(h5: Any, model: Any, output: Any) -> None:
    """Store the controlled elements' outputs beside their element force and deflection
    (``elements/<name>/damper_force``, ``command``, ``damper_power``)."""
    from bogie_cli.io.hdf5 import write_dataset

    if model is None or not getattr(model.topology, "controllers", None):
        return
    for name, values in controlled_outputs(model, output).items():
        group = h5.require_group(f"elements/{name}")
        write_dataset(group, "damper_force", values["force"], "N",
                      f"semi-active damper force of {name}, positive in tension (sampled "
                      "at the output steps, not anti-alias filtered)")
        write_dataset(group, "command", values["command"], "1",
                      f"normalised damper command of {name} (0 off, 1 on; sampled)")
        write_dataset(group, "damper_power", values["power"], "W",
                      f"power absorbed by the damper of {name} (F x', > 0 dissipates; "
                      "sampled)")

