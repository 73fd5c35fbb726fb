"""Klingel's kinematic wavelength from time simulations (REFERENCES 2.1, [D]).

Worked values (b = 0.75 m, r0 = 0.46 m): wheelset L = 2 pi sqrt(b r0/lambda), rigid bogie with
a = 1.28 m: L sqrt(1 + a^2/b^2).
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.benchmarks import free_wheelset, klingel_wavelength, rigid_bogie
from bogie_cli.config.solver import SolverConfig
from bogie_cli.engine.assembly import assemble
from bogie_cli.engine.simulate import run_simulation


def _wavelength(distance: np.ndarray, y: np.ndarray) -> float:
    """Mean distance between upward zero crossings (linear interpolation)."""
    idx = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    s = distance[idx] - y[idx] * (distance[idx + 1] - distance[idx]) / (y[idx + 1] - y[idx])
    assert len(s) >= 3, "need at least two full periods"
    return float(np.mean(np.diff(s)))


def _run(topology, wavelength: float, speed: float = 5.0) -> float:
    model = assemble(topology)
    x0 = np.zeros(model.nstate)
    x0[0] = 1e-3
    duration = 3.2 * wavelength / speed
    out = run_simulation(model, speed, duration, SolverConfig(time_step=5e-4, output_rate=400.0),
                         start_distance=0.0, initial_state=x0)
    return _wavelength(out.distance, out.displacement[:, 0])


@pytest.mark.parametrize("lam, reference", [(0.05, 16.5046), (0.10, 11.6705), (0.20, 8.2523),
                                            (0.30, 6.7380)])
def test_free_wheelset_wavelength(lam, reference):
    assert klingel_wavelength(0.75, 0.46, lam) == pytest.approx(reference, rel=1e-5)
    measured = _run(free_wheelset(conicity=lam), reference)
    # 1 % (issue): at 5 m/s the wheelset inertia forces are < 1 % of the creep forces, so the
    # dynamic wavelength is within a fraction of a percent of the kinematic one.
    assert measured == pytest.approx(reference, rel=0.01)


@pytest.mark.parametrize("lam, reference", [(0.10, 23.0849), (0.20, 16.3235)])
def test_rigid_bogie_wavelength(lam, reference):
    assert klingel_wavelength(0.75, 0.46, lam, half_wheelbase=1.28) == pytest.approx(
        reference, rel=1e-5)
    measured = _run(rigid_bogie(conicity=lam), reference)
    # 1 % (issue), same argument as for the wheelset.
    assert measured == pytest.approx(reference, rel=0.01)
