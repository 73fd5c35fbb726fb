"""Steady curving: free-wheelset equilibrium shift (REFERENCES 2.1, [D]) and the lateral force
balance of model A in a canted curve (Newton's second law in the track plane)."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.benchmarks import curve_equilibrium_shift, free_wheelset
from bogie_cli.config.vehicle import VehicleConfig
from bogie_cli.engine.assembly import assemble
from bogie_cli.engine.simulate import equilibrium, run_simulation
from bogie_cli.track.tables import TrackTables
from bogie_cli.units import GRAVITY


def _track(radius: float, cant: float, tangent: float, transition: float, curve: float,
           step: float = 0.5, start: float = -30.0) -> TrackTables:
    s = np.arange(start, tangent + transition + curve + 30.0 + step, step)
    ramp = np.clip((s - tangent) / transition, 0.0, 1.0)
    cant_angle = -np.arcsin(cant / 1.5) * ramp  # left curve, normal cant: negative roll
    z = np.zeros_like(s)
    return TrackTables(start=start, step=step, curvature=ramp / radius, cant_angle=cant_angle,
                       lateral_alignment=z, vertical_level=z, cross_level=z, gauge_deviation=z,
                       nominal_gauge=1.435, rail_centre_distance=1.5)


@pytest.mark.parametrize("lam, reference_mm", [(0.05, 5.7500), (0.10, 2.8750), (0.20, 1.4375),
                                               (0.30, 0.9583)])
def test_free_wheelset_equilibrium_shift_in_curve(lam, reference_mm):
    assert curve_equilibrium_shift(0.75, 0.46, lam, 1200.0) * 1e3 == pytest.approx(
        reference_mm, rel=1e-4)
    track = _track(1200.0, 0.0, tangent=10.0, transition=10.0, curve=200.0)
    model = assemble(free_wheelset(conicity=lam, gravitational_stiffness=True), track)
    q = equilibrium(model, speed=20.0, distance=150.0)
    # Left curve: the wheelset shifts outwards (to the right, y < 0). The pure-rolling shift is
    # exact for the linear conical model without spin; 0.2 % allows the root finder's tolerance.
    assert -q[0] * 1e3 == pytest.approx(reference_mm, rel=2e-3)


def test_model_a_lateral_force_balance_in_canted_curve():
    radius, cant, speed = 1200.0, 0.10, 40.0
    track = _track(radius, cant, tangent=30.0, transition=60.0, curve=420.0)
    model = assemble(VehicleConfig.model_validate({"model": "model_a"}), track)
    duration = 500.0 / speed
    out = run_simulation(model, speed, duration, start_distance=0.0)
    steady = out.distance > 400.0  # whole vehicle > 280 m into the full curve
    assert steady.sum() > 100
    total_y = out.lateral_force[steady].sum(axis=(1, 2)).mean()
    phi = np.arcsin(cant / 1.5)
    mass = out.total_mass
    assert mass == pytest.approx(32000 + 2 * 2615 + 4 * 1813)
    exact = mass * (speed**2 / radius * np.cos(phi) - GRAVITY * np.sin(phi))
    textbook = mass * (speed**2 / radius - GRAVITY * cant / 1.5)
    # In steady curving the rails carry the whole track-plane pseudo-force of the vehicle; the
    # residual comes from the slow decay of the transition transient (0.2 %). The 1 % tolerance
    # of the issue is applied to the textbook form, which drops cos(phi) = 0.9978.
    assert total_y == pytest.approx(exact, rel=3e-3)
    assert total_y == pytest.approx(textbook, rel=0.01)
    # Vertical forces: the sum is the weight plus the track-normal pseudo-force.
    total_q = out.vertical_force[steady].sum(axis=(1, 2)).mean()
    normal = mass * (GRAVITY * np.cos(phi) + speed**2 / radius * np.sin(phi))
    assert total_q == pytest.approx(normal, rel=3e-3)
