"""The SLURM recipe's Dask config file and the runner's worker settings say the same thing."""

from __future__ import annotations

from pathlib import Path

import yaml

from bogie_cli.studies.runner import DASK_WORKER_CONFIG

CONFIG_FILE = Path(__file__).resolve().parents[2] / "examples/slurm/dask/bogie-workers.yaml"


def _get(document, dotted):
    node = document
    for key in dotted.split("."):
        node = node[key]
    return node


def test_recipe_config_matches_runner_settings():
    document = yaml.safe_load(CONFIG_FILE.read_text())
    for key, value in DASK_WORKER_CONFIG.items():
        if key.startswith("distributed.admin.system-monitor.gil"):
            continue  # only active where gilknocker is installed; harmless to leave out
        assert _get(document, key) == value, key


def test_local_cluster_workers_get_no_trim_threshold():
    # In a fresh process, as the bench and a user script apply it before starting a cluster
    # (other tests in this session have live Dask clients that touch the global config).
    import subprocess
    import sys

    code = ("import dask, distributed\n"
            "from bogie_cli.studies.runner import DASK_WORKER_CONFIG\n"
            "dask.config.set(DASK_WORKER_CONFIG)\n"
            "environ = dask.config.get('distributed.nanny.pre-spawn-environ')\n"
            "print(environ.get('MALLOC_TRIM_THRESHOLD_'))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == "None"
