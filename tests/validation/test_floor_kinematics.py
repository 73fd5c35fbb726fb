"""Car body floor accelerations in a transition follow rigid-body kinematics.

Analytic reference: a body following a clothoid (curvature rising linearly, dkappa/ds = 1/(R L))
at speed V has a yaw acceleration V^2 dkappa/ds, so two floor points a distance 2 l apart along
the body differ in lateral acceleration by 2 l V^2/(R L). Curve R 1200 m after a 150 m clothoid,
V = 44.444 m/s, l = 9.5 m (above the bogies): 0.2090 m/s^2. Tolerance 5 %: the car body also
yaws relative to the track on its secondary suspension while the transition loads it, a few per
cent of the frame's own yaw acceleration.
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.config.scenario import load_scenario
from bogie_cli.simulation import run_scenario
from tests.cli.conftest import SCENARIOS


def test_front_minus_rear_lateral_acceleration_in_a_transition():
    loaded = load_scenario(SCENARIOS / "curve_r1200.yaml",
                           {"track.irregularities": {"type": "none"}, "distance": 400.0})
    outcome = run_scenario(loaded)
    acc = outcome.output.carbody_acceleration[:, :, 1]
    names = outcome.output.carbody_points
    front, rear = names.index("carbody_floor_front"), names.index("carbody_floor_rear")
    distance = outcome.output.distance
    # scenarios/tracks/curve_r1200.yaml: tangent 200 m, then a 150 m clothoid to R = 1200 m.
    # Both bogies inside the clothoid: vehicle reference 200 + 9.5 .. 350 - 9.5 m, with a 15 m
    # margin for the entry transient of the secondary suspension.
    inside = (distance > 225.0) & (distance < 325.0)
    speed = loaded.config.speed
    expected = 2 * 9.5 * speed**2 / (1200.0 * 150.0)
    measured = float(np.mean(acc[inside, front] - acc[inside, rear]))
    assert measured == pytest.approx(expected, rel=0.05)
