"""Measured-irregularity CSV files: reading, units, resampling and every bad-input case."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.track.alignment import tangent
from bogie_cli.track.build import MeasuredIrregularitySpec, build_tables
from bogie_cli.track.measured import read_measured_irregularities, resample_measured

HEADER = "distance,lateral_alignment,vertical_level,cross_level,gauge_deviation"
SHIPPED = Path(__file__).resolve().parents[2] / "scenarios" / "tracks"


def _write(tmp_path, text, name="irr.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_reads_metres_and_millimetres(tmp_path):
    rows = "0.0,1.0,2.0,3.0,4.0\n1.0,2.0,4.0,6.0,8.0\n2.0,0.0,0.0,0.0,0.0\n"
    p = _write(tmp_path, "# comment\n" + HEADER + "\n" + rows)
    d, v = read_measured_irregularities(p)
    np.testing.assert_array_equal(d, [0.0, 1.0, 2.0])
    np.testing.assert_array_equal(v["cross_level"], [3.0, 6.0, 0.0])
    d, v = read_measured_irregularities(p, units="mm")
    # mm -> m is an exact decimal factor 1e-3; distance stays in metres.
    np.testing.assert_allclose(v["gauge_deviation"], [4e-3, 8e-3, 0.0], rtol=1e-15)
    np.testing.assert_array_equal(d, [0.0, 1.0, 2.0])


def test_resampling_is_linear_interpolation_and_range_checked(tmp_path):
    d = np.array([0.0, 1.0, 3.0])
    values = {"vertical_level": np.array([0.0, 1.0, -1.0])}
    out = resample_measured(d, values, np.array([0.5, 2.0, 3.0]))
    # Linear interpolation by hand: 0.5 -> 0.5, 2.0 -> 0.0, 3.0 -> -1.0.
    np.testing.assert_allclose(out["vertical_level"], [0.5, 0.0, -1.0], atol=1e-15)
    assert not np.any(out["lateral_alignment"])
    with pytest.raises(InputError) as info:
        resample_measured(d, values, np.array([0.0, 3.5]), file="x.csv")
    assert info.value.field == "distance" and info.value.file == "x.csv"
    # Before s = 0 (trailing wheelsets at the start) the track is ideal: zero, no error.
    out = resample_measured(d, values, np.array([-2.0, 0.0, 1.0]))
    np.testing.assert_allclose(out["vertical_level"], [0.0, 0.0, 1.0], atol=1e-15)
    with pytest.raises(InputError):
        resample_measured(d + 1.0, values, np.array([0.0, 2.0]))


@pytest.mark.parametrize(
    ("text", "field", "words"),
    [
        ("", None, "empty"),
        ("# only a comment\n\n", None, "empty"),
        ("distance,lateral_alignment,vertical_level,cross_level\n0,0,0,0\n1,0,0,0\n",
         "gauge_deviation", "missing column"),
        (HEADER + ",twist\n0,0,0,0,0,0\n1,0,0,0,0,0\n", "twist", "unknown column"),
        (HEADER + "\n0,0,0,0,0\n2,0,0,0,0\n1,0,0,0,0\n", "distance", "increase"),
        (HEADER + "\n0,0,0,0,0\n1,0,nan,0,0\n", "vertical_level", "NaN"),
        (HEADER + "\n0,0,0,0,0\n1,0,abc,0,0\n", None, "numbers"),
    ],
)
def test_bad_files_raise_input_error_naming_file_and_column(tmp_path, text, field, words):
    p = _write(tmp_path, text)
    with pytest.raises(InputError) as info:
        read_measured_irregularities(p)
    assert info.value.file == str(p)
    assert info.value.field == field
    assert words in info.value.message


def test_missing_file_raises_input_error(tmp_path):
    with pytest.raises(InputError) as info:
        read_measured_irregularities(tmp_path / "nope.csv")
    assert "does not exist" in info.value.message


def test_switched_off_channel_may_be_absent(tmp_path):
    p = _write(tmp_path, "distance,vertical_level\n0,1\n10,1\n20,1\n")
    t = build_tables([tangent(20.0)], length=20.0, step=1.0, seed=0,
                     irregularities=MeasuredIrregularitySpec(p.name, channels=("vertical_level",)),
                     base_dir=tmp_path)
    np.testing.assert_array_equal(t.vertical_level, np.ones(21))
    assert not np.any(t.lateral_alignment)


def test_shipped_synthetic_example_reads_and_is_labelled_synthetic():
    path = SHIPPED / "example_measured_irregularity.csv"
    assert "SYNTHETIC" in path.read_text().splitlines()[0]
    d, v = read_measured_irregularities(path, units="mm")
    assert d[0] == 0.0 and d[-1] == pytest.approx(1500.0)
    # Generated from ERRI B176 low (3-150 m): vertical rms of a few millimetres.
    assert 1e-3 < np.std(v["vertical_level"]) < 5e-3
