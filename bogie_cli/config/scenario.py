"""Scenario schema: a vehicle on a track at a speed, with solver and post-processing settings.

A scenario YAML names (relative path) or embeds a vehicle and a track::

    name: tangent_200kmh
    vehicle: vehicles/manchester_passenger.yaml
    track: tracks/tangent_erri_low.yaml
    speed: 55.556          # [m/s]
    distance: 2000.0       # [m]  (or duration [s])
    seed: 1
    solver: {method: rk4, output_rate: 200.0}   # time_step: automatic from the speed
    post: {safety: {vehicle_category: passenger}}

``speed`` may instead be the rule ``speed: {cant_deficiency: 0.150}``: the maximum admissible
speed of the track's tightest curve for that cant-deficiency limit, computed at validation
(:class:`AdmissibleSpeed`). ``initial_conditions`` offsets a body's displacement or velocity at
t = 0 (a lateral kick is an initial velocity), on top of the track-following start.

Loading (``load_scenario``) resolves the file references into one merged document first, then
applies dotted-path overrides, then validates; so ``--set vehicle.primary.lateral.damping=2e3``
works whether the vehicle was embedded or referenced.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from bogie_cli.config.base import StrictModel, field_error, quantity
from bogie_cli.config.solver import SolverConfig
from bogie_cli.config.track import TrackConfig
from bogie_cli.config.vehicle import VehicleConfig
from bogie_cli.errors import InputError
from bogie_cli.io.yaml_files import apply_overrides, dump_yaml, load_yaml, validate_model


class ComfortSettings(StrictModel):
    """Ride-comfort post-processing settings (EN 12299, ISO 2631-1, Sperling)."""

    block_duration: float = quantity(
        5.0, units="s", gt=0, description="Length of the RMS blocks of EN 12299 N_MV"
    )
    percentile: float = quantity(
        95.0, units="%", gt=0, le=100, description="Percentile of the block RMS values for N_MV"
    )


class SafetySettings(StrictModel):
    """Running-safety post-processing settings (EN 14363 as in thesis Eq. 6-12)."""

    vehicle_category: Literal["passenger", "freight"] = Field(
        "passenger",
        description="Prud'homme factor: passenger/locomotive K1 = 1, freight 0.85 [1]",
        json_schema_extra={"provenance": "unverified: freight alpha = 0.85 is from memory of "
                           "EN 14363 (REFERENCES 7 [U]); passenger K1 = 1 is thesis Eq. 6"},
    )
    hunting_frequency: float | None = quantity(
        None,
        units="Hz",
        gt=0,
        description="Centre of the stability band-pass (f0 +- 2 Hz); None estimates it from the "
        "spectrum of the track shift force",
    )
    low_pass_frequency: float = quantity(
        20.0, units="Hz", gt=0, description="Low-pass cut-off for track shift force and Y/Q"
    )


class WearSettings(StrictModel):
    """Wear post-processing settings (thesis Eq. 13-16)."""

    wear_coefficient: float = quantity(
        1.0e-4,
        units="1",
        gt=0,
        description="Archard dimensionless wear coefficient k (mild regime order of magnitude)",
        provenance="unverified: an order of magnitude; neither the thesis (Eq. 13) nor "
        "REFERENCES gives a value",
    )
    hardness: float = quantity(
        2.6e9, units="Pa", gt=0, description="Wheel material hardness H (about 260 HB)",
        provenance="unverified: a typical wheel steel; neither the thesis nor REFERENCES gives "
        "a value",
    )


class PostSettings(StrictModel):
    """Post-processing settings shared by all metrics."""

    settle_distance: float = quantity(
        0.0,
        units="m",
        ge=0,
        description="Initial distance excluded from the metrics, to drop the start-up transient",
    )
    comfort: ComfortSettings = ComfortSettings()
    safety: SafetySettings = SafetySettings()
    wear: WearSettings = WearSettings()
    wear_ecfa: bool = Field(
        False,
        description="Also run the ECF-A wear post-processor of thesis Fig. 6 (`bogie wear`: "
        "contact search on the real profiles, Hertz, FASTSIM) on the finished run and add its "
        "wear_ecfa.* metrics, so that studies can use them; costly: about as much again "
        "as a model C run (0.7-1.35x), 1.3x a model B run, 27x a model A run, CPU time [-]")


class AdmissibleSpeed(StrictModel):
    """Maximum admissible speed from a cant-deficiency limit (``speed: {cant_deficiency: ...}``).

    V = sqrt(g R (h + h_d) / s) for each curve of the track (radius R, cant h, rail-centre
    distance s, limit h_d); the scenario runs at the smallest, i.e. at the limit in its
    tightest curve. The quasi-static lateral acceleration in the track plane is then
    g h_d / s (EN 13803 defines the cant deficiency this way).
    """

    cant_deficiency: float = quantity(
        0.150, units="m", ge=0, le=0.3,
        description="Admissible cant deficiency h_d (EN 13803: 0.150 m is a usual limit for "
        "passenger vehicles on ballasted track)")

    def resolve(self, track: TrackConfig) -> float:
        """Admissible speed on ``track`` [m/s].

        Raises
        ------
        ValueError
            If the track has no curve, or no curve admits a positive speed.
        """
        from bogie_cli.config.track import CurveSection
        from bogie_cli.units import GRAVITY

        speeds = [math.sqrt(GRAVITY * section.radius * (section.cant + self.cant_deficiency)
                            / track.rail_centre_distance)
                  for section in track.sections if isinstance(section, CurveSection)
                  and section.cant + self.cant_deficiency > 0.0]
        if not speeds:
            raise ValueError("an admissible speed {cant_deficiency: ...} needs a track with at "
                             "least one curve (cant + cant deficiency > 0); give the speed in "
                             "m/s for a tangent track")
        return min(speeds)


class InitialCondition(StrictModel):
    """An offset of one state coordinate at t = 0 (a kick is an initial velocity)."""

    dof: str = Field(..., description="Body and coordinate as stored in the result file's "
                     "states group: 'wheelset_0/lateral_displacement', "
                     "'carbody/lateral_velocity', 'bogie_1/yaw_rate' [-]")
    value: float = quantity(..., units="SI", description="Offset added to the track-following "
                            "initial state, in the coordinate's SI unit (m, rad, m/s, rad/s)")


class ScenarioConfig(StrictModel):
    """A validated scenario: vehicle, track, speed, run length, solver, seed and post settings."""

    name: str = Field("scenario", description="Short name used in reports and study tables")
    description: str = Field("", description="Free text")
    vehicle: VehicleConfig
    track: TrackConfig
    # A plain float field: the rule {cant_deficiency: h_d} is resolved to m/s before field
    # validation (a float-or-rule union would name both branches in every bad-speed message).
    speed: float = quantity(
        ..., units="m/s", gt=0,
        description="Constant vehicle speed, or {cant_deficiency: h_d} for the maximum "
        "admissible speed of the track's tightest curve (resolved to m/s on loading)")
    distance: float | None = quantity(
        None, units="m", gt=0, description="Distance to run (give this or duration)"
    )
    duration: float | None = quantity(
        None, units="s", gt=0, description="Time to run (give this or distance)"
    )
    seed: int = Field(0, ge=0, description="Seed of every random draw in the run [1]")
    track_step: float = quantity(
        0.25,
        units="m",
        gt=0,
        description="Grid step of the sampled track (curvature, cant, irregularities) the "
        "engine interpolates",
    )
    solver: SolverConfig = SolverConfig()
    post: PostSettings = PostSettings()
    initial_conditions: list[InitialCondition] = Field(
        default_factory=list, max_length=1000,
        description="Offsets of state coordinates at t = 0 (kicks as initial velocities) [-]")

    @model_validator(mode="before")
    @classmethod
    def _resolve_admissible_speed(cls, data: Any) -> Any:
        # Resolved before the field validation so that every consumer (and the scenario text
        # stored in the result file) sees a plain speed in m/s; a track that does not
        # validate is left for the field validation to report.
        if not isinstance(data, dict) or not isinstance(data.get("speed"),
                                                        (dict, AdmissibleSpeed)):
            return data
        try:
            rule = AdmissibleSpeed.model_validate(data["speed"])
        except ValidationError as error:
            # Named at speed.<key>; the float field would only say "not a valid number".
            first = error.errors()[0]
            raise field_error(cls, ("speed", *first["loc"]), first["msg"],
                              first.get("input")) from None
        try:
            track = TrackConfig.model_validate(data.get("track"))
        except ValidationError:
            return data
        try:
            speed = rule.resolve(track)
        except ValueError as error:
            raise field_error(cls, ("speed",), str(error), data["speed"]) from None
        return {**data, "speed": speed}

    @model_validator(mode="after")
    def _one_run_length(self) -> ScenarioConfig:
        if (self.distance is None) == (self.duration is None):
            raise ValueError("give exactly one of 'distance' [m] or 'duration' [s]")
        return self

    @property
    def run_duration(self) -> float:
        """Simulated time [s]."""
        return self.duration if self.duration is not None else self.distance / self.speed

    @property
    def run_distance(self) -> float:
        """Distance covered [m]."""
        return self.distance if self.distance is not None else self.duration * self.speed


@dataclass(frozen=True)
class LoadedScenario:
    """A scenario after loading: the validated config and its provenance.

    Attributes
    ----------
    config : ScenarioConfig
        The validated scenario.
    document : dict
        The merged document (vehicle and track embedded, overrides applied) that was validated.
    source : Path or None
        The scenario file.
    base_dir : Path
        Folder against which relative paths inside the track (measured irregularities) are
        resolved: the track file's folder, or the scenario's when the track is embedded.
    vehicle_dir : Path
        Folder against which relative paths inside the vehicle (profiles) are resolved.
    """

    config: ScenarioConfig
    document: dict[str, Any]
    source: Path | None
    base_dir: Path
    vehicle_dir: Path | None = None

    @property
    def text(self) -> str:
        """The normalised validated scenario as YAML text (stored in every result file)."""
        return dump_yaml(self.config.model_dump(mode="json"))


def _embed(document: dict[str, Any], key: str, base_dir: Path, scenario_file: Path | None) -> Path:
    """Replace a file reference under ``key`` by the referenced mapping; return its folder."""
    reference = document.get(key)
    if not isinstance(reference, str):
        return base_dir
    path = (base_dir / reference).resolve()
    if not path.exists():
        raise InputError(
            f"the {key} file '{reference}' does not exist (looked for {path}).",
            file=str(scenario_file) if scenario_file else None,
            field=key,
        )
    embedded = load_yaml(path)
    if key in embedded and isinstance(embedded[key], dict) and len(embedded) == 1:
        embedded = embedded[key]  # a file whose only key is `vehicle:` or `track:`
    # Validate the referenced file on its own first, so an error names that file.
    model = VehicleConfig if key == "vehicle" else TrackConfig
    validate_model(model, embedded, file=path)
    document[key] = embedded
    return path.parent


def resolve_document(
    path: str | Path, references: dict[str, Any] | None = None
) -> tuple[dict[str, Any], Path, Path, Path]:
    """Load a scenario file and embed its vehicle and track files.

    ``references`` replaces the ``vehicle``/``track`` entries before embedding (an override
    ``--set track=tracks/other.yaml`` names another file, relative to the scenario).

    Returns
    -------
    document : dict
        Merged scenario document.
    base_dir : Path
        Folder of the scenario file.
    track_dir : Path
        Folder of the track file (relative paths inside the track resolve against it).
    vehicle_dir : Path
        Folder of the vehicle file (relative profile paths resolve against it).
    """
    path = Path(path)
    document = load_yaml(path)
    document.update(references or {})
    base_dir = path.resolve().parent
    vehicle_dir = _embed(document, "vehicle", base_dir, path)
    track_dir = _embed(document, "track", base_dir, path)
    return document, base_dir, track_dir, vehicle_dir


def load_scenario(
    path: str | Path, overrides: dict[str, Any] | None = None, seed: int | None = None
) -> LoadedScenario:
    """Load, merge, override and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        Scenario YAML file.
    overrides : dict, optional
        Dotted-path overrides in SI units, applied to the merged document.
    seed : int, optional
        Replaces the scenario's seed (studies give each design its own seed).

    Raises
    ------
    InputError
        Missing or malformed files, unknown keys, out-of-range values.
    """
    overrides = dict(overrides or {})
    references = {key: overrides.pop(key) for key in ("vehicle", "track") if key in overrides}
    document, _base_dir, track_dir, vehicle_dir = resolve_document(path, references)
    return scenario_from_document(path, document, track_dir, vehicle_dir, overrides, seed)


def scenario_from_document(path: str | Path, document: dict, track_dir: Path, vehicle_dir: Path,
                           overrides: Mapping[str, Any], seed: int | None = None
                           ) -> LoadedScenario:
    """The validated scenario of a resolved document (its vehicle and track merged in) with
    dotted-path overrides (SI units) applied to a copy, and the seed replaced when given.

    Shared by :func:`load_scenario` and the studies' per-worker reuse
    (``bogie_cli.studies.evaluate.load_design``), so both give the same scenario.
    """
    merged = apply_overrides(document, dict(overrides), file=str(path))
    if seed is not None:
        merged["seed"] = int(seed)
    config = validate_model(ScenarioConfig, merged, file=path)
    return LoadedScenario(config=config, document=merged, source=Path(path), base_dir=track_dir,
                          vehicle_dir=vehicle_dir)
