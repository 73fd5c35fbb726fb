"""bogie_cli.control: semi-active MR damper physics, on/off control laws and the sensor model.

Everything here is pure compiled functions of plain floats and arrays (numba ``njit(cache=True)``),
so the engine kernel can call them inside its time loop; parameters are float rows, internal
states explicit float rows.

* :mod:`~bogie_cli.control.dampers`: models ``D_LINEAR``, ``D_BOUC_WEN`` (Spencer et al. 1997,
  REFERENCES 5.1), ``D_BINGHAM``, ``D_TWO_STATE`` (REFERENCES 5.2); ``damper_force``,
  ``damper_force_corrected``, ``damper_derivative``, ``damper_advance``,
  ``bouc_wen_preyield_stiffness``.
* :mod:`~bogie_cli.control.laws`: ``command(law, params, signals) -> [0, 1]``, 18 laws (12
  on/off incl. passive-on/off and swapped-mass variants, 6 clipped continuous), ``S_*`` signal
  and ``P_*`` parameter columns, sign conventions and sources.
* :mod:`~bogie_cli.control.sensors`: ``sensor_measure`` (delay ring buffer, counter-based seeded
  white noise, first-order low-pass).
* :mod:`~bogie_cli.control.parameters`: named fields <-> rows, railway scaling, the damper set
  YAML (``scenarios/dampers/railway/mr_primary.yaml``).
* The reference implementation of the whole loop is
  :func:`bogie_cli.benchmarks.quarter_car._run` (compiled, tested).

How the engine carries a controller (implemented)
-------------------------------------------------
* :mod:`~bogie_cli.control.layout`: column layout of the controller table ``ctl_i``/``ctl_f``,
  the sensor map ``smap_i``/``smap_f`` and the controller states (kernel model fields).
* :mod:`~bogie_cli.control.elements`: ``apply_semi_active`` turns the primary dampers chosen
  by ``vehicle.semi_active`` (per direction x/y/z and axle box ``<wheelset>_<side>``; models
  A, B, C) into ``E_MR_DAMPER`` elements (``Topology.controlled_damper``); ``controlled_outputs``
  reads damper force, stroke, command and absorbed power back from a run;
  ``write_controlled`` stores them in the result file (``elements/<name>/damper_force``,
  ``command``, ``damper_power``).

**Element.** ``E_MR_DAMPER`` (``vehicle/codes.py``) along axis 0-2 between body i (the law's
upper mass: the bogie frame) and body j (axle box / wheelset), so the deflection d = u_i - u_j
is the stroke x_rel of :mod:`laws` and :mod:`dampers`. Force k d + F, F from
``damper_force_corrected`` (tension positive); the element's damping column is 0, its ``aux``
column its controller row.

**States.** Per controller ``N_CTL_STATES`` after the DOF velocities: the damper states (y, z,
u), the stroke and stroke rate at the start of the step, the held command, and the damper
force and absorbed power at the last step end; then one state row per sensor (header and the
delay ring buffer). All are discrete: the right-hand side gives them zero rates, so the RK4
stages see them as constants (``integrate``'s stage and update loops stop before them when they
form the tail of the state vector, as they do) and the checkpointed state holds them.

**Per step** (``engine.kernels._control_step``, called by ``integrate`` after each RK4 update
and once before the first step): (1) advance the damper states over the step just taken with
``damper_advance`` along the actual stroke and rate at its two ends (cubic Hermite between
them, sub-stepped: stable for the stiff Bouc-Wen states), with the command held over the step;
(2) sample the ``S_*`` signals the law reads (``laws.LAW_SIGNALS``; the others have no sensor
row and read zero) through their sensors: the element's stroke and rate, and the displacement,
velocity and acceleration along the element axis of the two damper points
(``measure_at: damper_points``) or body reference points (``bodies``) in the track frame;
accelerations come from the last RK4 stage's derivative, without the track frame's own
acceleration; (3) evaluate the law: the command of the next step; (4) store stroke, rate,
command, force and power. Each RK4 stage of the next step advances a copy of the
start-of-step damper states to the stage's time (0, h/2, h/2, h) along the Hermite stroke from
the step start to the stage's own stroke and rate, sub-stepped as in ``damper_advance``, and
evaluates the force of those states (``damper_stage_force``; the stage's time offset is the
stage slot of the kernel's scratch array, set by ``integrate``): the stage force is a function
of the stage's state, as if the states were integrated with the bodies, without RK4's stability
limit on the stiff Bouc-Wen z. (Until issue 11's follow-up the stages used the held states
corrected to first order for the stroke travelled, ``damper_force_corrected``: that leaves out
the relaxation of z within the step, 1.6e3 1/s at the on state, and is first order in h; it is
kept for single right-hand-side evaluations outside the integrator, e.g. a Jacobian.)

**Model B at 1 ms** (issue 11; measured on curve_r150_model_b, passive-on in z, reference
dampers 2033 / 7469 N s/m). The divergence at 8.2 s at 1 ms found with the first Paper C run
was not the dampers' doing alone: it reproduces only on the contact table as it was before the
refinement near contact jumps (``simulation.JUMP_REFINEMENT`` = 1), where the *passive*
vehicle also degenerates at 1 ms (150-260 Hz content of wheelset 0's normal forces from about
50 kN to 0.6-1.6 MN rms from 6.5 s on, stability rms 7761 N against 1003 N at 0.25 ms, wear
energy rms +52 %); the old stage scheme then sank a wheel, this one runs on. On the refined
table both schemes run at 1 ms, and this one converges: damper force rms 333.32 / 333.50 /
333.53 N at 1 / 0.5 / 0.25 ms (the old one 328.5 / 331.0 / 332.2 N, first order), N_MV
0.9443 / 0.9439 / 0.9439 (old 0.923 / 0.933 / 0.938). Every damper model under every law in
x, y and z (165 cases, R 150 m, 250 m) runs at 1 ms. The dampers no longer set the step;
the passive vehicle does: its automatic step in R 150 m is 0.36 ms (the wheelsets' spin on
the creep forces, -3618 1/s at 17.2 m/s, which RK4 amplifies 3.17 times per step at 1 ms
and damps to 0.29 at 0.5 ms when the creep is unsaturated), so a 1 ms run in the slow curves
relies on the creep saturation of curving; the coarse-table breakdown above is the vehicle's.

**Step size and solver.** A fixed ``solver.time_step`` and ``method: rk4`` are required (the
sensor delay is a whole number of steps); at most 2 ms for Bouc-Wen
(``bouc_wen_preyield_stiffness``: 3.6e7 N/m vertical for the railway set, 4.7e7 N/m for the
Spencer set at 2.25 V). ``engine.step_size`` does not yet count that stiffness.

**Numba cache caveat.** ``cache=True`` keys a function's cache on its own file: a caller
compiled into another file (the kernel, the quarter car) keeps a stale copy of these functions
and of module constants such as ``SUBSTEP_RATE_LIMIT`` after they change, until its own file
changes or the cache directory is cleared.
"""
