"""Single wheelset on real S1002/UIC60 profiles (contact table in the time loop).

Reference: EN 15302's equivalent conicity is defined so that Klingel's kinematic wavelength
L = 2 pi sqrt(b r0 / tan(gamma_e)) holds for the wheelset's nonlinear rolling-radius difference
at a given oscillation amplitude (REFERENCES "EN 15302 equivalent conicity cases", 2.1). A free
wheelset rolling slowly on the Manchester profiles (contact table from ``contact.geometry``)
must therefore oscillate with the wavelength that formula gives for the conicity of its own
amplitude. Tolerance 3 %: the kinematic theory neglects inertia (small at 5 m/s; the constant
b = 0.75 m also ignores the few-mm movement of the contact points across the tread), and the
amplitude drifts slightly over the measured cycles.
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.benchmarks import klingel_wavelength
from bogie_cli.config.scenario import load_scenario
from bogie_cli.contact.conicity import equivalent_conicity
from bogie_cli.engine.simulate import run_simulation
from bogie_cli.simulation import build_model, contact_table_for
from tests.cli.conftest import SCENARIOS

FREE_ON_PROFILES = {
    "vehicle": "vehicles/single_wheelset_s1002.yaml",
    "track": "tracks/tangent_perfect.yaml",
    "vehicle.support": "free",
    "vehicle.contact.creep_law": "linear",
    "vehicle.contact.gravitational_stiffness": False,
    "vehicle.contact.spin_creep": False,
    "vehicle.contact.creep_coefficient_longitudinal": 1.0e7,
    "vehicle.contact.creep_coefficient_lateral": 1.0e7,
    "speed": 5.0,
    "distance": 120.0,
}


def _zero_crossings(distance, signal):
    s = np.sign(signal)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    return distance[idx] - signal[idx] * (distance[idx + 1] - distance[idx]) / (
        signal[idx + 1] - signal[idx])


@pytest.mark.parametrize("amplitude", [2.0e-3, 3.0e-3])
def test_free_wheelset_on_s1002_has_the_en15302_wavelength(amplitude):
    loaded = load_scenario(SCENARIOS / "paper_b_wheelset.yaml", FREE_ON_PROFILES)
    table = contact_table_for(loaded)
    model, _ = build_model(loaded)
    x0 = np.zeros(model.nstate)
    x0[0] = amplitude
    out = run_simulation(model, loaded.config.speed, loaded.config.run_duration,
                         loaded.config.solver, start_distance=0.0, initial_state=x0)
    y = out.dof("wheelset_0/lateral_displacement")
    peak = np.max(np.abs(y[: len(y) // 2]))
    crossings = _zero_crossings(out.distance, y)
    assert len(crossings) >= 6
    wavelength = 2.0 * np.mean(np.diff(crossings[:6]))
    conicity = float(equivalent_conicity(table.lateral_displacement,
                                         table.rolling_radius_difference, [peak])[0])
    expected = klingel_wavelength(0.75, table.nominal_rolling_radius, conicity)
    assert wavelength == pytest.approx(expected, rel=0.03)


def test_contact_table_shows_the_manchester_flange_jump():
    # Manchester contact benchmark: the contact jumps to the flange between y = 6.0 and
    # 6.5 mm; the table the engine uses must carry that jump (largest contact-angle step).
    loaded = load_scenario(SCENARIOS / "paper_b_wheelset.yaml")
    table = contact_table_for(loaded)
    y = table.lateral_displacement
    angle = table.contact_angle[:, 0]
    positive = y > 0
    step = np.abs(np.diff(angle[positive]))
    where = y[positive][np.argmax(step)]
    assert 6.0e-3 <= where <= 6.5e-3
