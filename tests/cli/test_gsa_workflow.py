"""End-to-end `bogie gsa` cluster workflow: plan, run (3 shards, one interrupted), merge, analyze.

The reference is the one-machine `bogie gsa STUDY` run of the same study: the sharded path must
give bit-identical indices. Merge must reject incomplete, conflicting and mixed-plan part sets.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from bogie_cli.cli.main import app
from bogie_cli.errors import InputError
from bogie_cli.plotting import plot_gsa
from bogie_cli.studies.gsa import read_gsa, summarize_gsa, top_variables
from bogie_cli.studies.gsa_files import merge_parts

RUNNER = CliRunner()
BOGIE = [sys.executable, "-m", "bogie_cli.cli.main"]

SOBOL_G_STUDY = """
kind: gsa
name: G function, Saltelli
problem: {name: sobol_g, a: [78, 12, 0.5, 2, 97, 33]}
inputs:
  x1: uniform(0, 1)
  x2: uniform(0, 1)
  x3: uniform(0, 1)
  x4: uniform(0, 1)
  x5: uniform(0, 1)
  x6: uniform(0, 1)
method: {name: sobol, samples: 64, seed: 5}
"""


def _invoke(*args: str):
    result = RUNNER.invoke(app, [str(a) for a in args])
    assert result.exit_code == 0, (result.output, result.exception)
    return result


@pytest.fixture()
def study(tmp_path: Path) -> Path:
    path = tmp_path / "study.yaml"
    path.write_text(SOBOL_G_STUDY)
    return path


def test_sharded_run_with_interruption_matches_one_machine(tmp_path, study):
    _invoke("gsa", study, "-o", tmp_path / "single.h5")
    plan = tmp_path / "plan.h5"
    _invoke("gsa", "plan", study, "-o", plan)
    parts = [tmp_path / f"part_{i}.h5" for i in range(3)]
    _invoke("gsa", "run", plan, "--shard", "0/3", "-o", parts[0])
    # Shard 1 is "preempted" after 50 rows; a stray temporary file is what a SIGKILL mid-write
    # leaves behind. Merging now must fail; rerunning the same command completes the shard.
    _invoke("gsa", "run", plan, "--shard", "1/3", "-o", parts[1], "--max-rows", "50",
            "--batch-size", "7")
    (tmp_path / ".part_1.h5.junk.tmp").write_bytes(b"partial")
    with h5py.File(parts[1]) as h5:
        assert len(h5["row"]) == 50 and h5.attrs["status"] == "partial"
    _invoke("gsa", "run", plan, "--shard", "2/3", "-o", parts[2])
    with pytest.raises(InputError, match="incomplete"):
        merge_parts(parts, tmp_path / "runs.h5", plan)
    rerun = _invoke("gsa", "run", plan, "--shard", "1/3", "-o", parts[1])
    assert f"{512 // 3 + 1 - 50} new rows" in rerun.output  # only the missing rows are evaluated
    again = _invoke("gsa", "run", plan, "--shard", "1/3", "-o", parts[1])
    assert "0 new rows" in again.output  # idempotent
    _invoke("gsa", "merge", *parts, "-o", tmp_path / "runs.h5")
    _invoke("gsa", "analyze", tmp_path / "runs.h5", "-o", tmp_path / "sharded.h5")
    single, sharded = read_gsa(tmp_path / "single.h5"), read_gsa(tmp_path / "sharded.h5")
    for key in ("first_order", "total_order", "first_order_confidence"):
        # Same rows, same values, same seeded bootstrap: identical to the last bit.
        np.testing.assert_array_equal(single["indices"]["y"][key], sharded["indices"]["y"][key])
    assert single["plan_hash"] == sharded["plan_hash"]


def test_sigkilled_shard_resumes(tmp_path, study):
    plan = tmp_path / "plan.h5"
    _invoke("gsa", "plan", study, "-o", plan)
    part = tmp_path / "part_0.h5"
    command = [*BOGIE, "gsa", "run", str(plan), "--shard", "0/1", "-o", str(part),
               "--batch-size", "1"]
    env = {**os.environ, "NUMBA_CACHE_DIR": os.environ.get("NUMBA_CACHE_DIR", ".numba_cache")}
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not part.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.3)
    process.send_signal(signal.SIGKILL)
    process.wait()
    # Whatever was under the final name is a complete, readable part file (atomic rewrite).
    with h5py.File(part) as h5:
        done = len(h5["row"])
    assert done <= 512
    _invoke("gsa", "run", plan, "--shard", "0/1", "-o", part)
    _invoke("gsa", "merge", part, "-o", tmp_path / "runs.h5")
    _invoke("gsa", "analyze", tmp_path / "runs.h5", "-o", tmp_path / "gsa.h5")
    _invoke("gsa", study, "-o", tmp_path / "single.h5")
    np.testing.assert_array_equal(read_gsa(tmp_path / "gsa.h5")["indices"]["y"]["total_order"],
                                  read_gsa(tmp_path / "single.h5")["indices"]["y"]["total_order"])


def test_merge_rejects_conflicting_duplicates_and_mixed_plans(tmp_path, study):
    plan = tmp_path / "plan.h5"
    _invoke("gsa", "plan", study, "-o", plan)
    part = tmp_path / "part_0.h5"
    _invoke("gsa", "run", plan, "-o", part)
    copy = tmp_path / "copy.h5"
    copy.write_bytes(part.read_bytes())
    merge_parts([part, copy], tmp_path / "runs.h5", plan)  # identical duplicates are accepted
    with h5py.File(copy, "a") as h5:
        h5["values"][3, 0, 0] += 1.0
    with pytest.raises(InputError, match="appears twice with different results"):
        merge_parts([part, copy], tmp_path / "runs.h5", plan)
    other_study = tmp_path / "other.yaml"
    other_study.write_text(SOBOL_G_STUDY.replace("seed: 5", "seed: 6"))
    other_plan = tmp_path / "other_plan.h5"
    _invoke("gsa", "plan", other_study, "-o", other_plan)
    other_part = tmp_path / "other_part.h5"
    _invoke("gsa", "run", other_plan, "-o", other_part)
    with pytest.raises(InputError, match="different plans"):
        merge_parts([part, other_part], tmp_path / "runs.h5", plan)
    # Through the real entry point: a user error is one paragraph and exit code 2.
    done = subprocess.run([*BOGIE, "gsa", "merge", str(other_part), "-o", str(tmp_path / "r.h5"),
                           "--plan", str(plan)], capture_output=True, text=True)
    assert done.returncode == 2
    assert "do not belong to this plan" in done.stderr and "Traceback" not in done.stderr


def test_summary_plots_top_and_alias(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(SOBOL_G_STUDY.replace("{name: sobol, samples: 64, seed: 5}",
                                           "{name: mdrm, points: 5}"))
    _invoke("sensitivity", study, "-o", tmp_path / "gsa.h5")
    summary = summarize_gsa(tmp_path / "gsa.h5")
    assert summary["filetype"] == "bogie.gsa" and summary["method"] == "mdrm"
    assert summary["outputs"]["y"]["ranking"][0] == "x3"
    files = plot_gsa(tmp_path / "gsa.h5", tmp_path / "plots")
    assert [f.name for f in files] == ["gsa_y.png", "gsa_heatmap.png"]
    assert all(f.stat().st_size > 1000 for f in files)
    result = _invoke("gsa", "top", tmp_path / "gsa.h5", "--k", "2")
    import yaml

    variables = yaml.safe_load(result.output)["variables"]
    assert [v["path"] for v in variables] == ["x3", "x4"]
    assert variables[0]["lower"] == 0 and variables[0]["upper"] == 1  # uniform support
    from bogie_cli.config.study import DesignVariable

    for item in variables:  # the printed block is what `bogie optimize` accepts as variables
        DesignVariable.model_validate(item)
    assert top_variables(tmp_path / "gsa.h5", 1, "y")[0]["path"] == "x3"
    with pytest.raises(InputError, match="no output"):
        top_variables(tmp_path / "gsa.h5", 1, "comfort.nmv")


def test_one_machine_study_retries_failed_rows(tmp_path, study):
    # The analysis refuses a runs table with failed rows and says to rerun with --retry-failed;
    # the one-machine command (bogie gsa STUDY) takes that option too, re-runs only those rows
    # and then gives the indices of a clean run.
    output = tmp_path / "g.h5"
    _invoke("gsa", study, "-o", output)
    reference = read_gsa(output)
    part = tmp_path / "g.work" / "part_0.h5"
    with h5py.File(part, "r+") as h5:
        status = h5["status"]
        status[3] = b"failed" if status.dtype.kind == "S" else "failed"
    refused = subprocess.run([*BOGIE, "gsa", str(study), "-o", str(output)], capture_output=True,
                             text=True, timeout=300)
    assert refused.returncode == 2, refused.stderr
    assert "--retry-failed" in refused.stderr and "row 3" in refused.stderr
    assert "Traceback" not in refused.stderr
    _invoke("gsa", study, "-o", output, "--retry-failed")
    retried = read_gsa(output)
    for label, table in reference["indices"].items():
        for key in ("first_order", "total_order"):
            np.testing.assert_array_equal(retried["indices"][label][key], table[key])
