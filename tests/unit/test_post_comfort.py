"""Comfort post-processor: input checking, documented short-record behaviour, offsets."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.post import Metric, RecordTooShort, comfort_class, comfort_metrics
from bogie_cli.post.filters import weighting_magnitude

FS = 200.0


def test_record_shorter_than_one_block_is_an_error():
    a = np.zeros((int(4.9 * FS), 2, 3))
    with pytest.raises(RecordTooShort, match="5 s block") as info:
        comfort_metrics(a, FS)
    # Both a user error (exit 2) and a ValueError for library callers.
    assert isinstance(info.value, InputError) and isinstance(info.value, ValueError)


def test_bad_inputs_name_what_was_expected():
    a = np.zeros((int(10 * FS), 2, 3))
    with pytest.raises(InputError, match="3 dimensions"):
        comfort_metrics(a[:, :, 0], FS)
    with pytest.raises(InputError, match="last axis"):
        comfort_metrics(a[:, :, :2], FS)
    with pytest.raises(InputError, match="point names"):
        comfort_metrics(a, FS, point_names=["only_one"])
    with pytest.raises(InputError, match="160 Hz"):
        comfort_metrics(a, 100.0)
    bad = a.copy()
    bad[3, 0, 1] = np.nan
    with pytest.raises(InputError, match="NaN"):
        comfort_metrics(bad, FS)
    with pytest.raises(InputError):
        comfort_class(float("nan"))


def test_quasi_static_offset_enters_rms_but_not_weighted_metrics():
    # A constant lateral acceleration (steady curving) of 0.6 m/s^2 on top of a 1 Hz sine:
    # thesis Eq. 2 RMS includes it, sqrt(0.6^2 + A^2/2) exactly; the weightings have a
    # 0.4 Hz high-pass (zero DC gain, REFERENCES 5.1/5.2), so ISO and N_MV see the sine only.
    t = np.arange(0.0, 30.0, 1.0 / FS)
    a = np.zeros((t.size, 1, 3))
    a[:, 0, 1] = 0.6 + 0.2 * np.sin(2 * np.pi * t)
    m = comfort_metrics(a, FS)
    assert isinstance(m["nmv"], Metric)
    assert m["rms_lateral"].value == pytest.approx(np.sqrt(0.36 + 0.02), rel=1e-9)
    # 1e-6: odd-reflection start, see tests/validation/test_comfort.py.
    expected = float(weighting_magnitude("Wd", 1.0)) * 0.2 / np.sqrt(2)
    assert m["iso2631_lateral"].value == pytest.approx(expected, rel=1e-6)
    assert m["nmv"].value == pytest.approx(6.0 * expected, rel=1e-6)
    assert m["nmv"].classification == "very comfortable"
