"""The compiled engine.

* ``engine.assembly.assemble(vehicle, track=None, contact_table=None) -> AssembledModel``
  (the one place a validated vehicle becomes arrays; ``build_topology`` for the topology only).
* ``engine.simulate.run_simulation(model, speed, duration, solver=None, start_distance=None,
  initial_state=None, on_divergence="raise") -> SimulationOutput`` (raises
  ``SimulationDiverged`` by default, or returns ``status="failed"`` with a reason);
  ``run_batch(models, speed, duration, solver)`` (one compiled call, statuses returned);
  ``equilibrium(model, speed, distance)``; ``evaluate_rhs``; ``body_motion``.
* ``engine.stability.critical_speed(model, speed_range) -> CriticalSpeedResult`` and
  ``eigenvalues``/``state_matrix``.
* ``engine.kernels``: the numba right-hand side and the RK4 / DOPRI5 integrators.
* ``engine.model``: ``AssembledModel``, ``SimulationOutput`` (documented fields), track arrays.
"""
