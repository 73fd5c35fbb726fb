"""Engine API: run one simulation, a batch of designs, or find a static equilibrium.

Divergence policy: :func:`run_simulation` raises :class:`bogie_cli.errors.SimulationDiverged`
by default (``on_divergence="raise"``); with ``on_divergence="return"`` it returns the output up
to the stop with ``status = "failed"`` and ``reason`` set, which studies record as a failed
design. :func:`run_batch` always returns statuses.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bogie_cli.engine import kernels
from bogie_cli.engine.model import AssembledModel, SimulationOutput
from bogie_cli.engine.validity import check_run
from bogie_cli.errors import InputError, SimulationDiverged
from bogie_cli.vehicle.codes import (
    C_BRAIL,
    CM_ELASTIC_TABLE,
    N_CONTACT_OUT,
    O2_FX,
    O2_FY,
    O2_MZ,
    O2_SPIN,
    O2_XIX,
    O2_XIY,
    O_APPROACH,
    O_FL_ANGLE,
    O_FL_FX,
    O_FL_N,
    O_FL_Q,
    O_FL_Y,
    O_FX,
    O_FY,
    O_MZ,
    O_N,
    O_N2,
    O_Q,
    O_SPIN,
    O_XIX,
    O_XIY,
    O_Y,
    O_YREL,
    ST_LATERAL,
    ST_LIFT,
    ST_NAN,
    ST_PENETRATION,
)


def _solver_values(solver: Any, model: AssembledModel | None = None, speed: float = 0.0,
                   shortest_wavelength: float = 3.0) -> tuple[float, float, float]:
    if solver is None:
        return 5.0e-4, 200.0, 0.05
    rate = float(solver.output_rate)
    if solver.time_step is None:
        from bogie_cli.engine.step_size import automatic_time_step

        if model is None or not speed > 0:
            raise InputError("an automatic time step needs the model and a positive speed",
                             field="solver.time_step")
        step = automatic_time_step(model, speed, rate, shortest_wavelength)
    else:
        step = float(solver.time_step)
    return step, rate, float(solver.max_lateral_displacement)


def _method(solver: Any) -> tuple[str, float, float]:
    if solver is None:
        return "rk4", 1e-6, 1e-9
    return (str(getattr(solver, "method", "rk4")), float(getattr(solver, "relative_tolerance",
                                                                 1e-6)),
            float(getattr(solver, "absolute_tolerance", 1e-9)))


def _decimation(h: float, rate: float) -> int:
    ratio = 1.0 / (rate * h)
    decim = int(round(ratio))
    if decim < 1 or abs(ratio - decim) > 1e-6 * ratio:
        raise InputError(
            f"output_rate {rate} Hz must divide the integration rate 1/time_step = {1 / h:g} Hz "
            "into a whole number of steps", field="solver.output_rate")
    return decim


def default_start_distance(model: AssembledModel) -> float:
    """Vehicle reference start so that the rearmost body is on the first track sample [m]."""
    return model.track_start - float(np.min(model.body_offsets))


def _check(model: AssembledModel, speed: float, duration: float, s0: float) -> None:
    if not speed > 0:
        raise InputError(f"speed must be > 0 m/s, got {speed}", field="speed")
    if not duration > 0:
        raise InputError(f"duration must be > 0 s, got {duration}", field="duration")
    front = s0 + speed * duration + float(np.max(model.body_offsets))
    if front > model.track_end + 1e-9:
        raise InputError(
            f"the track ends at {model.track_end:.1f} m but the front of the vehicle reaches "
            f"{front:.1f} m; lengthen the track or shorten the run", field="distance")


def track_following_state(model: AssembledModel, start_distance: float,
                          speed: float) -> np.ndarray:
    """Initial state with every body on the irregular track under it (for elastic contact).

    A model with rigid contact starts at rest (zeros): its wheelsets follow the rails by
    construction. With the elastic real-profile contact a wheel that starts at the design
    track's height while its rail is displaced by the irregularity is pressed in (or lifted)
    by the full irregularity, an impact that no settle distance should have to absorb. Here
    each body's independent lateral, vertical and roll coordinates start at the alignment,
    level and cross level at its station, with their rates V d/ds, so the wheels start on
    their rails at the static load.

    Parameters
    ----------
    model : AssembledModel
        Vehicle on a track.
    start_distance : float
        Track distance of the vehicle reference at t = 0 [m].
    speed : float
        Speed [m/s].

    Returns
    -------
    ndarray
        Initial state [SI]: zeros for models without elastic real-profile contact.
    """
    from bogie_cli.vehicle.codes import CM_ELASTIC_TABLE, TR_AL, TR_CL, TR_DERIV_SHIFT, TR_VL

    x0 = np.zeros(model.nstate)
    coi = model.arrays["coi"]
    if coi.shape[0] == 0 or not np.any(coi[:, 1] == CM_ELASTIC_TABLE):
        return x0
    rail_half = float(model.arrays["cof"][0][C_BRAIL])
    grid = model.track_start + model.track_step * np.arange(model.trk.shape[1])
    ndof = model.ndof
    values = {1: (TR_AL, 1.0), 2: (TR_VL, 1.0), 3: (TR_CL, 0.5 / rail_half)}
    done = set()
    for fi, j, kinematic, _force in model.arrays["tmap"]:
        # A body's own DOF (kinematic coefficient 1); the first body of a DOF sets it (axle
        # boxes share their wheelset's DOFs at the same station).
        coord, dof = int(fi) % 6, int(j)
        if coord not in values or kinematic != 1.0 or dof in done:
            continue
        done.add(dof)
        row, scale = values[coord]
        s = start_distance + model.body_offsets[int(fi) // 6]
        x0[dof] = scale * np.interp(s, grid, model.trk[row])
        x0[ndof + dof] = scale * speed * np.interp(s, grid, model.trk[row + TR_DERIV_SHIFT])
    return x0


#: Distance a wheel of the elastic real-profile contact may run without contact before the run
#: counts as failed (wheel lift): EN 14363 has no such limit for simulation; 1 m is about 15 ms
#: at 250 km/h, longer than the brief unloadings of a rough weld, shorter than a lift that
#: ends in a derailment [m].
WHEEL_LIFT_DISTANCE = 1.0


def _lateral_limit(model: AssembledModel, limit: float) -> float:
    """Largest wheel-rail lateral displacement of a valid run [m]: the solver's limit, and for
    elastic real-profile contact the end of the contact table (the flange top of the pair's
    tabulated range: beyond it the wheel climbs)."""
    from bogie_cli.vehicle.codes import C_CLEAR, CM_ELASTIC_TABLE

    coi, cof = model.arrays["coi"], model.arrays["cof"]
    elastic = coi[:, 1] == CM_ELASTIC_TABLE if coi.shape[0] else np.zeros(0, dtype=bool)
    if np.any(elastic):
        return min(limit, float(np.min(cof[elastic, C_CLEAR])))
    return limit


def _lift_reason(output: SimulationOutput, distance: float = WHEEL_LIFT_DISTANCE) -> str:
    """Reason of a run the kernel stopped on wheel lift, naming the wheel: the one with the
    lowest stored normal force over the last ``distance`` [m] (the kernel checks the unfiltered
    step values; the stored ones are anti-alias filtered)."""
    end = float(output.distance[-1]) if output.distance.size else 0.0
    last = output.distance >= end - distance
    if output.normal_force.size == 0 or not np.any(last):
        return f"wheel lift: a wheel had no contact over {distance:g} m (stopped at {end:.1f} m)"
    mean = output.normal_force[last].mean(axis=0)
    c, side = np.unravel_index(int(np.argmin(mean)), mean.shape)
    return (f"wheel lift: the {('left', 'right')[side]} wheel of {output.wheelset_names[c]} "
            f"had no contact over {distance:g} m, ending at {end:.1f} m of track")


def _penetration_reason(output: SimulationOutput) -> str:
    """Reason of a run the kernel stopped on a normal approach beyond the table's range, naming
    the wheel (the largest stored approach in the last samples), its wheelset, its lateral
    position on the rail and the distance: a wheel pressed that deep is usually running up its
    flange flank (small curvature, large approach), not sinking into the tread."""
    base = ("a wheel's normal approach exceeded the largest the contact table describes "
            "(vehicle.contact.maximum_approach)")
    approach = output.normal_approach
    if approach is None or approach.size == 0:
        return base + ": the wheel sank into the rail"
    end = float(output.distance[-1]) if output.distance.size else 0.0
    recent = approach[-min(5, approach.shape[0]):]
    c, side = np.unravel_index(int(np.argmax(np.max(recent, axis=0))), recent.shape[1:])
    lateral = float(output.wheel_rail_lateral_displacement[-1, c, side])
    return (f"{base}: the {('left', 'right')[side]} wheel of {output.wheelset_names[c]}, "
            f"{1e3 * lateral:+.1f} mm from its centred position on the rail (flange contact "
            f"beyond a few mm), at {end:.1f} m of track")


def _lateral_reason(output: SimulationOutput, limit: float) -> str:
    """Reason of a run the kernel stopped on the lateral limit, naming the wheel whose
    displacement relative to its rail is largest in the last sample, its wheelset and the
    distance."""
    base = (f"lateral displacement of a wheel relative to its rail exceeded {limit:.4g} m "
            "(wheel climb over the flange, or runaway hunting)")
    lateral = output.wheel_rail_lateral_displacement
    if lateral is None or lateral.size == 0 or not output.wheelset_names:
        return base
    c, side = np.unravel_index(int(np.argmax(np.abs(lateral[-1]))), lateral.shape[1:])
    # the flange that climbs is on the side the wheel moved to (y is positive to the left)
    side = 1 if lateral[-1, c, side] < 0.0 else 0
    end = float(output.distance[-1]) if output.distance.size else 0.0
    return (f"{base}: the {('left', 'right')[side]} wheel of {output.wheelset_names[c]} at "
            f"{1e3 * float(lateral[-1, c, side]):+.1f} mm (last stored sample), at {end:.1f} m "
            "of track")


def _named_reason(output: SimulationOutput, status: int, limit: float) -> str:
    """The kernel's stop reason with the wheel, wheelset and distance where the outputs say
    which (wheel lift, penetration, lateral limit); otherwise the output's reason."""
    if status == ST_LIFT:
        return _lift_reason(output)
    if status == ST_PENETRATION:
        return _penetration_reason(output)
    if status == ST_LATERAL:
        return _lateral_reason(output, limit)
    return output.reason


