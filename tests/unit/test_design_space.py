"""Design space and study schema: vectors <-> overrides, log scale, grouped paths, errors."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.config.study import OptimizeStudy, ParameterPath, ScenarioReference
from bogie_cli.errors import InputError
from bogie_cli.io.yaml_files import validate_model
from bogie_cli.studies.design_space import DesignSpace
from bogie_cli.studies.optimize import Formulation, load_optimize_study

DAMPERS = {
    "kind": "optimize",
    "problem": "bnh",
    "variables": [
        {"name": "x1", "path": "x1", "lower": 0.0, "upper": 5.0},
        {"path": "x2", "lower": 0.0, "upper": 3.0},
    ],
}


def _space(variables):
    study = validate_model(OptimizeStudy, {"kind": "optimize", "problem": "zdt1",
                                           "objectives": [{"metric": "f1"}, {"metric": "f2"}],
                                           "variables": variables})
    return DesignSpace(tuple(study.variables))


def test_grouped_paths_and_log_scale():
    space = _space([
        {"name": "primary", "paths": [f"vehicle.wheelset{i}.lateral.damping" for i in range(4)],
         "lower": 1.0e3, "upper": 1.0e5, "log_scale": True, "units": "N s/m"},
        {"path": "vehicle.secondary.lateral.damping", "lower": 0.0, "upper": 4.0e4},
    ])
    assert space.names == ["primary", "vehicle.secondary.lateral.damping"]
    overrides = space.overrides([2.0e4, 1.5e4])
    assert overrides == {**{f"vehicle.wheelset{i}.lateral.damping": 2.0e4 for i in range(4)},
                         "vehicle.secondary.lateral.damping": 1.5e4}
    lower, upper = space.search_bounds()
    np.testing.assert_array_equal(lower, [3.0, 0.0])  # log10(1e3) exactly
    np.testing.assert_array_equal(upper, [5.0, 4.0e4])
    # Midpoint of the unit cube: geometric mean for the log variable (sqrt(1e3 * 1e5) = 1e4),
    # arithmetic mean for the linear one.
    mid = space.from_unit([[0.5, 0.5]])[0]
    assert mid[0] == pytest.approx(1.0e4, rel=1e-12) and mid[1] == 2.0e4
    x = np.array([[1234.5, 321.0], [1.0e5, 0.0]])
    np.testing.assert_allclose(space.to_physical(space.to_search(x)), x, rtol=1e-14)
    with pytest.raises(InputError):
        space.check_inside([[10.0, 0.0]])


def test_problem_default_variables_and_objectives():
    study = validate_model(OptimizeStudy, {"kind": "optimize", "problem": {"name": "zdt1",
                                                                          "n_var": 5}})
    space = DesignSpace.from_study(study)
    assert space.names == ["x1", "x2", "x3", "x4", "x5"] and space.n_var == 5
    formulation = Formulation.build(study, None)
    assert [o.name for o in formulation.objectives] == ["f1", "f2"]
    study = validate_model(OptimizeStudy, DAMPERS)
    formulation = Formulation.build(study, None)
    assert [(t.metric, t.kind, t.limit) for t in formulation.thresholds] == [
        ("c1", "max", 25.0), ("c2", "min", 7.7)]
    # Thesis Eq. 27 normalised as g = (Gamma - Gamma_max)/|Gamma_max|.
    assert formulation.thresholds[0].normalised(30.0) == pytest.approx(0.2)
    assert formulation.thresholds[1].normalised(7.7) == 0.0


def test_aggregation_over_scenarios(tmp_path):
    (tmp_path / "a.yaml").write_text("x: 1\n")
    study = validate_model(OptimizeStudy, {
        "kind": "optimize",
        "scenarios": [{"path": "a.yaml", "name": "tangent"},
                      {"path": "a.yaml", "name": "curve", "overrides": {"distance": 300}}],
        "overrides": {"solver": {"step": 1e-3}},
        "variables": [{"path": "vehicle.primary.lateral.damping", "lower": 1, "upper": 2}],
        "objectives": [{"metric": "comfort.nmv", "aggregate": "mean"},
                       {"metric": "safety.track_shift_force", "aggregate": "per_scenario"}],
        "thresholds": [{"metric": "safety.derailment_quotient", "max": 0.8}],
    })
    formulation = Formulation.build(study, tmp_path / "study.yaml")
    assert [o.name for o in formulation.objectives] == [
        "comfort.nmv", "safety.track_shift_force@tangent", "safety.track_shift_force@curve"]
    assert dict(formulation.evaluators[1].options) == {"distance": 300, "solver.step": 1e-3}
    metrics = {"tangent": {"comfort.nmv": 1.0, "safety.track_shift_force": 10.0,
                           "safety.derailment_quotient": 0.5},
               "curve": {"comfort.nmv": 3.0, "safety.track_shift_force": 20.0,
                         "safety.derailment_quotient": 0.9}}
    objectives, constraints, values = formulation.assess(metrics)
    np.testing.assert_array_equal(objectives, [2.0, 10.0, 20.0])
    assert values[0] == 0.9  # worst scenario
    assert constraints[0] == pytest.approx((0.9 - 0.8) / 0.8, rel=1e-14)
    jobs = formulation.jobs(np.array([1.5]))
    assert len(jobs) == 2 and jobs[0].overrides == {"vehicle.primary.lateral.damping": 1.5}


@pytest.mark.parametrize("document, field", [
    ({"kind": "optimize"}, "scenarios"),
    ({"kind": "optimize", "problem": "zdt9"}, "problem.name"),
    ({"kind": "optimize", "problem": "zdt1", "algorithm": {"population": 2}},
     "algorithm.population"),
    ({"kind": "optimize", "problem": "zdt1", "thresholds": [{"metric": "f1"}]}, "thresholds"),
    ({"kind": "optimize", "problem": "zdt1",
      "variables": [{"path": "x1", "lower": -1, "upper": 1, "log_scale": True}]}, "variables"),
])
def test_schema_errors_name_the_field(tmp_path, document, field):
    import yaml

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(document))
    with pytest.raises(InputError) as caught:
        load_optimize_study(path)
    assert field in str(caught.value) and "bad.yaml" in str(caught.value)


def test_wrong_kind_and_missing_scenario(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("kind: gsa\nproblem: zdt1\n")
    with pytest.raises(InputError, match="kind: optimize"):
        load_optimize_study(path)
    path.write_text("kind: optimize\nscenarios:\n  - {path: missing.yaml, name: a}\n"
                    "variables:\n  - {path: distance, lower: 1, upper: 2}\n"
                    "objectives:\n  - {metric: comfort.nmv}\n  - {metric: wear.energy_rms}\n")
    with pytest.raises(InputError, match="scenarios.0.path"):
        load_optimize_study(path)


def test_shared_pieces_for_other_studies(tmp_path):
    from pydantic import TypeAdapter

    adapter = TypeAdapter(ParameterPath)
    assert adapter.validate_python("vehicle.primary.lateral.damping")
    with pytest.raises(ValueError):
        adapter.validate_python("vehicle..damping")
    reference = ScenarioReference(path="../default.yaml", name="tangent",
                                  overrides={"track": {"distance": 300}})
    assert reference.flat_overrides() == {"track.distance": 300}
    assert reference.resolved_path(tmp_path / "studies" / "s.yaml") == (tmp_path /
                                                                         "default.yaml")
