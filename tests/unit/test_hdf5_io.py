"""Result files: atomic writes, metrics round trip, type/version checks."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from bogie_cli.errors import ResultFileError
from bogie_cli.io.hdf5 import (
    atomic_h5,
    open_result,
    read_metrics,
    write_dataset,
    write_header,
    write_metric,
)


def test_metrics_round_trip(tmp_path):
    path = tmp_path / "run.h5"
    with atomic_h5(path) as h5:
        write_header(h5, "bogie.simulation", "ok")
        write_dataset(h5, "time", np.arange(5.0), "s", "time")
        write_metric(h5, "comfort.nmv", 1.5, "1", "EN 12299 N_MV", limit=None)
        write_metric(h5, "safety.derailment_quotient", 0.3, "1", "EN 14363", limit=0.8)
    with open_result(path, "bogie.simulation") as h5:
        metrics = read_metrics(h5)
        assert h5["time"].attrs["units"] == "s"
    assert metrics["comfort.nmv"]["value"] == 1.5
    assert metrics["safety.derailment_quotient"]["limit"] == 0.8


def test_failure_leaves_no_file_and_keeps_existing(tmp_path):
    path = tmp_path / "run.h5"
    with pytest.raises(RuntimeError), atomic_h5(path) as h5:
        write_header(h5, "bogie.simulation", "ok")
        raise RuntimeError("crash mid-write")
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []  # no temporary left behind

    with atomic_h5(path) as h5:
        write_header(h5, "bogie.simulation", "ok")
        h5["x"] = 1.0
    before = path.read_bytes()
    with pytest.raises(RuntimeError), atomic_h5(path, copy_existing=True) as h5:
        h5["y"] = 2.0
        raise RuntimeError("crash while amending")
    assert path.read_bytes() == before


def test_open_result_rejects_foreign_files(tmp_path):
    with pytest.raises(ResultFileError, match="does not exist"):
        open_result(tmp_path / "nope.h5")
    text = tmp_path / "text.h5"
    text.write_text("not hdf5")
    with pytest.raises(ResultFileError, match="HDF5"):
        open_result(text)
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as h5:
        h5["a"] = 1
    with pytest.raises(ResultFileError, match="not a bogie file"):
        open_result(foreign)
    other = tmp_path / "other.h5"
    with atomic_h5(other) as h5:
        write_header(h5, "bogie.gsa", "ok")
    with pytest.raises(ResultFileError, match="expected"):
        open_result(other, "bogie.simulation")