def _reason(model: AssembledModel, status: int, limit: float) -> str:
    if status == ST_NAN:
        return "state became non-finite (NaN/inf): unstable integration or diverging motion"
    if status == ST_LIFT:
        return f"wheel lift: a wheel had no contact over {WHEEL_LIFT_DISTANCE:g} m"
    if status == ST_PENETRATION:
        return ("a wheel's normal approach exceeded the largest the contact table describes "
                "(vehicle.contact.maximum_approach): the wheel sank into the rail")
    if status == ST_LATERAL:
        return (f"lateral displacement of a wheel relative to its rail exceeded {limit:.4g} m "
                "(wheel climb over the flange, or runaway hunting)")
    return ""


def _output(model: AssembledModel, speed: float, s0: float, t0: float, times, states, couts,
            accs, eouts, n: int, status: str, reason: str) -> SimulationOutput:
    topo = model.topology
    ndof = model.ndof
    names = topo.accelerometer_names
    car_idx = [i for i, nm in enumerate(names) if nm.startswith("carbody")]
    bog_idx = [i for i, nm in enumerate(names) if nm.startswith("bogie")]
    # One transposing copy of every contact output, field first: each field below is then a
    # C-contiguous view of it. A strided copy per field (eleven or seventeen of them, each
    # reading the whole interleaved buffer) cost 7 ms of a 2 km model A run, this one 2 ms;
    # the values are the same bits (issue 10 item 4).
    c = np.ascontiguousarray(np.moveaxis(couts[:n], -1, 0))
    e = np.ascontiguousarray(np.moveaxis(eouts[:n], -1, 0))
    # Two-point contact outputs exist only for the elastic real-profile contact (models B/C).
    coi = model.arrays["coi"]
    two_point = coi.shape[0] > 0 and bool(np.any(coi[:, 1] == CM_ELASTIC_TABLE))
    patch = {}
    if two_point:
        patch = dict(
            second_patch_normal_force=c[O_N2],
            flange_patch_normal_force=c[O_FL_N],
            flange_patch_lateral_force=c[O_FL_Y],
            flange_patch_vertical_force=c[O_FL_Q],
            flange_patch_contact_angle=c[O_FL_ANGLE],
            flange_patch_longitudinal_creep_force=c[O_FL_FX],
            second_patch_creep_force_longitudinal=c[O2_FX],
            second_patch_creep_force_lateral=c[O2_FY],
            second_patch_spin_moment=c[O2_MZ],
            second_patch_creepage_longitudinal=c[O2_XIX],
            second_patch_creepage_lateral=c[O2_XIY],
            second_patch_creepage_spin=c[O2_SPIN])
    return SimulationOutput(
        **patch,
        time=times[:n] - t0,
        distance=s0 + speed * (times[:n] - t0),
        displacement=states[:n, :ndof].copy(),
        velocity=states[:n, ndof:2 * ndof].copy(),
        dof_names=list(topo.dof_names),
        dof_units=list(topo.dof_units),
        carbody_acceleration=accs[:n][:, car_idx, :],
        carbody_points=[names[i] for i in car_idx],
        bogie_lateral_acceleration=accs[:n][:, bog_idx, 1],
        lateral_force=c[O_Y],
        vertical_force=c[O_Q],
        longitudinal_creep_force=c[O_FX],
        lateral_creep_force=c[O_FY],
        spin_moment=c[O_MZ],
        longitudinal_creepage=c[O_XIX],
        lateral_creepage=c[O_XIY],
        spin_creepage=c[O_SPIN],
        normal_force=c[O_N],
        wheel_rail_lateral_displacement=c[O_YREL],
        wheelset_names=list(topo.contact_names),
        static_axle_load=float(topo.static_axle_load),
        total_mass=float(topo.total_mass),
        speed=float(speed),
        status=status,
        reason=reason,
        internal_states=states[:n, 2 * ndof:].copy(),
        element_names=list(topo.element_names),
        element_force=e[0],
        element_deflection=e[1],
        normal_approach=c[O_APPROACH],
    )


