"""The ECF-A wear post-processor inside a run (scenario ``post.wear_ecfa: true``, issue 12).

``bogie wear`` post-processes a stored result file (thesis Sect. 3.3.4, Fig. 6: contact search
on the real profiles, Hertz, FASTSIM, thesis Eq. 13-16). A study cannot run it afterwards on
files it never keeps, so a scenario may ask for it as part of its metrics. The finished run is
not written to a file: :class:`_RunView` shows the post-processor the datasets ``bogie
simulate`` would write (the same arrays, states with the dependent coordinates and static
approach of ``simulation._write_output``, the sampled track at each wheelset, the wheel normal
forces, the normalised scenario), and the one selection of the reader,
:func:`bogie_cli.io.wear_results.motion_from_run`, turns them into the post-processor's input,
with the settings and profiles of that scenario. The ``wear_ecfa.*`` metrics are therefore
those ``bogie wear`` gives on the saved run (``tests/cli/test_wear_in_run.py`` checks it on
models A, B and C), and they go through the studies like any other metric. The per-sample
contact and wear arrays of ``bogie wear`` (group ``wear_postprocessor``) are not kept.

Cost of the post-processor against the run itself (CPU time, load average 2-3, medians of 3,
before and after in back-to-back processes; ``bench/paper_d.py`` prints the share for every
Paper D scenario): model C in R 300 m (Paper D, 510 m) 2.90 s on a 1.94 s run before (1.5x),
1.41 s on 2.10 s now (0.67x); 1 km of model B 2.80 s on 0.87 s before (3.2x), 1.35 s on 1.04 s
now (1.3x); a 2 km model A run 4.92 s on 0.22 s before (22x), 4.49 s on 0.16 s now (27x): its
rigid placement on the profiles (``contact.wear_pipeline.place_rigid_wheelset``) is most of
it and is not yet faster. In the search, the probe for new contacts over the wheel profile is
about 80 % of the time, then Hertz and FASTSIM per contact.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from bogie_cli.errors import BogieError
from bogie_cli.post.common import Metric

__all__ = ["ECFA_METRICS", "add_ecfa_wear"]

#: Metric names (group ``wear_ecfa``) of the post-processor
#: (:func:`bogie_cli.wear_postprocessor.wear_metrics_from_arrays`).
ECFA_METRICS = ("archard_volume", "dissipated_energy", "energy_rms", "energy_rms_total")


def add_ecfa_wear(loaded: Any, outcome: Any, metrics: dict[str, Metric],
                  skipped: dict[str, str]) -> None:
    """Add ``wear_ecfa.<name>`` of the ECF-A post-processor to ``metrics`` of a finished run.

    Parameters
    ----------
    loaded : LoadedScenario
        The run's scenario (its profiles, ``post`` settings, settle distance).
    outcome : RunOutcome
        The finished run (status ``ok``), with its other metrics already computed.
    metrics : dict
        Metrics of the run, amended in place (``wear_ecfa.energy_rms`` [N],
        ``wear_ecfa.energy_rms_total`` [N], ``wear_ecfa.dissipated_energy`` [J],
        ``wear_ecfa.archard_volume`` [m^3]).
    skipped : dict
        Amended with ``"wear_ecfa"`` and the reason when the post-processor cannot run (the
        wheels leave the profiles, a profile is unreadable): the run itself is kept, as for
        every other post-processor.
    """
    from bogie_cli.io.wear_results import motion_from_run
    from bogie_cli.wear_postprocessor import (
        compute_wear,
        geometry_from_scenario,
        settings_from_scenario,
    )

    try:
        motion = motion_from_run(_RunView(loaded, outcome), str(loaded.source or ""))
        settings = settings_from_scenario(motion.scenario)
        settings.check()
        # Relative profile names resolve where the run's own contact found them.
        base = loaded.vehicle_dir or loaded.base_dir
        geometry = geometry_from_scenario(motion.scenario, Path(base))
        settle = float(loaded.config.post.settle_distance)
        # The normal force source is bogie wear's default (the run's wheel loads where the
        # file has them), so that both give the same numbers.
        result = compute_wear(motion, geometry, settings, settle_distance=settle)
    except BogieError as error:
        skipped["wear_ecfa"] = getattr(error, "message", str(error))
        return
    except Exception as error:  # noqa: BLE001 - a failed post-processor must not lose the run
        skipped["wear_ecfa"] = f"post-processing failed ({type(error).__name__}: {error})"
        return
    for name, (value, units, method) in result.metrics.items():
        metrics[f"wear_ecfa.{name}"] = Metric(float(value), units, method)


class _RunView:
    """A finished run seen as its result file (the part the ECF-A reader uses).

    The datasets are those :func:`bogie_cli.simulation.write_result` writes, from the same
    arrays: ``states/<body>/<quantity>`` and the rates of the run's coordinates; for the
    wheelsets the dependent coordinates (``engine.simulate.body_motion``, attribute
    ``dependent``) and, on elastic table contact, the ``static_approach`` of
    ``vertical_displacement``; ``track/<wheelset>/<quantity>`` sampled at each wheelset;
    ``contact/<wheelset>/<side>/normal_force``; the scenario as the stored text parses (the
    normalised document, ``LoadedScenario.text`` is its YAML dump). Only what
    :func:`bogie_cli.io.wear_results.motion_from_run` asks for is computed.
    """

    def __init__(self, loaded: Any, outcome: Any) -> None:
        from bogie_cli.simulation import _COORDINATES, _RATE_NAMES

        self._loaded = loaded
        self._outcome = outcome
        output = outcome.output
        self.time = np.asarray(output.time, dtype=float)
        self.speed = float(loaded.config.speed)
        self._states: dict[str, tuple[np.ndarray, dict]] = {}
        for column, name in enumerate(output.dof_names):
            body, _, quantity = name.partition("/")
            rate = _RATE_NAMES.get(quantity, quantity + "_rate")
            self._states[f"{body}/{quantity}"] = (output.displacement[:, column], {})
            self._states[f"{body}/{rate}"] = (output.velocity[:, column], {})
        model = outcome.model
        self._wheelsets = list(output.wheelset_names)
        if model is not None:
            from bogie_cli.engine.simulate import body_motion

            for wheelset in self._wheelsets:
                if wheelset not in model.topology.body_names:
                    continue
                displacement, velocity = None, None
                for index, quantity in enumerate(_COORDINATES):
                    if f"{wheelset}/{quantity}" in self._states:
                        continue
                    if displacement is None:
                        displacement, velocity = body_motion(model, output, wheelset)
                    flag = {"dependent": True}
                    self._states[f"{wheelset}/{quantity}"] = (displacement[:, index], flag)
                    self._states[f"{wheelset}/{_RATE_NAMES[quantity]}"] = (velocity[:, index],
                                                                          flag)
            self._static_approach(model)
        self.bodies = sorted({key.partition("/")[0] for key in self._states})
        self._track: dict[str, dict[str, np.ndarray]] = {}

    def _static_approach(self, model: Any) -> None:
        """``static_approach`` on the elastic table contact wheelsets (as
        ``simulation._write_static_approach``) [m]."""
        from bogie_cli.simulation import static_approaches

        for name, approach in static_approaches(model).items():
            key = f"{name}/vertical_displacement"
            if key in self._states:
                values, attrs = self._states[key]
                self._states[key] = (values, {**attrs, "static_approach": approach,
                                              "static_approach_units": "m"})

    @property
    def scenario(self) -> dict:
        """The normalised scenario the result file stores (``LoadedScenario.text`` parsed)."""
        return self._loaded.config.model_dump(mode="json")

    def dataset_attrs(self, name: str) -> dict | None:
        group, _, key = name.partition("/")
        if group == "states" and key in self._states:
            return dict(self._states[key][1])
        return None

    def history(self, name: str) -> np.ndarray | None:
        group, _, key = name.partition("/")
        if group == "states":
            found = self._states.get(key)
            return None if found is None else np.asarray(found[0], dtype=float)
        if group == "track":
            wheelset, _, quantity = key.partition("/")
            values = self._sampled_track(wheelset).get(quantity)
            return None if values is None else np.asarray(values, dtype=float)
        if group == "contact":
            wheelset, _, rest = key.partition("/")
            side, _, quantity = rest.partition("/")
            if (quantity == "normal_force" and wheelset in self._wheelsets
                    and side in ("left", "right")):
                values = self._outcome.output.normal_force
                index = self._wheelsets.index(wheelset)
                return np.asarray(values[:, index, ("left", "right").index(side)], dtype=float)
        return None

    def _sampled_track(self, wheelset: str) -> dict[str, np.ndarray]:
        """Track quantities at the wheelset (``track/<wheelset>`` of the result file)."""
        if wheelset not in self._track:
            from bogie_cli.simulation import wheelset_offsets

            output, tables, model = self._outcome.output, self._outcome.track, self._outcome.model
            sampled: dict[str, np.ndarray] = {}
            if tables is not None and model is not None and wheelset in self._wheelsets:
                offsets = wheelset_offsets(model.topology, self._wheelsets)
                index = self._wheelsets.index(wheelset)
                sampled = {key: values for key, values in
                           tables.sample(output.distance + offsets[index]).items()
                           if key != "distance"}
            self._track[wheelset] = sampled
        return self._track[wheelset]
