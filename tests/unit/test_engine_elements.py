"""Force elements beyond linear springs: bump-stop force table and serial spring-damper."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.engine.assembly import assemble
from bogie_cli.engine.simulate import evaluate_rhs, run_simulation
from bogie_cli.vehicle.topology import Topology

# Manchester vehicle 1 lateral bump stop (REFERENCES 1.1): displacement [mm] -> force [N].
BUMP_MM = np.array([25, 30, 35, 40, 45, 50, 55, 60, 65], dtype=float)
BUMP_N = np.array([0, 600, 1760, 3730, 6870, 11580, 17170, 29200, 230000], dtype=float)


def _block(mass: float = 1000.0) -> Topology:
    topo = Topology(name="block")
    topo.add_body("block", mass, (1.0, 1.0, 1.0), 0.0, 1.0, dofs=("y",))
    return topo


@pytest.mark.parametrize("y_mm, force", [(20.0, 0.0), (30.0, 600.0), (42.5, 5300.0),
                                         (-57.5, -23185.0)])
def test_bump_stop_table_force(y_mm, force):
    topo = _block()
    topo.force_table("bump_stop", 0, (0.0, 0.0, 0.0), -1, (0.0, 0.0, 0.0), "y",
                     BUMP_MM * 1e-3, BUMP_N)
    model = assemble(topo)
    x = np.zeros(model.nstate)
    x[0] = y_mm * 1e-3
    dx, _ = evaluate_rhs(model, 10.0, x, 100.0)
    # Piecewise-linear interpolation of the table, symmetric, restoring: m a = -F(y).
    assert dx[1] * 1000.0 == pytest.approx(-force, rel=1e-9, abs=1e-9)


def test_serial_spring_damper_relaxes_with_time_constant_c_over_k():
    k, c, m = 2.0e5, 1.0e4, 1.0e6  # heavy block: it barely moves while the element relaxes
    topo = _block(m)
    topo.serial_spring_damper("bushing", 0, (0.0, 0.0, 0.0), -1, (0.0, 0.0, 0.0), "y", k, c)
    model = assemble(topo)
    assert model.nstate == 3  # y, y rate, damper stroke
    x0 = np.array([1e-3, 0.0, 0.0])
    out = run_simulation(model, 10.0, 0.2, start_distance=0.0, initial_state=x0)
    # Maxwell element: spring force k (d - w) relaxes as exp(-t k/c) (tau = 0.05 s) while the
    # block hardly moves; exact reference: the matrix exponential of the linear system
    # y' = v, v' = -k (y - w)/m, w' = k (y - w)/c.
    from scipy.linalg import expm

    a = np.array([[0.0, 1.0, 0.0], [-k / m, 0.0, k / m], [k / c, 0.0, -k / c]])
    exact = np.array([expm(a * t) @ x0 for t in out.time])
    force = k * (out.displacement[:, 0] - out.internal_states[:, 0])
    np.testing.assert_allclose(force, k * (exact[:, 0] - exact[:, 2]), rtol=1e-6, atol=1e-6)
    assert force[-1] / force[0] == pytest.approx(np.exp(-0.2 * k / c), rel=0.03)
