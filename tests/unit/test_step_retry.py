"""A run that fails with the automatic time step is repeated once at half of it.

The automatic RK4 step (engine.step_size) comes from the model linearised at rest; a run can
leave RK4's stability region where the linearisation did not (creep coefficients grow with the
dynamic wheel load). Such a failure is numerical and disappears at a smaller step, a physical
one (wheel climb, lift while hunting) does not: :func:`bogie_cli.simulation.run_scenario`
repeats a failed automatic-step run once at half the step and records it in the outcome and the
result file. The slow test is the case that showed it (Paper D soft configuration, model C).
"""

from __future__ import annotations

from pathlib import Path

import h5py
import pytest

from bogie_cli import simulation
from bogie_cli.config.scenario import load_scenario
from bogie_cli.engine import simulate as engine_simulate

REPO = Path(__file__).resolve().parents[2]
DEFAULT = REPO / "scenarios" / "default.yaml"


def _short(overrides=None):
    return load_scenario(DEFAULT, overrides={"distance": 120.0, "post.settle_distance": 20.0,
                                             **(overrides or {})})


def _failing_first(monkeypatch, fail_calls=1):
    real = engine_simulate.run_simulation
    steps = []

    def fake(model, speed, duration, solver, **kwargs):
        steps.append(float(solver.time_step))
        output = real(model, speed, duration, solver, **kwargs)
        if len(steps) <= fail_calls:
            output.status = "failed"
            output.reason = "wheel lift: the left wheel of wheelset_0 had no contact (test)"
        return output

    monkeypatch.setattr(engine_simulate, "run_simulation", fake)
    return steps


def test_failed_automatic_step_run_is_repeated_at_half_the_step(monkeypatch, tmp_path):
    steps = _failing_first(monkeypatch)
    loaded = _short()
    outcome = simulation.run_scenario(loaded)
    assert outcome.status == "ok"
    assert len(steps) == 2 and steps[1] == steps[0] / 2.0
    assert outcome.time_step == steps[1]
    assert f"{steps[0]:.6g} s" in outcome.time_step_note
    assert "wheel lift" in outcome.time_step_note
    simulation.write_result(tmp_path / "r.h5", loaded, outcome)
    with h5py.File(tmp_path / "r.h5", "r") as h5:
        assert h5.attrs["time_step"] == steps[1]
        assert h5.attrs["time_step_units"] == "s"
        assert "repeated at" in h5.attrs["time_step_note"]


def test_a_run_failing_at_both_steps_is_failed_and_says_so(monkeypatch):
    steps = _failing_first(monkeypatch, fail_calls=2)
    outcome = simulation.run_scenario(_short())
    assert outcome.status == "failed" and len(steps) == 2
    assert "wheel lift" in outcome.reason and outcome.time_step_note


def test_a_given_time_step_is_never_changed(monkeypatch):
    steps = _failing_first(monkeypatch)
    outcome = simulation.run_scenario(_short({"solver.time_step": 1.0e-3}))
    assert outcome.status == "failed" and steps == [1.0e-3]
    assert outcome.time_step == 1.0e-3 and outcome.time_step_note == ""


@pytest.mark.slow
def test_paper_d_soft_row_that_failed_at_the_automatic_step_runs():
    # Paper D soft configuration, design row 48 (M-DRM), R 1500 m at 54.25 m/s: with the
    # automatic 1 ms step the leading wheelset lifts at 0.395 s (21 m); at 0.5 ms and 0.25 ms
    # the run is normal (wear.energy_rms 27.2 N at 0.25 ms). The retry makes the study complete.
    from bogie_cli.studies.gsa import build_design, load_gsa_study, row_overrides

    path = REPO / "scenarios" / "studies" / "paper_d_model_c_soft.yaml"
    study = load_gsa_study(path)
    design = build_design(study)
    entries = {name: (p, o) for name, p, o in study.scenario_entries(path.parent)}
    scenario, overrides = entries["r1500"]
    loaded = load_scenario(scenario, overrides={**overrides, "post.wear_ecfa": False,
                                                **row_overrides(study, design.inputs[48])})
    outcome = simulation.run_scenario(loaded)
    assert outcome.status == "ok", outcome.reason
    assert outcome.time_step == pytest.approx(5.0e-4)
    assert "1 ms" in outcome.time_step_note or "0.001 s" in outcome.time_step_note
