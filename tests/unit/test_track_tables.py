"""TrackTables helpers: grid, sampling by linear interpolation, radius."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.track.alignment import curve, tangent, transition
from bogie_cli.track.build import PsdIrregularitySpec, build_tables, fade_in_factor
from bogie_cli.track.tables import TABLE_FIELDS, TrackTables


def _tables():
    return build_tables([tangent(100.0), transition(50.0), curve(600.0, 200.0, 0.1, "right"),
                         transition(50.0)], length=450.0, step=0.5, seed=4, start=-20.0,
                        irregularities=PsdIrregularitySpec("erri_b176", "high"))


def test_grid_properties():
    t = _tables()
    assert t.start == -20.0 and t.step == 0.5
    assert t.size == 901 and t.length == pytest.approx(450.0) and t.end == pytest.approx(430.0)
    np.testing.assert_allclose(t.distance, -20.0 + 0.5 * np.arange(901), rtol=0, atol=1e-12)
    assert t.nominal_gauge == 1.435 and t.rail_centre_distance == 1.5


def test_sample_reproduces_nodes_and_interpolates_linearly():
    t = _tables()
    s = t.distance
    at_nodes = t.sample(s)
    for name in TABLE_FIELDS:
        np.testing.assert_allclose(at_nodes[name], getattr(t, name), rtol=0, atol=1e-15)
    mid = t.sample(0.5 * (s[:-1] + s[1:]))
    for name in TABLE_FIELDS:
        a = getattr(t, name)
        np.testing.assert_allclose(mid[name], 0.5 * (a[:-1] + a[1:]), rtol=0, atol=1e-15)


def test_radius_at_is_signed_and_infinite_on_tangent():
    t = _tables()
    r = t.radius_at(np.array([50.0, 250.0]))
    assert r[0] == np.inf
    assert r[1] == pytest.approx(-600.0, rel=1e-12)  # right-hand curve: negative radius


def test_shape_mismatch_is_rejected():
    z = np.zeros(5)
    with pytest.raises(ValueError):
        TrackTables(0.0, 1.0, z, z, z, z, z, np.zeros(4), 1.435, 1.5)


def test_fade_in_is_a_raised_cosine():
    s = np.array([-1.0, 0.0, 25.0, 50.0, 80.0])
    # (1 - cos(pi s / L)) / 2 at s = L/2 is 0.5 exactly; 0 before 0 and 1 after L.
    np.testing.assert_allclose(fade_in_factor(s, 50.0), [0.0, 0.0, 0.5, 1.0, 1.0], atol=1e-15)


def test_rail_irregularities_recombine_to_the_centre_channels():
    t = _tables()
    lateral, vertical = t.rail_irregularities()
    # Definitions of CONVENTIONS: cross level = left minus right rail height, gauge deviation =
    # (left - right) lateral rail position for y to the left; mean = alignment / level.
    np.testing.assert_allclose(vertical[:, 0] - vertical[:, 1], t.cross_level, atol=1e-18)
    np.testing.assert_allclose(lateral[:, 0] - lateral[:, 1], t.gauge_deviation, atol=1e-18)
    np.testing.assert_allclose(lateral.mean(axis=1), t.lateral_alignment, atol=1e-18)
    np.testing.assert_allclose(vertical.mean(axis=1), t.vertical_level, atol=1e-18)

