"""ECF-A wear inside a run (scenario ``post.wear_ecfa: true``, issue 12 item 2).

The reference is ``bogie wear`` itself: the same scenario run without the option and
post-processed afterwards must give the same ``wear_ecfa.*`` values (the in-run path shows the
reader's selection, ``io.wear_results.motion_from_run``, the arrays ``bogie simulate`` would
write, without a file, so they are equal to round-off; a difference would mean the two paths
see different motions, profiles or settings). Models A (rigid placement on the profiles), B
(elastic wheelsets, the run's wheel loads) and C (per-element suspension, curve with measured
irregularities: rail roll and curvature in the search). The study
pre-flight accepts ``wear_ecfa`` metrics only where a run produces them.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from bogie_cli.results import open_result

REPO = Path(__file__).resolve().parents[2]
DEFAULT = REPO / "scenarios" / "default.yaml"


def _ecfa(path: Path) -> dict[str, float]:
    with open_result(path) as result:
        return {m.name: m.value for m in result.metrics.values() if m.group == "wear_ecfa"}


@pytest.mark.parametrize("scenario, distance", [
    (DEFAULT, 300), (REPO / "scenarios" / "tangent_180_model_b.yaml", 150),
    (REPO / "scenarios" / "studies" / "paper_d_model_c" / "curve_r300.yaml", 150)],
    ids=["model_a", "model_b", "model_c"])
def test_in_run_ecfa_metrics_equal_bogie_wear_on_the_saved_run(bogie, tmp_path, scenario,
                                                                distance):
    # Model B: elastic wheelsets, whose normal force source is bogie wear's default (the run's
    # wheel loads) rather than the rigid placement's (model A).
    code, _, err = bogie("simulate", scenario, "-o", tmp_path / "in_run.h5", "-q",
                         "--set", f"distance={distance}", "--set", "post.wear_ecfa=true")
    assert code == 0, err
    code, _, err = bogie("simulate", scenario, "-o", tmp_path / "plain.h5", "-q",
                         "--set", f"distance={distance}")
    assert code == 0, err
    assert _ecfa(tmp_path / "plain.h5") == {}
    code, _, err = bogie("wear", tmp_path / "plain.h5", "-q")
    assert code == 0, err
    in_run, afterwards = _ecfa(tmp_path / "in_run.h5"), _ecfa(tmp_path / "plain.h5")
    assert sorted(in_run) == [f"wear_ecfa.{name}" for name in (
        "archard_volume", "dissipated_energy", "energy_rms", "energy_rms_total")]
    for name, value in afterwards.items():
        assert value > 0
        assert math.isclose(in_run[name], value, rel_tol=1e-12), name


def _study(tmp_path: Path, overrides: str) -> Path:
    path = tmp_path / "study.yaml"
    path.write_text(
        "kind: optimize\n"
        f"scenarios: [{{path: {DEFAULT}, name: base, overrides: {overrides}}}]\n"
        "variables: [{name: d, path: vehicle.primary.lateral.damping, lower: 1.0e3, "
        "upper: 4.0e3}]\n"
        "objectives: [{metric: wear_ecfa.energy_rms}, {metric: wear.energy_rms}]\n"
        "thresholds: []\n"
        "algorithm: {population: 4, generations: 1}\n")
    return path


def test_study_may_use_ecfa_wear_only_when_its_runs_compute_it(bogie, tmp_path):
    code, out, err = bogie("validate", _study(tmp_path, "{distance: 300.0, post.wear_ecfa: true}"))
    assert code == 0, err
    code, out, err = bogie("validate", _study(tmp_path, "{distance: 300.0}"))
    assert code == 2
    assert "post.wear_ecfa: true" in err and "objectives" in err
    assert "Traceback" not in err
