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
             "distance=500", "--set", "post.settle_distance=50", "--quiet"])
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
    code, out, err = bogie("post", copy, "--set", "post.settle_distance=150",
                           "--set", "post.wear.wear_coefficient=2e-4", "--json")
    assert code == 0, err
    after = _metrics(bogie, copy)
    assert after["comfort.nmv"] != before["comfort.nmv"]
    # Archard volume is linear in k (thesis Eq. 13); the settle distance also shortens it.
    assert after["wear.archard_volume"] < 2.0 * before["wear.archard_volume"]
    assert after["safety.track_shift_force_limit"] == before["safety.track_shift_force_limit"]


def test_post_refuses_simulation_settings_and_keeps_the_file(stored_run, tmp_path, bogie):
    copy = tmp_path / "copy.h5"
    shutil.copyfile(stored_run, copy)
    before = copy.read_bytes()
    code, _, err = bogie("post", copy, "--set", "speed=30")
    assert code == 2
    assert "post." in err
    assert copy.read_bytes() == before
