"""`bogie gsa` on the real simulation path (model A through the study runner).

No published index exists for this model, so the checks are properties any correct variance
decomposition has (0 <= S_i <= S_Ti, sum S_i <= 1, M-DRM's multiplicative surrogate gives
sum over all subsets = 1), the bookkeeping (runs, labels per scenario), and that the shipped
Paper D study's parameter paths exist in the scenario schema.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from bogie_cli.cli.main import app
from bogie_cli.errors import InputError
from bogie_cli.studies.gsa import read_gsa
from bogie_cli.studies.gsa_files import write_plan

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "scenarios" / "studies"


def test_small_model_a_study_through_runner(tmp_path):
    # Two inputs, one scenario, 3 points: 5 simulations of 600 m, a few seconds.
    study = tmp_path / "study.yaml"
    study.write_text(f"""
kind: gsa
scenarios:
  - {{path: {ROOT / 'scenarios/default.yaml'}, name: tangent, overrides: {{distance: 600.0}}}}
seed: 1
inputs:
  - {{path: vehicle.primary.lateral.stiffness, distribution: "uniform(1.942e6, 5.826e6)"}}
  - {{path: vehicle.secondary.lateral.damping, distribution: "uniform(16.0e3, 48.0e3)"}}
outputs: [wear.energy_rms, comfort.nmv]
method: {{name: mdrm, points: 3}}
""")
    output = tmp_path / "gsa.h5"
    result = CliRunner().invoke(app, ["gsa", str(study), "-o", str(output)])
    assert result.exit_code == 0, (result.output, result.exception)
    data = read_gsa(output)
    assert data["runs"] == 5 and data["outputs"] == ["wear.energy_rms", "comfort.nmv"]
    for label, entry in data["indices"].items():
        first, total = entry["first_order"], entry["total_order"]
        # Variance-decomposition identities (exact for the M-DRM surrogate, rounding only).
        assert np.all(first >= -1e-12) and np.all(total >= first - 1e-12), label
        assert np.sum(first) <= 1 + 1e-12 and np.all(total <= 1 + 1e-12), label
        assert entry["variance"] > 0 and entry["mean"] > 0, label  # positive metrics
    # The same centre run through the simulation directly: M-DRM stored h(c) for that design.
    from bogie_cli.simulation import evaluate_scenario_metrics

    centre = evaluate_scenario_metrics(
        ROOT / "scenarios/default.yaml",
        {"distance": 600.0, "vehicle.primary.lateral.stiffness": 3.884e6,
         "vehicle.secondary.lateral.damping": 32.0e3}, seed=1)
    assert data["indices"]["comfort.nmv"]["centre_value"] == pytest.approx(
        centre["comfort.nmv"], rel=1e-12)  # deterministic, same seed: identical up to rounding


@pytest.mark.slow
def test_paper_d_ci_study_runs_end_to_end(tmp_path):
    output = tmp_path / "paper_d_ci.h5"
    result = CliRunner().invoke(app, ["gsa", str(STUDIES / "paper_d_suspension_ci.yaml"),
                                      "-o", str(output)])
    assert result.exit_code == 0, (result.output, result.exception)
    data = read_gsa(output)
    assert data["runs"] == 1 + 4 * 2  # 4 inputs, 3 points, middle node reused
    assert data["outputs"] == [f"{s}/{m}" for s in ("tangent", "curve")
                               for m in ("wear.energy_rms", "comfort.nmv",
                                         "safety.track_shift_force")]
    for label, entry in data["indices"].items():
        first, total = entry["first_order"], entry["total_order"]
        assert np.all(np.isfinite(first)) and np.all(np.isfinite(total)), label
        # Variance-decomposition identities (exact for the M-DRM surrogate, rounding only).
        assert np.all(first >= -1e-12) and np.all(total <= 1 + 1e-12), label
        assert np.all(total >= first - 1e-12), label
        assert np.sum(first) <= 1 + 1e-12, label
        assert entry["variance"] > 0 and entry["mean"] > 0, label  # positive metrics
        assert entry["cut_values"].shape == (4, 3), label
    # Primary lateral stiffness drives tangent-track wear (yaw/lateral guidance of the wheelsets).
    assert data["indices"]["tangent/wear.energy_rms"]["ranking"][0] == (
        "vehicle.primary.lateral.stiffness")


@pytest.mark.parametrize("name", ["paper_d_suspension.yaml", "paper_d_suspension_ci.yaml"])
def test_paper_d_paths_exist_in_schema(tmp_path, name):
    info = write_plan(STUDIES / name, tmp_path / "plan.h5")  # validates every input path
    assert info["method"] == "mdrm"
    if "ci" in name:
        assert info["runs"] == 1 + len(info["inputs"]) * (3 - 1)
    else:
        assert info["runs"] == 1 + len(info["inputs"]) * (5 - 1) + 24  # + validation runs


def test_plan_rejects_unknown_parameter_path(tmp_path):
    text = (STUDIES / "paper_d_suspension_ci.yaml").read_text().replace(
        "vehicle.secondary.lateral.damping", "vehicle.secondary.lateral.dampnig")
    study = tmp_path / "study.yaml"
    study.write_text(text.replace("../default.yaml", str(ROOT / "scenarios/default.yaml"))
                     .replace("../curve_r1200.yaml", str(ROOT / "scenarios/curve_r1200.yaml")))
    with pytest.raises(InputError, match="dampnig"):
        write_plan(study, tmp_path / "plan.h5")
