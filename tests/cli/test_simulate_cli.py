"""`bogie simulate` / `inspect` / `report` / `validate` end to end on small model A runs."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from tests.cli.conftest import SCENARIOS, run_subprocess

SHORT = ["--set", "distance=420", "--set", "post.settle_distance=50"]

#: Metric names the foundation issue requires in every model A result.
REQUIRED_METRICS = [
    "comfort.rms_lateral", "comfort.rms_vertical", "comfort.wz_lateral", "comfort.wz_vertical",
    "comfort.iso2631_lateral", "comfort.iso2631_vertical", "comfort.nmv",
    "safety.track_shift_force", "safety.track_shift_force_limit", "safety.stability_rms",
    "safety.stability_rms_limit", "safety.derailment_quotient",
    "safety.derailment_quotient_limit", "wear.energy_rms", "wear.archard_volume",
]


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    from bogie_cli.cli.main import run

    out = tmp_path_factory.mktemp("run") / "default.h5"
    with pytest.raises(SystemExit) as stop:
        run(["simulate", str(SCENARIOS / "default.yaml"), "-o", str(out), *SHORT, "--quiet"])
    assert stop.value.code == 0
    return out


def test_simulate_writes_self_describing_file(default_run):
    with h5py.File(default_run, "r") as h5:
        assert h5.attrs["filetype"] == "bogie.simulation"
        assert h5.attrs["status"] == "ok"
        assert "tangent_200kmh" in h5["scenario"][()].decode()
        assert h5["time"].attrs["units"] == "s"
        assert h5["states/wheelset_0/lateral_displacement"].attrs["units"] == "m"
        assert h5["contact/wheelset_3/right/lateral_force"].attrs["units"] == "N"
        assert h5["accelerations/floor"].shape[1:] == (3, 3)
        nmv = h5["metrics/comfort/nmv"]
        assert nmv.attrs["units"] == "1" and "12299" in nmv.attrs["method"]
        assert "provenance" in h5 and "numpy_version" in h5["provenance"].attrs


def test_inspect_json_has_the_required_metrics(default_run, bogie):
    code, out, _ = bogie("inspect", default_run, "--json")
    assert code == 0
    summary = json.loads(out)
    assert summary["status"] == "ok"
    for name in REQUIRED_METRICS:
        assert name in summary["metrics"], name
        assert np.isfinite(summary["metrics"][name])
    # Physical sanity of the Manchester vehicle on low-level irregularities (not an oracle:
    # bounds a railway engineer would accept for a passenger car at 200 km/h on good track).
    assert 0.0 < summary["metrics"]["comfort.nmv"] < 5.0
    assert summary["metrics"]["safety.derailment_quotient"] < 0.8
    assert summary["limits"]["safety.track_shift_force"] == pytest.approx(
        summary["metrics"]["safety.track_shift_force_limit"])


def test_same_input_same_file_contents(default_run, tmp_path, bogie):
    again = tmp_path / "again.h5"
    code, _, _ = bogie("simulate", SCENARIOS / "default.yaml", "-o", again, *SHORT, "--quiet")
    assert code == 0

    def datasets(path):
        found = {}
        with h5py.File(path, "r") as h5:
            h5.visititems(lambda name, node: found.__setitem__(name, node[()])
                          if isinstance(node, h5py.Dataset) else None)
        return found

    first, second = datasets(default_run), datasets(again)
    assert first.keys() == second.keys()
    for name in first:
        assert np.array_equal(first[name], second[name]), name


def test_seed_and_overrides_change_the_run(default_run, tmp_path, bogie):
    other = tmp_path / "other.h5"
    code, _, _ = bogie("simulate", SCENARIOS / "default.yaml", "-o", other, *SHORT,
                       "--seed", "7", "--quiet")
    assert code == 0
    with h5py.File(default_run, "r") as a, h5py.File(other, "r") as b:
        assert not np.array_equal(a["states/carbody/lateral_displacement"][()],
                                  b["states/carbody/lateral_displacement"][()])


def test_report_writes_plots(default_run, tmp_path, bogie):
    code, out, _ = bogie("report", default_run, "-o", tmp_path / "report")
    assert code == 0
    names = {p.name for p in (tmp_path / "report").iterdir()}
    assert {"displacements.png", "accelerations.png", "creep_forces.png", "safety.png",
            "comfort.png", "summary.txt"} <= names


def test_shipped_scenarios_validate(bogie):
    files = sorted(SCENARIOS.glob("*.yaml")) + sorted(SCENARIOS.glob("*/*.yaml"))
    assert files
    code, out, err = bogie("validate", *files)
    assert code == 0, err
    assert out.count(": OK") == len(files)


def test_divergence_is_recorded_not_fatal(tmp_path):
    # A 1e10 N/m primary longitudinal spring with a 1 ms step is beyond RK4's stability region:
    # the run must stop with a failed status and a reason, and exit code 3.
    out = tmp_path / "diverged.h5"
    result = run_subprocess("simulate", SCENARIOS / "default.yaml", "-o", out, *SHORT,
                            "--set", "vehicle.primary.longitudinal.stiffness=1e10",
                            "--set", "solver.time_step=0.001")
    assert result.returncode == 3, result.stderr
    assert "Traceback" not in result.stderr
    with h5py.File(out, "r") as h5:
        assert h5.attrs["status"] == "failed"
        assert "exceeded" in h5.attrs["message"] or "NaN" in h5.attrs["message"]
    assert [p.name for p in tmp_path.iterdir()] == ["diverged.h5"]  # no temporary left


def test_schema_lists_fields_with_units_and_bounds(bogie):
    code, out, err = bogie("schema", "scenario")
    assert code == 0, err
    assert "vehicle[model_a].carbody.mass: float [kg] = 32000.0  (> 0)" in out
    assert "speed: float [m/s] = (required)  (> 0)" in out
    assert ".root" not in out  # the vehicle union is transparent in YAML paths
    for name in ("vehicle", "track", "solver", "optimize", "gsa"):
        code, out, err = bogie("schema", name)
        assert code == 0 and out.strip(), (name, err)
