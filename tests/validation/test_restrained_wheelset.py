"""Elastically restrained wheelset: linear critical speed (REFERENCES 2.2, [D]).

Source: REFERENCES.md section 2.2 (closed form from Routh-Hurwitz, checked there by
eigenvalues): m = 1813 kg, I = 1120 kg m^2, b = 0.75 m, r0 = 0.46 m, f11 = f22 = 10 MN.
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.benchmarks import (
    restrained_wheelset,
    restrained_wheelset_critical_speed,
    restrained_wheelset_hunting_frequency,
)
from bogie_cli.config.solver import SolverConfig
from bogie_cli.engine.assembly import assemble
from bogie_cli.engine.simulate import run_simulation
from bogie_cli.engine.stability import critical_speed

COMMON = dict(mass=1813.0, yaw_inertia=1120.0, half_contact_distance=0.75,
              rolling_radius=0.46, f11=10e6, f22=10e6)
# (k_y [N/m], k_psi [N m/rad], lambda, V_c [m/s], f [Hz]) from the REFERENCES 2.2 table.
TABLE = [
    (1e6, 1e6, 0.20, 35.499, 4.3007),
    (5e6, 5e6, 0.20, 79.813, 9.6167),
    (1e6, 1e6, 0.05, 71.046, 4.3007),
]


@pytest.mark.parametrize("ky, kpsi, lam, vc_ref, f_ref", TABLE)
def test_closed_form_reproduces_published_table(ky, kpsi, lam, vc_ref, f_ref):
    vc = restrained_wheelset_critical_speed(**COMMON, lateral_stiffness=ky, yaw_stiffness=kpsi,
                                            conicity=lam)
    f = restrained_wheelset_hunting_frequency(**COMMON, lateral_stiffness=ky,
                                              yaw_stiffness=kpsi, conicity=lam)
    # The table is printed to 5 significant figures: agreement to 5e-5 relative.
    assert vc == pytest.approx(vc_ref, rel=5e-5)
    assert f == pytest.approx(f_ref, rel=5e-5)


@pytest.mark.parametrize("ky, kpsi, lam, vc_ref, f_ref", TABLE)
def test_engine_critical_speed_matches_closed_form(ky, kpsi, lam, vc_ref, f_ref):
    model = assemble(restrained_wheelset(**COMMON, lateral_stiffness=ky, yaw_stiffness=kpsi,
                                         conicity=lam))
    result = critical_speed(model, speed_range=(5.0, 150.0), n_scan=12)
    # Issue tolerance 0.5 %: the engine's eigenvalues come from a finite-difference Jacobian
    # of the full right-hand side (exactly linear here), so the match is far tighter.
    assert result.critical_speed == pytest.approx(vc_ref, rel=5e-3)
    assert result.hunting_frequency == pytest.approx(f_ref, rel=5e-3)


def test_manchester_primary_stiffness_has_no_hopf_point():
    # REFERENCES 2.2: with k_y = 2 x 3884 kN/m and k_psi = 2 x 1.0^2 x 31391 kN m/rad the
    # denominator is negative, the wheelset is stable at all speeds.
    kw = dict(COMMON, lateral_stiffness=2 * 3884e3, yaw_stiffness=2 * 31391e3, conicity=0.2)
    assert np.isinf(restrained_wheelset_critical_speed(**kw))
    result = critical_speed(assemble(restrained_wheelset(**kw)), speed_range=(5.0, 150.0),
                            n_scan=10)
    assert result.stable_in_range


def _amplitude_ratio(speed: float) -> float:
    model = assemble(restrained_wheelset(**COMMON, lateral_stiffness=1e6, yaw_stiffness=1e6,
                                         conicity=0.2))
    x0 = np.zeros(model.nstate)
    x0[0] = 1e-3
    out = run_simulation(model, speed, 12.0, SolverConfig(time_step=5e-4, output_rate=200.0),
                         start_distance=0.0, initial_state=x0)
    y = out.dof("wheelset_0/lateral_displacement")
    n = len(y)
    early = np.abs(y[n // 6: n // 3]).max()
    late = np.abs(y[-n // 6:]).max()
    return late / early


def test_time_simulation_decays_below_and_grows_above_critical_speed():
    vc = 35.499  # REFERENCES 2.2, first row
    # Growth rate about +-0.1 1/s at +-2 % (REFERENCES: +-0.048 at +-1 %); over ~8 s between
    # the two windows the envelope changes by a factor of about 2, far from 1.
    assert _amplitude_ratio(0.98 * vc) < 0.8
    assert _amplitude_ratio(1.02 * vc) > 1.25
