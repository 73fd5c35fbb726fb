"""`bogie post`: the post-processors run on a stored result without re-running it."""

from __future__ import annotations

import json
import shutil

import pytest

from tests.cli.conftest import SCENARIOS


@pytest.fixture(scope="module")
def stored_run(tmp_path_factory):
    from bogie_cli.cli.main import run

    out = tmp_path_factory.mktemp("post") / "run.h5"
    with pytest.raises(SystemExit) as stop:
        run(["simulate", str(SCENARIOS / "default.yaml"), "-o", str(out), "--set",
             "distance=800", "--set", "post.settle_distance=50", "--quiet"])
    assert stop.value.code == 0
    return out


def _metrics(bogie, path):
    code, out, err = bogie("inspect", path, "--json")
    assert code == 0, err
    return json.loads(out)["metrics"]


def test_post_on_the_stored_file_reproduces_the_run_metrics(stored_run, tmp_path, bogie):
    copy = tmp_path / "copy.h5"
    shutil.copyfile(stored_run, copy)
    before = _metrics(bogie, copy)
    code, _, err = bogie("post", copy)
    assert code == 0, err
    assert _metrics(bogie, copy) == before  # same arrays, same functions: identical numbers


def test_post_settings_change_the_metrics_only(stored_run, tmp_path, bogie):
    copy = tmp_path / "copy.h5"
    shutil.copyfile(stored_run, copy)
    before = _metrics(bogie, copy)
    code, _, err = bogie("post", copy, "--set", "post.settle_distance=150")
    assert code == 0, err
    settled = _metrics(bogie, copy)
    assert settled["comfort.nmv"] != before["comfort.nmv"]
    assert settled["safety.track_shift_force_limit"] == before["safety.track_shift_force_limit"]
    code, _, err = bogie("post", copy, "--set", "post.settle_distance=150",
                         "--set", "post.wear.wear_coefficient=2e-4")
    assert code == 0, err
    doubled = _metrics(bogie, copy)
    # Archard's law (thesis Eq. 13) is linear in k: twice the default 1e-4 doubles the volume.
    assert doubled["wear.archard_volume"] == pytest.approx(2.0 * settled["wear.archard_volume"],
                                                           rel=1e-12)
    assert doubled["comfort.nmv"] == settled["comfort.nmv"]


def test_post_refuses_simulation_settings_and_keeps_the_file(stored_run, tmp_path, bogie):
    copy = tmp_path / "copy.h5"
    shutil.copyfile(stored_run, copy)
    before = copy.read_bytes()
    code, _, err = bogie("post", copy, "--set", "speed=30")
    assert code == 2
    assert "post." in err
    assert copy.read_bytes() == before


def test_every_post_setting_reaches_its_metric(stored_run, tmp_path, bogie):
    # Each post setting of the schema must change what it names (none may be accepted and then
    # ignored): EN 12299 block length and percentile, EN 14363 low-pass cut-off.
    copy = tmp_path / "copy.h5"
    shutil.copyfile(stored_run, copy)
    base = _metrics(bogie, copy)
    for setting, metric in (("post.comfort.block_duration=2.5", "comfort.nmv"),
                            ("post.comfort.percentile=50", "comfort.nmv"),
                            ("post.safety.low_pass_frequency=5", "safety.track_shift_force")):
        shutil.copyfile(stored_run, copy)
        code, _, err = bogie("post", copy, "--set", setting)
        assert code == 0, err
        assert _metrics(bogie, copy)[metric] != base[metric], setting


def test_post_on_a_file_without_wheel_forces_is_a_clear_error(tmp_path, bogie):
    import numpy as np

    from bogie_cli.io.wear_results import write_motion_file

    path = tmp_path / "motion.h5"
    n = 50
    write_motion_file(path, np.arange(n) / 100.0, 30.0, np.zeros((1, n, 12)),
                      np.zeros((1, n, 6)), "name: x\n")
    code, _, err = bogie("post", path)
    assert code == 2
    assert "motion.h5" in err and "lacks" in err