def run_simulation(model: AssembledModel, speed: float, duration: float, solver: Any = None,
                   start_distance: float | None = None, initial_state: np.ndarray | None = None,
                   on_divergence: str = "raise",
                   shortest_wavelength: float = 3.0,
                   progress: np.ndarray | None = None) -> SimulationOutput:
    """Integrate the model at constant speed with fixed-step RK4 (compiled loop).

    Parameters
    ----------
    model : AssembledModel
        Vehicle on a track (``engine.assembly.assemble``).
    speed : float
        Vehicle speed [m/s].
    duration : float
        Simulated time [s].
    solver : SolverConfig or None
        ``time_step`` [s], ``output_rate`` [Hz], ``max_lateral_displacement`` [m]; None uses
        5e-4 s, 200 Hz, 0.05 m.
    start_distance : float or None
        Track distance of the vehicle reference at t = 0 [m]; default puts the rearmost body
        on the first track sample.
    initial_state : ndarray or None
        Initial state (displacements, velocities, internal states) [SI]; default at rest.
    on_divergence : str
        ``"raise"`` (SimulationDiverged) or ``"return"`` (status ``"failed"``).
    shortest_wavelength : float
        Shortest track wavelength in the excitation, for the automatic time step [m].
    progress : ndarray or None
        A float64 array of at least one value: the compiled loop writes the simulated time [s]
        reached into ``progress[0]`` after every step, without holding the interpreter lock,
        so another thread can show the run's progress (``cli.progress``). None: not watched.

    Returns
    -------
    SimulationOutput
    """
    progress = np.zeros(2) if progress is None else progress
    h, rate, limit = _solver_values(solver, model, speed, shortest_wavelength)
    limit = _lateral_limit(model, limit)
    method, rtol, atol = _method(solver)
    decim = _decimation(h, rate) if method == "rk4" else 1
    s0 = default_start_distance(model) if start_distance is None else float(start_distance)
    _check(model, speed, duration, s0)
    nsteps = int(round(duration / h))
    x0 = (track_following_state(model, s0, speed) if initial_state is None
          else np.asarray(initial_state, dtype=float).copy())
    if x0.shape != (model.nstate,):
        raise InputError(f"initial state must have {model.nstate} values, got {x0.shape}",
                         field="initial_state")
    t0 = s0 / speed
    if method == "dopri5":
        times, states, couts, accs, eouts, status, tstop, n, _nfev = kernels.integrate_dopri5(
            x0, t0, float(duration), 1.0 / rate, h, rtol, atol, float(speed),
            model.kernel_model(), limit, progress)
    else:
        times, states, couts, accs, eouts, status, tstop, n = kernels.integrate(
            x0, t0, h, nsteps, decim, float(speed), model.kernel_model(), limit,
            WHEEL_LIFT_DISTANCE, progress)
    reason = _reason(model, int(status), limit)
    out = _output(model, speed, s0, t0, times, states, couts, accs, eouts, int(n),
                  "ok" if status == 0 else "failed", reason)
    out.reason = _named_reason(out, int(status), limit)
    # Flange climb inside the table's range is checked on the outputs (engine.validity).
    check_run(model, out)
    if out.status != "ok" and on_divergence == "raise":
        raise SimulationDiverged(out.reason, float(out.time[-1]) if out.time.size else 0.0)
    return out


