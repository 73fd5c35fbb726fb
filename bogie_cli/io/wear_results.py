"""File side of the wear post-processor: read a simulation's stored wheelset motion, write the
post-processor's results into the same file. The orchestration (profiles, rigid placement,
search, metrics) is :mod:`bogie_cli.wear_postprocessor`.

Layout read (written by the engine; read through the results API,
:mod:`bogie_cli.results`; missing rates and track quantities are taken as zero and listed in
the attribute ``assumed_zero`` of the new group)::

    time (n,) [s], distance (n,) [m], attrs speed [m/s] (root, or on time/distance)
    scenario                              YAML text naming the profiles (optional)
    states/wheelset_<k>/<quantity>        see contact.wear_pipeline.STATE_QUANTITIES
    track/wheelset_<k>/<quantity>         see contact.wear_pipeline.TRACK_QUANTITIES
    contact/wheelset_<k>/<side>/normal_force   optional, used with normal_force="stored"

Layout written, atomically (``atomic_h5(path, copy_existing=True)``: on failure the file is
byte-identical to before; a previous ``wear_postprocessor`` group is replaced, nothing else is
touched but the dimension-scale metadata, ``io.axes.attach_time_axes``: ``time`` is the scale
of the new histories, linked with ``distance`` into each new group)::

    wear_postprocessor/                   attrs: method, settings, profiles (wheel_profile,
                                          rail_profile: left; wheel_profile_right,
                                          rail_profile_right)
    wear_postprocessor/wheelset_<k>/<quantity>   (n, 2 sides, 2 contacts) or (n, 2) or (2,)
    metrics/wear_ecfa/<name>              energy_rms, energy_rms_total, dissipated_energy,
                                          archard_volume
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass
from pathlib import Path

import h5py
import numpy as np

from bogie_cli.contact.wear_pipeline import (
    STATE_QUANTITIES,
    TRACK_QUANTITIES,
    WearPipelineResult,
    WearSettings,
)
from bogie_cli.errors import ResultFileError
from bogie_cli.io.axes import attach_time_axes
from bogie_cli.io.hdf5 import atomic_h5, write_dataset, write_metric

__all__ = ["StoredMotion", "read_stored_motion", "motion_from_run", "read_run_status",
           "write_wear_results", "write_motion_file", "GROUP", "METRIC_GROUP"]

GROUP = "wear_postprocessor"
METRIC_GROUP = "wear_ecfa"
SIDES = ("left", "right")


@dataclass
class StoredMotion:
    """Wheelset motion read from a result file.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Instants [s].
    speed : float
        Reference speed V [m/s].
    states : ndarray, shape (n_wheelsets, n, 12)
        Order of ``STATE_QUANTITIES`` [m, rad, m/s, rad/s].
    track : ndarray, shape (n_wheelsets, n, 6)
        Order of ``TRACK_QUANTITIES`` [m, 1/m, rad].
    normal_force : ndarray or None, shape (n_wheelsets, n, 2)
        Stored wheel normal forces if present [N].
    scenario : dict
        Parsed scenario YAML (empty if none) [-].
    assumed_zero : list of str
        Datasets that were missing and taken as zero.
    wheelsets : list of str
        Group names of the wheelsets, in the order of axis 0.
    """

    time: np.ndarray
    speed: float
    states: np.ndarray
    track: np.ndarray
    normal_force: np.ndarray | None
    scenario: dict
    assumed_zero: list
    wheelsets: list


#: Coordinates of a wheelset that a simulation derived from a kinematic constraint (model A's
#: conical roll, thesis Eq. 1, track-following height and the spin V/r0 of its cone; attribute
#: ``dependent``): not the real-profile pose or spin, so read as absent.
_CONSTRAINED = ("vertical_displacement", "roll_angle", "vertical_velocity", "roll_rate",
                "pitch_rate")


def read_stored_motion(path: str | Path) -> StoredMotion:
    """Read the stored wheelset motion of a simulation result file.

    The file is read through the results API (:func:`bogie_cli.results.open_result`), which
    knows the layout; :func:`motion_from_run` picks the quantities the post-processor needs.

    Parameters
    ----------
    path : str or Path
        A ``bogie.simulation`` HDF5 file.

    Returns
    -------
    StoredMotion
        The arrays the post-processor needs.

    Raises
    ------
    ResultFileError
        If the file is not a simulation file or has no wheelset states.
    """
    from bogie_cli.results import open_result

    path = Path(path)
    with open_result(path, "simulation") as run:
        return motion_from_run(run, str(path))


def motion_from_run(run, file: str | None = None) -> StoredMotion:
    """The post-processor's arrays from a run seen through the results API's interface.

    ``run`` needs ``time`` [s], ``speed`` [m/s], ``bodies``, ``dataset_attrs(path)``,
    ``history(path)`` and ``scenario`` as :class:`bogie_cli.results.SimulationResult` has
    them: an open result file (:func:`read_stored_motion`), or a finished run in memory that
    shows the datasets ``bogie simulate`` would write (:mod:`bogie_cli.wear_in_run`), so that
    both go through this one selection.

    Parameters
    ----------
    run : SimulationResult or compatible
        Source of the datasets.
    file : str, optional
        File named in error messages.

    Returns
    -------
    StoredMotion
        The arrays the post-processor needs.

    Raises
    ------
    ResultFileError
        If there are no wheelset states or a wheelset lacks its lateral displacement or yaw.
    """
    time = run.time
    speed = run.speed
    names = sorted((k for k in run.bodies if re.fullmatch(r"wheelset_\d+", k)),
                   key=lambda k: int(k.split("_")[1]))
    if not names:
        raise ResultFileError("no 'states/wheelset_<k>' groups: nothing to post-process.",
                              file=file, field="states")
    n = time.size
    states = np.zeros((len(names), n, len(STATE_QUANTITIES)))
    track = np.zeros((len(names), n, len(TRACK_QUANTITIES)))
    normal = np.full((len(names), n, 2), np.nan)
    assumed = []
    for w, name in enumerate(names):
        for j, q in enumerate(STATE_QUANTITIES):
            key = f"states/{name}/{q}"
            attrs = run.dataset_attrs(key)
            # A dependent coordinate is treated as absent, so the post-processor puts the
            # wheelset in rigid contact on the real profiles and lets it roll freely.
            if attrs is not None and not (attrs.get("dependent") and q in _CONSTRAINED):
                states[w, :, j] = run.history(key)
                if q == "vertical_displacement":
                    # Elastic contact: the wheels sink in by their static approach at
                    # z = 0 (simulation._write_static_approach; z points up, away from
                    # the rails); the contact search must place the wheelset where the
                    # run's contact saw it.
                    states[w, :, j] -= float(attrs.get("static_approach", 0.0))
            elif q in ("lateral_displacement", "yaw_angle"):
                raise ResultFileError(f"missing '{key}'.", file=file, field=key)
            else:
                assumed.append(key)
        for j, q in enumerate(TRACK_QUANTITIES):
            key = f"track/{name}/{q}"
            values = run.history(key)
            if values is None:
                assumed.append(key)
            else:
                track[w, :, j] = values
        for side, side_name in enumerate(SIDES):
            values = run.history(f"contact/{name}/{side_name}/normal_force")
            if values is not None:
                normal[w, :, side] = values
    # A stored scenario that is not a safe YAML mapping is a damaged or foreign file, not
    # "no settings": the wear settings and profiles come from it.
    scenario = run.scenario
    has_normal = bool(np.all(np.isfinite(normal)))
    return StoredMotion(time, speed, states, track, normal if has_normal else None, scenario,
                        assumed, names)


def read_run_status(path: str | Path) -> str:
    """The ``status`` attribute of a simulation result file (``"ok"`` if absent)."""
    from bogie_cli.results import open_result

    with open_result(Path(path), "simulation") as run:
        return str(run.attrs.get("status", "ok"))


def write_wear_results(path: str | Path, result: WearPipelineResult, geometry,
                       settings: WearSettings, assumed_zero=()) -> None:
    """Add ``wear_postprocessor/`` and ``metrics/wear_ecfa/`` to the file, atomically.

    Parameters
    ----------
    path : str or Path
        The simulation file (amended in place on success only).
    result : WearPipelineResult
        From :func:`bogie_cli.wear_postprocessor.compute_wear`.
    geometry : bogie_cli.wear_postprocessor.WearGeometry
        Profiles and placement, recorded as attributes.
    settings : WearSettings
        Recorded as attributes.
    assumed_zero : sequence of str
        Missing input datasets that were taken as zero.
    """
    with atomic_h5(path, copy_existing=True) as h5:
        if GROUP in h5:
            del h5[GROUP]
        group = h5.create_group(GROUP)
        group.attrs["method"] = ("ECF-A contact search (thesis Eq. 17-23) with the previous "
                                 "solution as initial guess, creepages Eq. 15/24/26, Hertz "
                                 "normal force, FASTSIM (parabolic bound), Eq. 13/14/16")
        group.attrs["wheel_profile"] = geometry.wheel_profile
        group.attrs["rail_profile"] = geometry.rail_profile
        group.attrs["wheel_profile_right"] = geometry.wheel_profile_right or geometry.wheel_profile
        group.attrs["rail_profile_right"] = geometry.rail_profile_right or geometry.rail_profile
        for key in ("gauge", "back_to_back", "wheel_radius", "inclination"):
            group.attrs[key] = float(getattr(geometry, key))
        for key, value in asdict(settings).items():
            if key == "search":
                continue
            group.attrs[key] = np.asarray(value) if isinstance(value, tuple) else value
        group.attrs["newton_solves"] = int(result.newton_solves)
        group.attrs["contact_solutions"] = int(result.contact_solutions)
        group.attrs["assumed_zero"] = ", ".join(assumed_zero)
        n_ws = next(iter(result.arrays.values()))[0].shape[1]
        for w in range(n_ws):
            sub = group.create_group(f"wheelset_{w}")
            for name, (array, units, description) in result.arrays.items():
                data = np.asarray(array)
                if data.dtype == bool:
                    data = data.astype(np.int8)
                part = data[w] if data.shape[0] == n_ws and data.ndim == 2 else data[:, w]
                write_dataset(sub, name, part, units, description + " (axes: time, side "
                              "0 left / 1 right, contact 0 tread side / 1 second)"
                              if part.ndim == 3 else description)
        for name, (value, units, method) in result.metrics.items():
            write_metric(h5, f"{METRIC_GROUP}.{name}", value, units, method)
        # time/distance coordinates with units for the new histories (xarray/h5netcdf
        # readers of a wear group); a file written before the scales gets them throughout.
        attach_time_axes(h5)
        for w in range(n_ws):
            _label_settled_axes(h5, group[f"wheelset_{w}"])


def _label_settled_axes(h5, group) -> None:
    """Scales for the arrays that are not on the time axis: per wheel ``(2 sides,)`` and the
    wear number after the settle distance ``(m, 2 sides)``, whose samples are the last ``m``
    of ``time`` (``settled_time``), so a netCDF reader sees no unnamed dimensions."""
    from bogie_cli.io.axes import WEAR_AXES, _label_scale

    time = h5["time"]
    n = time.shape[0]
    side = _label_scale(group, WEAR_AXES[0][0], WEAR_AXES[0][2])
    for name in list(group):
        dataset = group[name]
        if (not isinstance(dataset, h5py.Dataset) or h5py.h5ds.is_scale(dataset.id)
                or not dataset.shape or dataset.shape[0] == n):
            continue
        if dataset.shape == (2,):
            dataset.dims[0].attach_scale(side)
        elif dataset.ndim == 2 and dataset.shape[1] == 2 and dataset.shape[0] < n:
            if "settled_time" not in group:
                settled = group.create_dataset("settled_time",
                                               data=time[n - dataset.shape[0]:])
                settled.attrs["units"] = "s"
                settled.attrs["description"] = ("time of the samples after the settle "
                                                "distance (post.settle_distance)")
                settled.make_scale("settled_time")
            dataset.dims[0].attach_scale(group["settled_time"])
            dataset.dims[1].attach_scale(side)


def write_motion_file(path: str | Path, time, speed: float, states, track,
                      scenario_text: str = "") -> None:
    """Write wheelset motion in the layout :func:`read_stored_motion` reads (tests, benches).

    Parameters
    ----------
    path : str or Path
        File to create (atomically).
    time : array_like, shape (n,)
        Instants [s].
    speed : float
        Reference speed V, stored as the root attribute ``speed`` [m/s].
    states : array_like, shape (n_wheelsets, n, 12)
        Order of ``STATE_QUANTITIES`` [m, rad, m/s, rad/s].
    track : array_like, shape (n_wheelsets, n, 6)
        Order of ``TRACK_QUANTITIES`` [m, 1/m, rad].
    scenario_text : str
        Scenario YAML stored as ``scenario``.
    """
    from bogie_cli.io.hdf5 import write_header, write_text

    units = {"displacement": "m", "angle": "rad", "velocity": "m/s", "rate": "rad/s"}
    track_units = ("m", "m", "m", "m", "1/m", "rad")
    time = np.asarray(time, dtype=float)
    states = np.asarray(states, dtype=float)
    track = np.asarray(track, dtype=float)
    with atomic_h5(path) as h5:
        write_header(h5, "bogie.simulation", "ok")
        h5.attrs["speed"] = float(speed)
        write_text(h5, "scenario", scenario_text)
        write_dataset(h5, "time", time, "s", "sample instants")
        write_dataset(h5, "distance", speed * time, "m", "distance travelled")
        for w in range(states.shape[0]):
            group = h5.require_group(f"states/wheelset_{w}")
            for j, q in enumerate(STATE_QUANTITIES):
                unit = units[q.rsplit("_", 1)[-1]]
                write_dataset(group, q, states[w, :, j], unit, f"wheelset {w} {q}")
            tgroup = h5.require_group(f"track/wheelset_{w}")
            for j, q in enumerate(TRACK_QUANTITIES):
                write_dataset(tgroup, q, track[w, :, j], track_units[j], q)
        attach_time_axes(h5)  # as bogie simulate writes it
