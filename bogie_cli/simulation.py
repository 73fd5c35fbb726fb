"""The one orchestrator of a run: scenario -> track + model -> engine -> metrics -> HDF5 file.

Used by ``bogie simulate`` and, through :func:`evaluate_scenario_metrics`, by every study. A
diverging run is not an exception here: its outcome carries ``status = "failed"`` and the reason;
the result file is still written (with the time histories up to the stop), and studies record the
design as failed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bogie_cli.config.scenario import LoadedScenario, load_scenario
from bogie_cli.errors import InputError, SimulationDiverged
from bogie_cli.post.common import Metric, Skipped

__all__ = [
    "RunOutcome",
    "build_model",
    "compute_metrics",
    "contact_table_for",
    "evaluate_scenario_metrics",
    "initial_state_for",
    "postprocess_file",
    "run_scenario",
    "simulate_to_file",
    "write_result",
]

#: Margin of track sampled behind the last and ahead of the first body [m].
TRACK_MARGIN = 10.0

#: Rate names of DOF quantities, for the stored state histories.
_RATE_NAMES = {
    "longitudinal_displacement": "longitudinal_velocity",
    "lateral_displacement": "lateral_velocity",
    "vertical_displacement": "vertical_velocity",
    "roll_angle": "roll_rate",
    "pitch_angle": "pitch_rate",
    "yaw_angle": "yaw_rate",
}

_DESCRIPTIONS = {
    "lateral_force": ("N", "Y: lateral force of the rail on the wheel in track y (creep + normal "
                      "force + flange)"),
    "vertical_force": ("N", "Q: vertical wheel force, static + dynamic, > 0 in compression"),
    "creep_force_longitudinal": ("N", "Longitudinal creep force F_xi in the contact plane"),
    "creep_force_lateral": ("N", "Lateral creep force F_eta in the contact plane"),
    "spin_moment": ("N m", "Spin creep moment M_xi_eta"),
    "creepage_longitudinal": ("1", "Longitudinal creepage nu_xi"),
    "creepage_lateral": ("1", "Lateral creepage nu_eta"),
    "creepage_spin": ("1/m", "Spin creepage phi_xi_eta"),
    "normal_force": ("N", "Normal contact force"),
    "wheel_rail_lateral_displacement": ("m", "Lateral displacement of the wheel relative to its "
                                        "rail"),
}

_OUTPUT_FIELDS = {
    "lateral_force": "lateral_force",
    "vertical_force": "vertical_force",
    "creep_force_longitudinal": "longitudinal_creep_force",
    "creep_force_lateral": "lateral_creep_force",
    "spin_moment": "spin_moment",
    "creepage_longitudinal": "longitudinal_creepage",
    "creepage_lateral": "lateral_creepage",
    "creepage_spin": "spin_creepage",
    "normal_force": "normal_force",
    "wheel_rail_lateral_displacement": "wheel_rail_lateral_displacement",
}

#: Two-point contact datasets of the elastic real-profile contact (models B/C), written only
#: for those runs: stored name -> (SimulationOutput attribute, units, description).
_PATCH_FIELDS = {
    "second_patch_normal_force": ("second_patch_normal_force", "N",
                                  "Normal force of the wheel's second Hertz patch (two-point "
                                  "contact); normal_force is the main patch's"),
    "flange_patch_normal_force": ("flange_patch_normal_force", "N",
                                  "Normal force of the flange patch (the steeper of the "
                                  "wheel's carrying patches)"),
    "flange_patch_lateral_force": ("flange_patch_lateral_force", "N",
                                   "Y of the flange patch alone: its lateral force of the rail "
                                   "on the wheel in track y"),
    "flange_patch_vertical_force": ("flange_patch_vertical_force", "N",
                                    "Q of the flange patch alone: its vertical force, > 0 in "
                                    "compression"),
    "flange_patch_contact_angle": ("flange_patch_contact_angle", "rad",
                                   "Contact angle of the flange patch"),
    "flange_patch_longitudinal_creep_force": ("flange_patch_longitudinal_creep_force", "N",
                                              "Longitudinal creep force of the flange patch"),
    **{f"second_patch_{name}": (f"second_patch_{name}", units, f"{text} of the wheel's second "
                                "Hertz patch (0 where it carries no load), for its share of "
                                "the wear number")
       for name, units, text in (
           ("creep_force_longitudinal", "N", "Longitudinal creep force F_xi"),
           ("creep_force_lateral", "N", "Lateral creep force F_eta in the contact plane"),
           ("spin_moment", "N m", "Spin moment about the normal"),
           ("creepage_longitudinal", "1", "Longitudinal creepage nu_xi"),
           ("creepage_lateral", "1", "Lateral creepage nu_eta"),
           ("creepage_spin", "1/m", "Spin creepage phi"))},
}
#: The second patch's inputs of the wear number, in ``wear_metrics``'s ``second_patch`` order.
_SECOND_PATCH_WEAR = tuple(f"second_patch_{name}" for name in (
    "creep_force_longitudinal", "creep_force_lateral", "spin_moment", "creepage_longitudinal",
    "creepage_lateral", "creepage_spin", "normal_force"))


@dataclass
class RunOutcome:
    """What one run produced.

    Attributes
    ----------
    output : SimulationOutput
        Time histories (up to the stop for a failed run).
    metrics : dict of str to Metric
        ``"group.name"`` -> metric; what was not computed is listed in ``skipped``.
    status : str
        ``"ok"`` or ``"failed"``.
    reason : str
        Why a failed run stopped.
    skipped : dict of str to str
        Metric (``"safety.stability_rms"``), group (``"comfort"``) or ``"all"`` -> why it was
        not computed (e.g. a record too short for EN 12299 blocks).
    track : TrackTables
        The sampled track the run used.
    model : AssembledModel
        The assembled vehicle on the track the run used.
    time_step : float
        Integration step the stored run used [s].
    time_step_note : str
        Set when a run with the automatic step failed and was repeated at half of it
        (:func:`run_scenario`): the first run's step and reason.
    """

    output: Any
    metrics: dict[str, Metric]
    status: str
    reason: str
    skipped: dict[str, str] = field(default_factory=dict)
    track: Any = None
    model: Any = None
    time_step: float = math.nan
    time_step_note: str = ""

    @property
    def topology(self) -> Any:
        """The vehicle topology (body names and offsets) of the run."""
        return None if self.model is None else self.model.topology

    def metric_values(self) -> dict[str, float]:
        """``{"comfort.nmv": value, ...}`` for studies [SI units of each metric]."""
        return {name: float(metric.value) for name, metric in self.metrics.items()}




def _profile_path(name: str, loaded: LoadedScenario, field_name: str) -> Path:
    from bogie_cli.io.profile_files import SHIPPED_PROFILES

    path = Path(name)
    candidates = [path] if path.is_absolute() else [
        (loaded.vehicle_dir or loaded.base_dir) / path,
        (loaded.source.resolve().parent / path) if loaded.source else path,
        SHIPPED_PROFILES / path,
    ]
    for candidate in candidates:
        if candidate.exists():
            return candidate
    raise InputError(
        f"profile file '{name}' not found (looked in "
        f"{', '.join(str(c.parent) for c in candidates)}).",
        file=str(loaded.source) if loaded.source else None,
        field=f"vehicle.contact.profiles.{field_name}",
    )


#: Refinement of the elastic contact's table near contact jumps (grid step / 5) [1].
JUMP_REFINEMENT = 5


def contact_table_for(loaded: LoadedScenario):
    """Real-profile contact table of the scenario's vehicle, or None for conical contact.

    Built by the contact-geometry pre-processor (``contact.geometry``) from the vehicle's
    ``contact.profiles`` on the track's nominal gauge, as GENSYS's KPF or SIMPACK's profile
    tables are before the time integration.
    """
    from bogie_cli.contact.geometry import parse_inclination
    from bogie_cli.io.contact_cache import profile_contact_table

    config = loaded.config
    contact = config.vehicle.contact
    one_car = config.vehicle.model in ("model_b", "model_c")
    if not one_car and contact.normal_contact not in ("table", "elastic_table"):
        return None
    profiles = contact.profiles
    files: dict[str, Any] = {
        "wheel": _profile_path(profiles.wheel, loaded, "wheel"),
        "rail": _profile_path(profiles.rail, loaded, "rail"),
    }
    for slot in ("wheel_right", "rail_right"):
        name = getattr(profiles, slot)
        if name:
            files[slot] = _profile_path(name, loaded, slot)
    try:
        inclination = parse_inclination(profiles.inclination)
    except (ValueError, InputError) as error:
        raise InputError(f"rail inclination: {error}", field="vehicle.contact.profiles.inclination",
                         file=str(loaded.source) if loaded.source else None) from None
    # The elastic contact (models B/C, the elastic wheelset) interpolates the table linearly in
    # the time loop: near a contact jump (tread -> flange root -> flank) a coarse grid blends two
    # branches into contact angles neither has (36 deg between 36 and 61 at R 150 m). The table
    # is solved exactly on a 5x finer step within two steps of every jump (contact.geometry.
    # refine_near_jumps; 4e-4 rad from a directly solved fine table).
    refinement = JUMP_REFINEMENT if one_car or contact.normal_contact == "elastic_table" else 1
    # Through the on-disk cache (io.contact_cache): the profiles are read and the table searched
    # only the first time this profile pair and these settings are met.
    return profile_contact_table(
        **files, gauge=config.track.gauge, back_to_back=profiles.back_to_back,
        wheel_radius=contact.rolling_radius, inclination=inclination,
        y_max=profiles.lateral_range, points=profiles.points, jump_refinement=refinement)


def build_model(loaded: LoadedScenario):
    """Sample the track over the run and assemble the vehicle on it.

    Returns
    -------
    model : AssembledModel
        Kernel arrays of the vehicle on the sampled track.
    tables : TrackTables
        The sampled track.
    """
    from bogie_cli.engine.assembly import assemble, build_topology
    from bogie_cli.track_build import build_track_tables

    config = loaded.config
    table = contact_table_for(loaded)
    topology = build_topology(config.vehicle, 0.5 * config.track.rail_centre_distance, table)
    from bogie_cli.control.elements import apply_semi_active

    apply_semi_active(topology, config.vehicle, config.solver, config.seed,
                      str(loaded.source) if loaded.source else None)
    offsets = np.array([body[4] for body in topology.bodies], dtype=float)
    rear, front = float(offsets.min()), float(offsets.max())
    start = rear - TRACK_MARGIN
    length = config.run_distance + front + TRACK_MARGIN - start
    arguments = dict(length=length, step=config.track_step, seed=config.seed,
                     base_dir=loaded.base_dir, start=start,
                     file=str(loaded.source) if loaded.source else None, field_prefix="track")
    key = _track_key(config.track, arguments)
    tables = _TRACKS.get(key) if key is not None else None
    if tables is None:
        tables = build_track_tables(config.track, **arguments)
        if key is not None:
            _remember_track(key, tables)
    return assemble(topology, tables), tables


#: Sampled tracks of this process by every input of their synthesis: the designs of a study
#: share their scenario's track (same seed, same track), which is synthesised once per worker
#: process instead of once per design (issue 10 item 4). Most recent last.
_TRACKS: dict[str, Any] = {}
#: Tracks kept (a study alternates between a few scenarios at most) [1].
_TRACKS_KEPT = 4


def _track_key(track: Any, arguments: Mapping[str, Any]) -> str | None:
    """Every input of ``build_track_tables`` as text, or None when a file cannot be checked.

    A measured irregularity file enters with its size and modification time, so a file
    rewritten between two runs of one process is read again.
    """
    import json

    try:
        parts: dict[str, Any] = {"track": track.model_dump(mode="json")}
    except Exception:  # noqa: BLE001 - not a validated config: build without the memo
        return None
    for name, value in arguments.items():
        parts[name] = float(value).hex() if isinstance(value, float) else (
            None if value is None else str(value))
    measured = getattr(getattr(track, "irregularities", None), "file", None)
    if measured is not None:
        path = Path(measured)
        if not path.is_absolute() and arguments.get("base_dir") is not None:
            path = Path(arguments["base_dir"]) / path
        try:
            stat = path.stat()
        except OSError:
            return None  # the build reports the missing file with its message
        parts["measured_file"] = [str(path.resolve()), stat.st_size, stat.st_mtime_ns]
    return json.dumps(parts, sort_keys=True)


def _remember_track(key: str, tables: Any) -> None:
    # Shared by later runs: read-only, so no caller can change another run's track in place.
    for name in ("curvature", "cant_angle", "lateral_alignment", "vertical_level",
                 "cross_level", "gauge_deviation"):
        array = getattr(tables, name, None)
        if isinstance(array, np.ndarray):
            array.setflags(write=False)
    _TRACKS.pop(key, None)
    _TRACKS[key] = tables
    while len(_TRACKS) > _TRACKS_KEPT:
        _TRACKS.pop(next(iter(_TRACKS)))


def compute_metrics(output: Any, loaded: LoadedScenario) -> tuple[dict[str, Metric], dict]:
    """Comfort, safety and wear metrics of a run, after the settle distance.

    Returns
    -------
    metrics : dict of str to Metric
        Keyed ``"comfort.nmv"``, ``"safety.track_shift_force"``, ``"wear.energy_rms"`` ...
    skipped : dict of str to str
        What could not be computed and why: a metric (``"safety.stability_rms"``), a group
        (``"comfort"``) or ``"all"``. A post-processor that raises is recorded here too, so
        the finished run is still written.
    """
    from bogie_cli.post.comfort import comfort_metrics
    from bogie_cli.post.safety import CARBODY_METRICS, safety_metrics
    from bogie_cli.post.wear import wear_metrics

    config = loaded.config
    post = config.post
    sample_rate = float(config.solver.output_rate)
    keep = output.distance >= output.distance[0] + post.settle_distance
    if keep.size and np.all(np.diff(output.distance) > 0.0):
        # Along increasing distance the kept samples are a tail: a slice gives views, where the
        # mask copied every history the metrics read (4 ms of a 2 km model A run).
        # The accelerations are strided (accelerometer axis outermost): they are still copied,
        # C-ordered as the mask gave them, since the order of the sums in the metrics follows
        # the layout (the values stay bitwise those of the masked copies).
        keep = slice(int(np.argmax(keep)) if keep[-1] else keep.size, None)
    metrics: dict[str, Metric] = {}
    skipped: dict[str, str] = {}

    def add(group: str, compute: Any, *args: Any, **kwargs: Any) -> None:
        # A metric that cannot be computed, or a post-processor that fails, is recorded as
        # skipped with its reason: it never discards the finished simulation (issue 14 item 9).
        try:
            computed = compute(*args, **kwargs)
        except InputError as error:
            skipped[group] = error.message
            return
        except Exception as error:  # noqa: BLE001 - a failed post-processor must not lose the run
            skipped[group] = f"post-processing failed ({type(error).__name__}: {error})"
            return
        for name, entry in computed.items():
            if isinstance(entry, Skipped):
                skipped[f"{group}.{name}"] = entry.reason
            else:
                metrics[f"{group}.{name}"] = entry

    if output.distance[keep].size < 2:
        return metrics, {"all": "the run is shorter than the settle distance"}
    has_carbody = output.carbody_acceleration.shape[1] > 0
    carbody = np.ascontiguousarray(output.carbody_acceleration[keep]) if has_carbody else None
    if has_carbody:
        add("comfort", comfort_metrics, carbody, sample_rate, list(output.carbody_points),
            block_duration=post.comfort.block_duration, percentile=post.comfort.percentile)
    else:
        skipped["comfort"] = "the model has no car body"
    bogie_mass = None
    bogie_acc = None
    bogie_points = None
    if output.bogie_lateral_acceleration.shape[1] > 0:
        bogie_acc = np.ascontiguousarray(output.bogie_lateral_acceleration[keep])
        bogie_points = getattr(output, "bogie_points", None)
        # m+ of the simplified stability limit (12 - m+/5) is the bogie mass [t] (REFERENCES 7,
        # [U]): frame and its two wheelsets, not the frame alone.
        bogie_mass = float(config.vehicle.bogie_frame.mass + 2.0 * config.vehicle.wheelset.mass)
    add("safety", safety_metrics,
        output.distance[keep], output.lateral_force[keep], output.vertical_force[keep],
        float(output.static_axle_load), sample_rate,
        hunting_frequency=post.safety.hunting_frequency,
        bogie_lateral_acceleration=bogie_acc, bogie_mass=bogie_mass,
        alpha=1.0 if post.safety.vehicle_category == "passenger" else 0.85,
        cutoff=post.safety.low_pass_frequency, bogie_points=bogie_points,
        carbody_acceleration=carbody,
        carbody_points=list(output.carbody_points) if has_carbody else None)
    if not has_carbody:
        skipped.update({f"safety.{name}": "the model has no car body" for name in CARBODY_METRICS})
    add("wear", wear_metrics,
        output.time[keep], output.speed, output.longitudinal_creep_force[keep],
        output.lateral_creep_force[keep], output.spin_moment[keep],
        output.longitudinal_creepage[keep], output.lateral_creepage[keep],
        output.spin_creepage[keep], output.normal_force[keep],
        wear_coefficient=post.wear.wear_coefficient, hardness=post.wear.hardness,
        second_patch=_second_patch_wear(output, keep))
    return metrics, skipped


def _second_patch_wear(output: Any, keep: np.ndarray) -> tuple | None:
    """The second patch's wear inputs (two-point contact of models B/C), None without them
    (other contacts, files written before they were stored)."""
    values = [getattr(output, name, None) for name in _SECOND_PATCH_WEAR]
    return None if any(v is None for v in values) else tuple(v[keep] for v in values)


def shortest_wavelength(track: Any) -> float:
    """Shortest wavelength the track excites, for the automatic time step [m].

    The band edge of synthesised irregularities; 3 m (the usual lower band edge of ERRI B176
    synthesis) for measured or absent irregularities, whose content the resampling to the track
    grid limits anyway.
    """
    irregularities = getattr(track, "irregularities", None)
    return float(getattr(irregularities, "wavelength_min", 3.0) or 3.0)


#: Pre-flight limits of one run (issue 14 item 3): a run beyond them is refused before any
#: allocation with its estimate in the message. Memory: stored histories plus the sampled track
#: (the machine this was tuned on has 2 cores and shares its memory between users) [bytes].
MAX_RUN_MEMORY = 4 * 1024**3
#: Integration steps of one fixed-step run (5e7 steps of model A take about 1.6 h here) [1].
MAX_RUN_STEPS = 50_000_000
#: Bytes per stored output sample: states and rates, ten contact quantities per wheel,
#: accelerations (model A, 26 DOF: 1.9 kB measured) [bytes].
OUTPUT_BYTES_PER_SAMPLE = 2048
#: Bytes per sample of the track grid (curvature, cant, four irregularities, 48 B measured) [bytes].
TRACK_BYTES_PER_SAMPLE = 64
#: Wall time of one RK4 step of model A on the 2-core machine, only for the message [s].
SECONDS_PER_STEP = 1.2e-4


def preflight(loaded: LoadedScenario, model: Any = None,
              step_cache: bool = False) -> dict[str, float]:
    """Estimate a run's memory and integration steps and refuse it beyond the limits.

    Called before anything is allocated (without ``model``: output samples, track samples,
    steps of a fixed ``solver.time_step``) and again after assembly (with ``model``: the steps
    of the automatic time step, which depends on the model's stiffest eigenvalue).

    Parameters
    ----------
    loaded : LoadedScenario
        The validated scenario.
    model : AssembledModel, optional
        The assembled vehicle, for the automatic time step.
    step_cache : bool
        Read the automatic time step from the on-disk cache of :mod:`bogie_cli.io.step_cache`
        (and store it there); the step is the same bitwise.

    Returns
    -------
    dict
        ``output_samples``, ``track_samples``, ``synthesis_points`` (irregularity FFT grid),
        ``memory`` [bytes] and, when known, ``time_step`` [s] and ``steps`` [1].

    Raises
    ------
    InputError
        If the estimate exceeds :data:`MAX_RUN_MEMORY` or :data:`MAX_RUN_STEPS`; the message
        gives the estimate, the limit and the field to change.
    """
    config = loaded.config
    solver = config.solver
    file = str(loaded.source) if loaded.source else None
    duration, distance = float(config.run_duration), float(config.run_distance)
    output_samples = duration * float(solver.output_rate) + 1.0
    track_samples = (distance + 2.0 * TRACK_MARGIN + 50.0) / float(config.track_step)
    memory = output_samples * OUTPUT_BYTES_PER_SAMPLE + track_samples * TRACK_BYTES_PER_SAMPLE
    synthesis = _synthesis_points(config.track, distance)
    estimate: dict[str, float] = {"output_samples": output_samples,
                                  "track_samples": track_samples, "memory": memory,
                                  "synthesis_points": synthesis}
    if not math.isfinite(memory) or memory > MAX_RUN_MEMORY:
        if track_samples * TRACK_BYTES_PER_SAMPLE > output_samples * OUTPUT_BYTES_PER_SAMPLE:
            field, advice = "track_step", "a larger track_step or a shorter distance"
        elif config.distance is not None and config.speed < 1.0:
            field, advice = "speed", "a higher speed (the run lasts distance/speed)"
        elif float(solver.output_rate) > 2000.0:
            field, advice = "solver.output_rate", "a lower solver.output_rate"
        else:
            field = "distance" if config.distance is not None else "duration"
            advice = f"a shorter {field} (or a lower solver.output_rate)"
        raise InputError(
            f"the run would need about {_size(memory)} of memory ({output_samples:.3g} stored "
            f"samples: {duration:.4g} s at {float(solver.output_rate):g} Hz; "
            f"{track_samples:.3g} track samples: {distance:.4g} m every "
            f"{float(config.track_step):g} m), more than the limit of {_size(MAX_RUN_MEMORY)}; "
            f"use {advice}.", file=file, field=field)
    if synthesis * SYNTHESIS_BYTES_PER_POINT > MAX_RUN_MEMORY:
        raise InputError(
            f"synthesising the irregularities would need about "
            f"{_size(synthesis * SYNTHESIS_BYTES_PER_POINT)} of memory ({synthesis:.3g} FFT "
            f"points: period over wavelength_min), more than the limit of "
            f"{_size(MAX_RUN_MEMORY)}; use a larger wavelength_min or a shorter period.",
            file=file, field="track.irregularities." + (
                "period" if config.track.irregularities.period > 1.0e6 else "wavelength_min"))
    if getattr(solver, "method", "rk4") != "rk4":
        return estimate  # dopri5 chooses its own steps (at most one per output sample)
    step = solver.time_step
    if step is None and model is not None:
        from bogie_cli.engine.step_size import automatic_time_step

        arguments = (float(config.speed), float(solver.output_rate),
                     shortest_wavelength(config.track))

        def compute() -> float:
            with np.errstate(all="ignore"):
                return automatic_time_step(model, *arguments)

        try:
            if step_cache:
                from bogie_cli.io.step_cache import cached_step

                step = cached_step(model, *arguments, compute)
            else:
                step = compute()
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            step = 0.0
        if not (math.isfinite(step) and step > 0):
            raise InputError(
                "no usable automatic time step: the linearised model's eigenvalues are not "
                "finite (check the masses, inertias and stiffnesses for values near 0 or "
                "enormous), or give solver.time_step.", file=file, field="solver.time_step")
    if step is None:
        return estimate
    steps = duration / float(step)
    estimate.update(time_step=float(step), steps=steps)
    if not math.isfinite(steps) or steps > MAX_RUN_STEPS:
        automatic = solver.time_step is None
        why = (" (the automatic step: the model's stiffest mode, check masses and inertias "
               "for tiny values)" if automatic else "")
        raise InputError(
            f"the run would take {steps:.3g} integration steps of {float(step):.3g} s"
            f"{why} over {duration:.4g} s, about {_duration(steps * SECONDS_PER_STEP)}; the "
            f"limit is {MAX_RUN_STEPS:.3g} steps. Use a larger solver.time_step or a shorter "
            "run.", file=file, field="solver.time_step")
    return estimate


#: Bytes per point of the irregularity synthesis grid (complex spectrum and real grid per
#: channel, four channels) [bytes].
SYNTHESIS_BYTES_PER_POINT = 4 * 24


def _synthesis_points(track: Any, distance: float) -> float:
    """FFT points of the PSD irregularity synthesis (``track.irregularities.synthesise_channel``).

    The realisation's period doubles until it covers the run; the grid resolves the shortest
    wavelength with the synthesis' oversampling [1].
    """
    from bogie_cli.track.irregularities import OVERSAMPLING

    irregularities = getattr(track, "irregularities", None)
    shortest = getattr(irregularities, "wavelength_min", None)
    period = getattr(irregularities, "period", None)
    if not shortest or not period:
        return 0.0
    span = distance + 2.0 * TRACK_MARGIN + 50.0
    if math.isfinite(span) and span > period:
        period *= 2.0 ** math.ceil(math.log2(span / period))
    return float(period) * OVERSAMPLING / float(shortest)


def _size(bytes_: float) -> str:
    if not math.isfinite(bytes_):
        return "an unbounded amount"
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if bytes_ >= scale:
            return f"{bytes_ / scale:.3g} {unit}"
    return f"{bytes_:.3g} bytes"


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "forever"
    for unit, scale in (("years", 3.15e7), ("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def initial_state_for(loaded: LoadedScenario, model: Any, start_distance: float = 0.0
                      ) -> np.ndarray | None:
    """Initial state of the scenario's ``initial_conditions`` (None when it has none).

    Each condition is added to the track-following start (``engine.simulate.
    track_following_state``: bodies on the irregular track, at rest for rigid contact), so a
    kick ``{dof: wheelset_0/lateral_velocity, value: 0.1}`` is a lateral velocity relative to
    the track.

    Parameters
    ----------
    loaded : LoadedScenario
        The validated scenario.
    model : AssembledModel
        The vehicle on the scenario's track.
    start_distance : float
        Track distance of the vehicle reference at t = 0 [m].

    Raises
    ------
    InputError
        A ``dof`` that is not an independent coordinate (or its rate) of the model.
    """
    from bogie_cli.engine.simulate import track_following_state

    config = loaded.config
    if not config.initial_conditions:
        return None
    names = list(model.topology.dof_names)
    rates = {}
    for index, name in enumerate(names):
        body, _, quantity = name.partition("/")
        rates[f"{body}/{_RATE_NAMES.get(quantity, quantity + '_rate')}"] = index
    state = track_following_state(model, start_distance, float(config.speed))
    for number, condition in enumerate(config.initial_conditions):
        if condition.dof in names:
            state[names.index(condition.dof)] += condition.value
        elif condition.dof in rates:
            state[model.ndof + rates[condition.dof]] += condition.value
        else:
            bodies = sorted({name.partition("/")[0] for name in names})
            body = condition.dof.partition("/")[0]
            own = [name.partition("/")[2] for name in names if name.startswith(body + "/")]
            what = (f"{body} has the coordinates {', '.join(own)} and their rates "
                    f"({', '.join(_RATE_NAMES.get(q, q + '_rate') for q in own)})" if own else
                    f"the bodies are {', '.join(bodies)}")
            raise InputError(
                f"initial condition {condition.dof!r} is not a state of the "
                f"{config.vehicle.model} vehicle; expected 'body/coordinate': {what}.",
                file=str(loaded.source) if loaded.source else None,
                field=f"initial_conditions.{number}.dof")
    return state


def run_scenario(loaded: LoadedScenario, phase: Any = None,
                 progress: np.ndarray | None = None, step_cache: bool = False) -> RunOutcome:
    """Simulate a loaded scenario and post-process it (a failed run is an outcome, not raised).

    ``phase(name, info)``, when given, is called as each phase starts (``assembling``,
    ``integrating`` with the preflight estimate, the simulated ``duration`` [s], ``speed``
    [m/s] and ``start_time`` [s], ``post-processing``). ``progress``, a float64 array, gets
    the simulated time [s] reached after every step of the compiled loop
    (``engine.simulate.run_simulation``), for a watcher thread (``cli.progress.RunProgress``).
    ``step_cache`` reads the automatic time step from its on-disk cache (:func:`preflight`):
    ``bogie simulate`` does, studies (a new vehicle in every design) do not.

    Raises
    ------
    InputError
        If :func:`preflight` refuses the run's size (before anything is allocated).
    """
    from bogie_cli.engine.simulate import run_simulation
    from bogie_cli.numba_start import start_numba

    # Before the first compiled call of the process (preflight's automatic step): cached
    # kernels load without numba's registries and scipy.linalg (numba_start: 0.3 + 0.2 s).
    start_numba()
    config = loaded.config
    phase = phase or (lambda name, info: None)
    preflight(loaded)
    phase("assembling", {})
    model, tables = build_model(loaded)
    estimate = preflight(loaded, model, step_cache)
    # The run starts at distance 0, so at time 0 (engine.simulate: t0 = s0 / speed).
    phase("integrating", {**estimate, "duration": float(config.run_duration),
                          "speed": float(config.speed), "start_time": 0.0})
    solver = config.solver
    automatic = solver.time_step is None and "time_step" in estimate
    if automatic:
        # The automatic step preflight has just computed from the model's eigenvalues: the
        # engine would repeat the same analysis (a study pays it once per design, not twice).
        solver = solver.model_copy(update={"time_step": estimate["time_step"]})

    def integrate(settings: Any) -> Any:
        return run_simulation(model, config.speed, config.run_duration, settings,
                              start_distance=0.0, initial_state=initial_state_for(loaded, model),
                              on_divergence="return",
                              shortest_wavelength=shortest_wavelength(config.track),
                              progress=progress)

    output = integrate(solver)
    note = ""
    if output.status != "ok" and automatic:
        # The automatic step is chosen from the model linearised at rest (engine.step_size);
        # creep coefficients grow with the dynamic wheel load, so a run can leave RK4's
        # stability region where the linearisation did not (seen once in 606 Paper D model C
        # runs: wheel lift at 0.4 s with 1 ms, a normal run with 0.5 and 0.25 ms). Such a
        # failure is numerical, a physical one (climb, lift while hunting) repeats at any
        # step: the run is repeated once at half the step, and the result says so.
        first_step, first_reason = float(solver.time_step), output.reason
        solver = solver.model_copy(update={"time_step": first_step / 2.0})
        output = integrate(solver)
        note = (f"repeated at {float(solver.time_step):.6g} s: with the automatic step "
                f"{first_step:.6g} s the run failed ({first_reason})")
    step = float(solver.time_step) if solver.time_step is not None else math.nan
    if output.status != "ok":
        return RunOutcome(output, {}, "failed", output.reason, {"all": "run diverged"}, tables,
                          model, step, note)
    phase("post-processing", {})
    metrics, skipped = compute_metrics(output, loaded)
    outcome = RunOutcome(output, metrics, "ok", "", skipped, tables, model, step, note)
    if config.post.wear_ecfa:
        from bogie_cli.wear_in_run import add_ecfa_wear

        add_ecfa_wear(loaded, outcome, metrics, skipped)
    return outcome


_COORDINATES = ("longitudinal_displacement", "lateral_displacement", "vertical_displacement",
                "roll_angle", "pitch_angle", "yaw_angle")
_COORDINATE_UNITS = ("m", "m", "m", "rad", "rad", "rad")


def _write_dependent_coordinates(states, output: Any, model: Any) -> None:
    """Store the wheelsets' dependent coordinates (model A: roll from thesis Eq. 1 and cross
    level, height from the vertical level), so every wheelset has its full pose
    q = [x y z psi phi theta] (thesis Eq. 25) for the wear post-processor."""
    from bogie_cli.engine.simulate import body_motion
    from bogie_cli.io.hdf5 import write_dataset

    for wheelset in output.wheelset_names:
        if wheelset not in model.topology.body_names:
            continue
        displacement, velocity = body_motion(model, output, wheelset)
        group = states.require_group(wheelset)
        for index, (quantity, units) in enumerate(zip(_COORDINATES, _COORDINATE_UNITS,
                                                      strict=True)):
            if quantity in group:
                continue
            dataset = write_dataset(group, quantity, displacement[:, index], units,
                                    f"{quantity.replace('_', ' ')} of {wheelset} relative to the "
                                    "track frame (dependent coordinate, kinematic constraint)")
            dataset.attrs["dependent"] = True
            rate = write_dataset(group, _RATE_NAMES[quantity], velocity[:, index], f"{units}/s",
                                 f"time derivative of {quantity.replace('_', ' ')} of "
                                 f"{wheelset} (dependent coordinate)")
            rate.attrs["dependent"] = True


def _write_static_approach(states, model: Any) -> None:
    """Mark the wheelsets on elastic contact with their wheels' static approach [m].

    On the elastic real-profile contact (models B and C, the elastic wheelset) a wheelset's
    vertical coordinate is measured from the rigid contact position and the kernel adds the
    static approach delta_0 to every wheel's normal approach (``engine.kernels.
    _elastic_table_contact``: the wheels carry their static load at z = 0). A reader that
    places the wheelset on the profiles itself (the wear post-processor's contact search and
    Hertz law) must sink it by delta_0 to see the contact the run saw; without it the Hertz
    loads of ``bogie wear`` on a model B run were about a tenth of the run's. The stored state
    stays as integrated (it restarts runs); the attribute ``static_approach`` [m] of
    ``vertical_displacement`` says by how much.
    """
    for name, approach in static_approaches(model).items():
        if name in states and "vertical_displacement" in states[name]:
            states[name]["vertical_displacement"].attrs["static_approach"] = approach
            states[name]["vertical_displacement"].attrs["static_approach_units"] = "m"


def static_approaches(model: Any) -> dict[str, float]:
    """``{wheelset: static approach delta_0 [m]}`` of the wheelsets on elastic table contact
    (what :func:`_write_static_approach` stores; ``wear_in_run`` shows the same)."""
    from bogie_cli.vehicle.codes import C_DELTA0, CM_ELASTIC_TABLE

    coi = np.asarray(model.arrays["coi"])
    cof = np.asarray(model.arrays["cof"])
    names = model.topology.body_names
    return {names[int(coi[c, 0])]: float(cof[c, C_DELTA0]) for c in range(coi.shape[0])
            if int(coi[c, 1]) == CM_ELASTIC_TABLE}


def _write_output(h5, output: Any, tables: Any, model: Any) -> None:
    from bogie_cli.io.hdf5 import write_dataset

    topology = None if model is None else model.topology

    write_dataset(h5, "time", output.time, "s", "Time from the start of the run")
    write_dataset(h5, "distance", output.distance, "m",
                  "Track distance of the vehicle reference point")
    states = h5.require_group("states")
    for column, (name, units) in enumerate(zip(output.dof_names, output.dof_units, strict=True)):
        body, _, quantity = name.partition("/")
        group = states.require_group(body)
        write_dataset(group, quantity, output.displacement[:, column], units,
                      f"{quantity.replace('_', ' ')} of {body} relative to the track frame")
        rate = _RATE_NAMES.get(quantity, quantity + "_rate")
        write_dataset(group, rate, output.velocity[:, column], f"{units}/s",
                      f"time derivative of {quantity.replace('_', ' ')} of {body}")
    if model is not None:
        _write_dependent_coordinates(states, output, model)
        _write_static_approach(states, model)
    accelerations = h5.require_group("accelerations")
    if output.carbody_acceleration.shape[1] > 0:
        floor = write_dataset(
            accelerations, "floor", output.carbody_acceleration, "m/s^2",
            "Car body floor specific force (points x [longitudinal, lateral, vertical]) in the "
            "car body frame, static 1 g removed")
        floor.attrs["point_names"] = [str(p) for p in output.carbody_points]
        floor.attrs["axes"] = ["longitudinal", "lateral", "vertical"]
    if output.bogie_lateral_acceleration.shape[1] > 0:
        bogie_points = getattr(output, "bogie_points", None)
        bogie = write_dataset(accelerations, "bogie_lateral", output.bogie_lateral_acceleration,
                              "m/s^2", "Lateral specific force at the bogie frame accelerometers "
                              "(frame centres unless point_names say otherwise)")
        if bogie_points:
            bogie.attrs["point_names"] = [str(p) for p in bogie_points]
    if topology is not None and getattr(output, "element_force", None) is not None:
        _write_elements(h5, output, topology)
        from bogie_cli.control.elements import write_controlled

        write_controlled(h5, model, output)
    offsets = wheelset_offsets(topology, output.wheelset_names) if topology is not None else None
    for index, wheelset in enumerate(output.wheelset_names):
        for side_index, side in enumerate(("left", "right")):
            group = h5.require_group(f"contact/{wheelset}/{side}")
            for stored, attribute in _OUTPUT_FIELDS.items():
                units, description = _DESCRIPTIONS[stored]
                write_dataset(group, stored, getattr(output, attribute)[:, index, side_index],
                              units, description)
            for stored, (attribute, units, description) in _PATCH_FIELDS.items():
                values = getattr(output, attribute, None)
                if values is not None:
                    write_dataset(group, stored, values[:, index, side_index], units,
                                  description)
        if tables is not None and offsets is not None:
            sampled = tables.sample(output.distance + offsets[index])
            group = h5.require_group(f"track/{wheelset}")
            units = {"curvature": "1/m", "cant_angle": "rad"}
            for key, values in sampled.items():
                if key in ("distance",):
                    continue
                write_dataset(group, key, values, units.get(key, "m"),
                              f"track {key.replace('_', ' ')} at the wheelset")
    # time as the dimension scale of every signal (issue 13): xarray/h5netcdf readers see
    # labelled time/distance coordinates with units instead of phony dimensions.
    from bogie_cli.io.axes import attach_time_axes

    attach_time_axes(h5)


def _write_elements(h5, output: Any, topology: Any) -> None:
    """Force and deflection (stroke) of every suspension element under its name (issue 9: size
    a damper, check a bump stop): ``elements/<name>/force`` and ``.../deflection``."""
    from bogie_cli.io.hdf5 import write_dataset, write_text_attributes
    from bogie_cli.vehicle.codes import E_ROTATIONAL

    group = h5.require_group("elements")
    group.attrs["description"] = ("suspension elements: force on body j along the element's "
                                  "axis or line (body i receives the opposite) and deflection "
                                  "u_i - u_j along it")
    for index, name in enumerate(output.element_names):
        row = topology.eli[index]
        rotational = row[0] == E_ROTATIONAL or (row[3] >= 3 and row[3] <= 5)
        element = group.require_group(name)
        write_text_attributes(element, {
            "body_i": str(topology.body_names[row[1]]),
            "body_j": str(topology.body_names[row[2]]) if row[2] >= 0 else "track"})
        write_dataset(element, "force", output.element_force[:, index],
                      "N m" if rotational else "N", f"force of element {name}")
        write_dataset(element, "deflection", output.element_deflection[:, index],
                      "rad" if rotational else "m", f"deflection (stroke) of element {name}")


def wheelset_offsets(topology: Any, wheelset_names: list[str]) -> np.ndarray:
    """Longitudinal offsets of the named wheelsets ahead of the vehicle reference [m]."""
    offsets = {name: body[4] for name, body in zip(topology.body_names, topology.bodies,
                                                   strict=True)}
    return np.array([offsets.get(name, 0.0) for name in wheelset_names], dtype=float)


def write_metrics(h5: Any, metrics: Mapping[str, Metric]) -> None:
    """Write post-processor metrics at ``metrics/<group>/<name>`` with their per-point values."""
    from bogie_cli.io.hdf5 import write_metric

    for name, metric in metrics.items():
        extra: dict[str, Any] = {}
        if metric.per_point:
            extra["per_point_names"] = list(metric.per_point)
            extra["per_point_values"] = np.array(list(metric.per_point.values()), dtype=float)
        if metric.classification:
            extra["classification"] = metric.classification
        write_metric(h5, name, metric.value, metric.units, metric.method, limit=metric.limit,
                     extra=extra)


def write_result(path: str | Path, loaded: LoadedScenario, outcome: RunOutcome) -> None:
    """Write one self-describing result file atomically (ARCHITECTURE section 4)."""
    import h5py

    from bogie_cli.io.hdf5 import (
        SIMULATION_FILETYPE,
        atomic_h5,
        write_header,
        write_skipped_metrics,
        write_text,
    )
    from bogie_cli.provenance import ATTRIBUTE as PROVENANCE_ATTRIBUTE
    from bogie_cli.provenance import unverified_inputs

    config = loaded.config
    with atomic_h5(path, compression=config.solver.compression) as h5:
        write_header(h5, SIMULATION_FILETYPE, outcome.status)
        h5.attrs["message"] = outcome.reason
        h5.attrs["scenario_name"] = config.name
        h5.attrs["vehicle_model"] = config.vehicle.model
        h5.attrs["speed"] = float(config.speed)
        h5.attrs["speed_units"] = "m/s"
        h5.attrs["seed"] = int(config.seed)
        if math.isfinite(outcome.time_step):
            h5.attrs["time_step"] = outcome.time_step
            h5.attrs["time_step_units"] = "s"
        if outcome.time_step_note:
            h5.attrs["time_step_note"] = outcome.time_step_note
        if len(outcome.output.time):
            h5.attrs["distance_run"] = float(outcome.output.distance[-1]
                                             - outcome.output.distance[0])
            h5.attrs["duration_run"] = float(outcome.output.time[-1] - outcome.output.time[0])
        h5.attrs["static_axle_load"] = float(outcome.output.static_axle_load)
        h5.attrs["total_mass"] = float(outcome.output.total_mass)
        # Every input of the run that is not a published value (issue 15 item 7); an empty
        # list is written too, so a reader can tell "none" from a file written without it.
        h5.attrs[PROVENANCE_ATTRIBUTE] = np.array(unverified_inputs(config),
                                                  dtype=h5py.string_dtype())
        write_text(h5, "scenario", loaded.text)
        _write_output(h5, outcome.output, outcome.track, outcome.model)
        write_metrics(h5, outcome.metrics)
        write_skipped_metrics(h5, outcome.skipped)


def simulate_to_file(
    scenario_path: str | Path,
    output_path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    seed: int | None = None,
    phase: Any = None,
    progress: np.ndarray | None = None,
) -> RunOutcome:
    """Load, run, post-process and write one scenario (``bogie simulate``); ``phase`` and
    ``progress`` as in :func:`run_scenario`, ``phase`` also called with ``writing``."""
    from bogie_cli.io.hdf5 import check_output_path

    loaded = load_scenario(scenario_path, dict(overrides or {}), seed)
    check_output_path(output_path)  # fail before the run, not after it
    outcome = run_scenario(loaded, phase, progress, step_cache=True)
    if phase is not None:
        phase("writing", {})
    write_result(output_path, loaded, outcome)
    return outcome


def evaluate_scenario_metrics(
    scenario_path: str | Path, overrides: Mapping[str, Any], seed: int | None = None
) -> dict[str, float]:
    """Metrics of one design for the studies: ``{"comfort.nmv": ..., ...}`` in SI units.

    Raises
    ------
    SimulationDiverged
        If the run diverged (studies record the design as failed).
    InputError
        Bad paths or values in the overrides.
    """
    from bogie_cli.studies.evaluate import load_design

    # The scenario's files are read once per worker process, its track sampled once
    # (build_model): a design only applies its overrides and validates (issue 10 item 4).
    loaded = load_design(scenario_path, dict(overrides), seed)
    outcome = run_scenario(loaded)
    if outcome.status != "ok":
        stop = float(outcome.output.time[-1]) if len(outcome.output.time) else math.nan
        raise SimulationDiverged(outcome.reason, stop)
    values = outcome.metric_values()
    bad = [name for name, value in values.items() if not math.isfinite(value)]
    if bad:
        raise SimulationDiverged(f"non-finite metrics: {', '.join(bad)}")
    return values


def _stored_output(h5: Any, path: str | Path) -> Any:
    """The time histories of a result file, shaped like ``SimulationOutput`` for the metrics
    (read through :class:`bogie_cli.results.SimulationResult`, the one reader of the layout).

    Raises
    ------
    ResultFileError
        If the file lacks what the post-processors need (a file of another writer).
    """
    from bogie_cli.results import SimulationResult

    result = SimulationResult(h5, Path(path))
    output = result.simulation_output()
    for stored, attribute in _OUTPUT_FIELDS.items():
        setattr(output, attribute, result.per_wheel(stored))
    if result.has_two_point_contact:
        group = result.h5[f"contact/{result.wheelsets[0]}/left"]
        for stored, (attribute, _, _) in _PATCH_FIELDS.items():
            if stored in group:  # (older files lack the second patch's creep outputs)
                setattr(output, attribute, result.per_wheel(stored))
    return output


def postprocess_file(path: str | Path, overrides: Mapping[str, Any] | None = None) -> dict:
    """Recompute the comfort, safety and wear metrics of a stored result (``bogie post``).

    Post-processing never re-runs the simulation: the metrics come from the stored time
    histories with the stored scenario's ``post`` settings, changed by ``overrides`` (only
    ``post.*`` paths, e.g. ``{"post.settle_distance": 200.0}``). The file's ``metrics/comfort``,
    ``metrics/safety`` and ``metrics/wear`` groups are replaced atomically; every other group
    (time histories, ``wear_ecfa`` of ``bogie wear``) is left as it was.

    Returns
    -------
    dict
        ``{"metrics": {name: value}, "skipped": {group: reason}}``.
    """
    import yaml

    from bogie_cli.config.scenario import ScenarioConfig
    from bogie_cli.io.hdf5 import (
        SIMULATION_FILETYPE,
        atomic_h5,
        open_result,
        read_stored_document,
        write_skipped_metrics,
    )
    from bogie_cli.io.yaml_files import apply_overrides, validate_model

    overrides = dict(overrides or {})
    for key in overrides:
        if not key.startswith("post."):
            raise InputError("only post-processing settings can change without re-running the "
                             "simulation; expected a path starting with 'post.'.", field=key)
    with open_result(path, SIMULATION_FILETYPE) as h5:
        if str(h5.attrs.get("status")) != "ok":
            raise InputError("the run did not complete (status failed): nothing to "
                             "post-process.", file=str(path), field="status")
        document = read_stored_document(h5, "scenario", path)
        output = _stored_output(h5, path)
    document = apply_overrides(document, overrides, file=str(path))
    config = validate_model(ScenarioConfig, document, file=path, prefix="")
    loaded = LoadedScenario(config=config, document=document, source=Path(path),
                            base_dir=Path(path).parent)
    metrics, skipped = compute_metrics(output, loaded)
    with atomic_h5(path, copy_existing=True) as h5:
        for group in ("comfort", "safety", "wear"):
            if f"metrics/{group}" in h5:
                del h5[f"metrics/{group}"]
        write_metrics(h5, metrics)
        write_skipped_metrics(h5, skipped)
        h5.attrs["post_settings"] = yaml.safe_dump(config.post.model_dump(mode="json"))
    return {"metrics": {name: float(m.value) for name, m in metrics.items()},
            "skipped": skipped}