def run_batch(models: list[AssembledModel], speed: float, duration: float, solver: Any = None,
              start_distance: float | None = None,
              shortest_wavelength: float = 3.0,
              initial_state: np.ndarray | None = None) -> list[SimulationOutput]:
    """Run designs of one topology (same elements, different parameters) in one compiled call.

    Failed designs come back with ``status = "failed"`` and a reason; nothing is raised.

    Parameters
    ----------
    models : list of AssembledModel
        Designs with identical topology and track.
    speed : float
        Vehicle speed [m/s].
    duration : float
        Simulated time [s].
    solver : SolverConfig or None
        Solver settings.
    start_distance : float or None
        Start of the vehicle reference on the track [m].
    shortest_wavelength : float
        Shortest track wavelength in the excitation, for the automatic time step [m].
    initial_state : ndarray or None
        Initial state shared by every design [SI]; default at rest.
    """
    if not models:
        return []
    ref = models[0]
    if len(np.asarray(ref.arrays.get("ctl_i", ()))):
        # The batch integrator has no per-step controller update (kernels.integrate_batch):
        # the MR dampers' states and commands would stay at their initial values.
        raise InputError("run_batch cannot run controlled (semi-active) elements; run such "
                         "designs one by one (run)", field="vehicle.semi_active")
    for m in models[1:]:
        same = (m.arrays["eli"].shape == ref.arrays["eli"].shape
                and np.array_equal(m.arrays["eli"], ref.arrays["eli"])
                and np.array_equal(m.arrays["coi"], ref.arrays["coi"])
                and np.array_equal(m.arrays["tmap"][:, :2], ref.arrays["tmap"][:, :2]))
        if not same:
            raise InputError("run_batch needs designs of one topology", field="vehicle")
    h, rate, limit = _solver_values(solver, ref, speed, shortest_wavelength)
    if solver is not None and solver.time_step is None:
        # One step for the whole batch: the smallest any design needs.
        h = min(_solver_values(solver, m, speed, shortest_wavelength)[0] for m in models)
    decim = _decimation(h, rate)
    s0 = default_start_distance(ref) if start_distance is None else float(start_distance)
    _check(ref, speed, duration, s0)
    nsteps = int(round(duration / h))
    t0 = s0 / speed
    a = ref.arrays
    per_design = kernels.PER_DESIGN_FIELDS
    # Everything else is shared by the compiled batch call: designs may differ only in masses,
    # inertias, element parameters and contact parameters. A batch that varies anything else
    # (kinematic map coefficients, attachment geometry, force tables, contact tables, track)
    # would silently run design 0's values, so it is refused.
    for index, m in enumerate(models[1:], start=1):
        differing = [k for k in a if k not in per_design
                     and not np.array_equal(np.asarray(m.arrays[k]), np.asarray(a[k]))]
        if not np.array_equal(m.trk, ref.trk) or m.track_start != ref.track_start:
            differing.append("track")
        if differing:
            raise InputError(
                f"run_batch: design {index} differs from design 0 in {', '.join(differing)}; "
                "a batch may vary only masses, inertias, element and contact parameters "
                "(run such designs separately)", field="vehicle")
    stack = {k: np.stack([m.arrays[k] for m in models]) for k in per_design}
    x0 = (track_following_state(ref, s0, speed) if initial_state is None
          else np.asarray(initial_state, dtype=float).copy())
    if x0.shape != (ref.nstate,):
        raise InputError(f"initial state must have {ref.nstate} values, got {x0.shape}",
                         field="initial_state")
    batch = ref.kernel_model()._replace(**stack)
    limit = _lateral_limit(ref, limit)
    times, states, couts, accs, eouts, status, tstop, stored = kernels.integrate_batch(
        x0, t0, h, nsteps, decim, float(speed), batch, limit, WHEEL_LIFT_DISTANCE, np.zeros(2))
    out = []
    for d, m in enumerate(models):
        st = int(status[d])
        out.append(_output(m, speed, s0, t0, times[d], states[d], couts[d], accs[d],
                           eouts[d], int(stored[d]), "ok" if st == 0 else "failed",
                           _reason(m, st, limit)))
        out[-1].reason = _named_reason(out[-1], st, limit)
        check_run(m, out[-1])
    return out


