"""The cluster recipe's mechanics on loopback, and a study killed with SIGKILL then resumed.

- `dask scheduler --scheduler-file` and `dask worker --scheduler-file` started as in
  `examples/slurm/optimize_dask.sbatch`, then `bogie optimize --scheduler-file`: same front as
  in-process (bitwise; the runner returns results in job order and evaluations are pure).
- `bogie optimize` in a subprocess, killed with SIGKILL after generation 2 is on disk, then
  `--resume`: the same front as an uninterrupted run with the same seed (bitwise), no design
  evaluated twice (ARCHITECTURE style rule 10).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from bogie_cli.studies.optimize import run_optimize_study

ROOT = Path(__file__).resolve().parents[2]
DASK = Path(sys.executable).parent / "dask"

STUDY = """kind: optimize
problem:
  name: zdt1
  n_var: 4
  delay: {delay}
algorithm:
  population: 10
  generations: 6
  seed: 11
"""


def _env():
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _front(path):
    with h5py.File(path, "r") as h5:
        return (h5["pareto/designs"][()], h5["pareto/objectives"][()],
                h5["archive/designs"][()], str(h5.attrs["status"]))


def _bogie(*args, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "bogie_cli.cli.main", "optimize",
                             *map(str, args)], env=_env(), cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kwargs)


@pytest.fixture()
def reference(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(STUDY.format(delay=0.0))
    output = tmp_path / "reference.h5"
    run_optimize_study(study, output)
    return _front(output)


def test_dask_cli_scheduler_and_workers(tmp_path, reference):
    if not DASK.exists():
        pytest.skip("dask command-line tool not installed")
    scheduler_file = tmp_path / "scheduler.json"
    env = _env()
    scheduler = subprocess.Popen(
        [str(DASK), "scheduler", "--scheduler-file", str(scheduler_file), "--host",
         "127.0.0.1", "--port", "0", "--no-dashboard"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = None
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() or not scheduler_file.stat().st_size:
            assert time.monotonic() < deadline, "scheduler did not start"
            time.sleep(0.2)
        workers = subprocess.Popen(
            [str(DASK), "worker", "--scheduler-file", str(scheduler_file), "--nthreads", "1",
             "--nworkers", "2", "--no-dashboard", "--local-directory", str(tmp_path)],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        study = tmp_path / "study.yaml"
        study.write_text(STUDY.format(delay=0.0))
        output = tmp_path / "dask.h5"
        process = _bogie(study, "-o", output, "--scheduler-file", scheduler_file, "--quiet")
        out, err = process.communicate(timeout=180)
        assert process.returncode == 0, err.decode()
        designs, objectives, archive, status = _front(output)
        assert status == "complete"
        assert np.array_equal(designs, reference[0])
        assert np.array_equal(objectives, reference[1])
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
    finally:
        for process in (workers, scheduler):
            if process is not None:
                process.terminate()
                try:
                    process.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    process.kill()


def test_sigkill_then_resume(tmp_path, reference):
    study = tmp_path / "study.yaml"
    # 10 designs x 0.05 s = 0.5 s per generation: time to see generation 2 on disk and kill.
    study.write_text(STUDY.format(delay=0.05))
    output = tmp_path / "killed.h5"
    process = _bogie(study, "-o", output, "--quiet")
    deadline = time.monotonic() + 120
    generation = 0
    while generation < 2:
        assert process.poll() is None, "the study ended before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.05)
        if output.exists():
            try:
                with h5py.File(output, "r") as h5:
                    generation = int(h5["state"].attrs["generation"])
            except (OSError, KeyError):
                continue
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=30)
    assert process.returncode == -signal.SIGKILL
    killed_at = _front(output)
    assert killed_at[3] == "running"  # the last checkpoint, as SIGKILL leaves it
    resumed = _bogie(study, "-o", output, "--resume", "--quiet")
    _, err = resumed.communicate(timeout=180)
    assert resumed.returncode == 0, err.decode()
    designs, objectives, archive, status = _front(output)
    assert status == "complete"
    # Bitwise the uninterrupted front of the same seed (the delay does not change values).
    assert np.array_equal(designs, reference[0])
    assert np.array_equal(objectives, reference[1])
    assert len(np.unique(archive, axis=0)) == len(archive) == len(reference[2])