def evaluate_rhs(model: AssembledModel, speed: float, state: np.ndarray, distance: float,
                 record: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """State derivative and contact outputs at one state, with the vehicle reference at
    ``distance`` [m] on the track (returns (dx/dt [SI], contact outputs (nc, 2, 10)))."""
    m = model.kernel_model()
    dx = np.zeros(model.nstate)
    cout = np.zeros((m.coi.shape[0], 2, N_CONTACT_OUT))
    work = np.zeros(kernels.work_size(m.bod.shape[0], m.ndof, m.stoff.shape[0]))
    eout = np.zeros((m.eli.shape[0], 2))
    kernels.rhs_call(distance / speed, np.asarray(state, dtype=float), float(speed), m, dx, cout,
                eout, record, work)
    return dx, cout


def equilibrium(model: AssembledModel, speed: float, distance: float,
                guess: np.ndarray | None = None) -> np.ndarray:
    """Displacements q with zero velocity and acceleration at a track position (steady curving).

    Solved with ``scipy.optimize.root`` (Levenberg-Marquardt, which tolerates the singular
    directions of free longitudinal motion) on the compiled right-hand side.

    Parameters
    ----------
    model : AssembledModel
        Vehicle on a track.
    speed : float
        Speed [m/s].
    distance : float
        Track distance of the vehicle reference [m]; the track must be uniform around it.
    guess : ndarray or None
        Initial displacements [SI].

    Returns
    -------
    ndarray (ndof,)
        Equilibrium displacements [m or rad].
    """
    from scipy.optimize import root

    ndof = model.ndof
    x = np.zeros(model.nstate)

    def residual(q):
        x[:ndof] = q
        dx, _ = evaluate_rhs(model, speed, x, distance)
        return dx[ndof:2 * ndof] * 1e-3

    q0 = np.zeros(ndof) if guess is None else np.asarray(guess, dtype=float)
    sol = root(residual, q0, method="lm", options={"xtol": 1e-14, "ftol": 1e-16,
                                                   "maxiter": 20000})
    return sol.x


def body_motion(model: AssembledModel, output: SimulationOutput, body: str
                ) -> tuple[np.ndarray, np.ndarray]:
    """All six coordinates of a body at the output samples, dependent ones included.

    Model A wheelsets, for instance, have only lateral and yaw DOFs; their roll (thesis Eq. 1
    plus cross level) and vertical displacement (vertical level) follow from the kinematic map
    and the track, which this function evaluates like the kernel does.

    Parameters
    ----------
    model : AssembledModel
        The model that produced ``output``.
    output : SimulationOutput
        The run.
    body : str
        Body name, e.g. ``"wheelset_0"``, ``"carbody"``.

    Returns
    -------
    displacement, velocity : ndarray (n, 6)
        (x, y, z, roll, pitch, yaw) relative to the track frame at the body's station [m, rad]
        and their rates [m/s, rad/s].
    """
    from bogie_cli.vehicle.codes import TR_DERIV_SHIFT

    topo = model.topology
    if body not in topo.body_names:
        raise InputError(f"unknown body {body!r}; the model has {', '.join(topo.body_names)}",
                         field="body")
    b = topo.body_names.index(body)
    n = output.time.size
    disp = np.zeros((n, 6))
    vel = np.zeros((n, 6))
    for fi, j, ck, _cf in model.arrays["tmap"]:
        if int(fi) // 6 == b:
            disp[:, int(fi) % 6] += ck * output.displacement[:, int(j)]
            vel[:, int(fi) % 6] += ck * output.velocity[:, int(j)]
    s = output.distance + model.body_offsets[b]
    grid = model.track_start + model.track_step * np.arange(model.trk.shape[1])
    for fi, row, coef in model.arrays["pmap"]:
        if int(fi) // 6 == b:
            disp[:, int(fi) % 6] += coef * np.interp(s, grid, model.trk[int(row)])
            vel[:, int(fi) % 6] += coef * output.speed * np.interp(
                s, grid, model.trk[int(row) + TR_DERIV_SHIFT])
    return disp, vel
