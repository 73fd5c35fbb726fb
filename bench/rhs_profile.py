"""Where a step of the compiled engine goes: shares of one right-hand-side evaluation and of
the RK4 step, for model A (default scenario, 0.5 ms as in bench/kernel_reference.py), model B
(tangent_180_model_b) and model C (tangent_250_model_c) at their automatic steps (issue 10
item 3, issue 9 performance).

Method: a copy of the right-hand side's glue (``_profiled_rhs`` below) calls the engine's own
compiled pieces (``kernels._stations``, ``_element_forces``, ``_wheel_rail_contact``) with a
run-time mask that switches each part on or off, so one compilation serves all variants; a
part's cost is (only that part on) - (all parts off), over 20000 evaluations at a state taken
from a 4 s run (realistic creepages and contact positions), best of 3 by CPU time. Parts:
kinematics (body coordinates from the DOFs, ``tmap``/``pmap``), track stations
(interpolation of the track rows), body pseudo-forces (curving, cant), elements, wheel-rail
contact, generalised forces and inverse mass. The parts alone add up to more than the whole
(out-of-order execution overlaps them), so shares are printed of the parts' sum. Also timed:
the accelerometers (once per step) and ``kernels.integrate`` itself per step; "bookkeeping" is
the step minus four right-hand sides (full copy minus its empty call) and the accelerometers
(stage updates, anti-alias accumulation, wheel-lift check); it is an upper bound, as the
integrator's inlined right-hand side costs more than the copy's in isolation.

The glue copy recomputes exactly what ``kernels.rhs`` does around the pieces (checked: same
derivative, bitwise, with every part on), so it runs against this checkout or an older one
(``PYTHONPATH=/other/checkout``). Shares are of the copy's full evaluation, which passes the
model as a tuple to a function of its own (the integrator inlines ``rhs``): the "empty" line is
that call's overhead, not paid in ``integrate``. Never asserts.

Run: NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/rhs_profile.py [A] [B] [C]
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

REPO = Path(__file__).resolve().parents[1]
if not os.environ.get("PYTHONPATH"):
    sys.path.insert(0, str(REPO))

from bogie_cli.config.scenario import load_scenario  # noqa: E402
from bogie_cli.engine import kernels as K  # noqa: E402
from bogie_cli.engine.simulate import (  # noqa: E402
    _decimation,
    _lateral_limit,
    _solver_values,
    default_start_distance,
    track_following_state,
)
from bogie_cli.simulation import build_model, shortest_wavelength  # noqa: E402
from bogie_cli.units import GRAVITY  # noqa: E402
from bogie_cli.vehicle.codes import (  # noqa: E402
    N_CONTACT_OUT,
    N_TRACK_ROWS,
    TR_COSCANT,
    TR_DDCANT,
    TR_DERIV_SHIFT,
    TR_DKAPPA,
    TR_KAPPA,
    TR_SINCANT,
)

CASES = {"A": ("default", 5e-4), "B": ("tangent_180_model_b", None),
         "C": ("tangent_250_model_c", None)}
PARTS = (("kinematics", 1), ("track stations", 2), ("body pseudo-forces", 4),
         ("elements", 8), ("wheel-rail contact", 16), ("generalised forces, M^-1", 32))
ALL = 63
N_EVAL = 20000


@njit(cache=False)
def _profiled_rhs(t, x, speed, m, dx, cout, eout, record, work, mask):
    ndof = m.ndof
    nb = m.bod.shape[0]
    nst = m.stoff.shape[0]
    tmap = m.tmap
    full = work[0: 6 * nb]
    fullv = work[6 * nb: 12 * nb]
    force = work[12 * nb: 18 * nb]
    o1 = 18 * nb
    mc = work[o1 + 24: o1 + 36]
    gen = work[o1 + 36: o1 + 36 + ndof]
    o2 = o1 + 36 + ndof
    stv = work[o2: o2 + nst * N_TRACK_ROWS].reshape((nst, N_TRACK_ROWS))
    stage = work[o2 + nst * N_TRACK_ROWS:]
    bst = m.bst
    bod = m.bod
    for k in range(6 * nb):
        force[k] = 0.0
    if mask & 1:
        for k in range(full.shape[0]):
            full[k] = 0.0
            fullv[k] = 0.0
    if mask & 2:
        K._stations(t, speed, m.stoff, m.trk, m.start, m.step, m.trows, stv)
    if mask & 1:
        for r in range(tmap.shape[0]):
            fi = int(tmap[r, 0])
            j = int(tmap[r, 1])
            full[fi] += tmap[r, 2] * x[j]
            fullv[fi] += tmap[r, 2] * x[ndof + j]
        pmap = m.pmap
        for r in range(pmap.shape[0]):
            fi = int(pmap[r, 0])
            row = int(pmap[r, 1])
            k = bst[fi // 6]
            full[fi] += pmap[r, 2] * stv[k, row]
            fullv[fi] += pmap[r, 2] * speed * stv[k, row + TR_DERIV_SHIFT]
    v2 = speed * speed
    if mask & 4:
        for b in range(nb):
            k = bst[b]
            kap = stv[k, TR_KAPPA]
            cc = stv[k, TR_COSCANT]
            sc = stv[k, TR_SINCANT]
            mass = bod[b, 0]
            o = 6 * b
            force[o + 1] += mass * (-v2 * kap * cc - GRAVITY * sc)
            force[o + 2] += mass * (v2 * kap * sc - GRAVITY * (cc - 1.0))
            force[o + 3] -= bod[b, 1] * v2 * stv[k, TR_DDCANT]
            force[o + 5] -= bod[b, 3] * v2 * stv[k, TR_DKAPPA]
    for k in range(x.shape[0] - 2 * ndof):
        dx[2 * ndof + k] = 0.0
    if mask & 8:
        K._element_forces(m.eli, m.elf, m.ftab, m.ftab_n, ndof, m.eidx, m.ecoef, m.etps,
                          m.etpr, m.etpc, m.etvs, m.etvr, m.etvc, x, speed, full, fullv, stv,
                          force, dx, eout, record, m.ctl_i, m.ctl_f, stage)
    ymax = 0.0
    if mask & 16:
        for c in range(m.coi.shape[0]):
            ymax = max(ymax, K._wheel_rail_contact(m.coi, m.cof, bod, bst, m.ctab, m.ctg,
                                                   m.ktab, c, speed, full, fullv, stv, force,
                                                   mc, cout, record))
    if mask & 32:
        for j in range(ndof):
            gen[j] = 0.0
        for r in range(tmap.shape[0]):
            gen[int(tmap[r, 1])] += tmap[r, 3] * force[int(tmap[r, 0])]
        minv = m.minv
        for j in range(ndof):
            dx[j] = x[ndof + j]
            a = 0.0
            for k in range(int(minv[ndof + 1, j]), int(minv[ndof + 1, j + 1])):
                a += minv[ndof + 2, k] * gen[int(minv[ndof + 3, k])]
            dx[ndof + j] = a
    return ymax


@njit(cache=False)
def _repeat_rhs(n, t, h, x, speed, m, dx, cout, eout, record, work, mask):
    s = 0.0
    for i in range(n):
        # the time moves over 64 substeps so the track stations are not constant-folded
        s += _profiled_rhs(t + (i % 64) * h, x, speed, m, dx, cout, eout, record, work, mask)
    return s


@njit(cache=False)
def _repeat_accelerometers(n, t, x, dx, speed, m, out, fa, fu):
    for _ in range(n):
        K._accelerometers(t, x, dx, speed, m, out, fa, fu)


def _best_cpu(fn, *args, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        fn(*args)
        best = min(best, time.process_time() - start)
    return best


def profile(label: str) -> None:
    path, fixed_step = CASES[label]
    loaded = load_scenario(REPO / "scenarios" / f"{path}.yaml", overrides={"distance": 2000.0})
    config = loaded.config
    model, _ = build_model(loaded)
    speed = float(config.speed)
    h = fixed_step or _solver_values(config.solver, model, speed,
                                     shortest_wavelength(config.track))[0]
    km = model.kernel_model()
    s0 = default_start_distance(model)
    t0 = s0 / speed
    x0 = track_following_state(model, s0, speed)
    decim = _decimation(h, float(config.solver.output_rate))
    limit = _lateral_limit(model, 0.05)
    progress = np.zeros(2)
    nsteps = int(round(8.0 / h))
    K.integrate(x0, t0, h, 10, decim, speed, km, limit, 20.0, progress)  # cache load
    step = _best_cpu(K.integrate, x0, t0, h, nsteps, decim, speed, km, limit, 20.0,
                     progress) / nsteps
    times, states, *_ = K.integrate(x0, t0, h, int(round(4.0 / h)), decim, speed, km, limit,
                                    20.0, progress)
    x = states[-1].copy()
    t = float(times[-1])
    dx = np.zeros_like(x)
    cout = np.zeros((km.coi.shape[0], 2, N_CONTACT_OUT))
    eout = np.zeros((km.eli.shape[0], 2))
    work = K._work(km)
    reference = np.zeros_like(x)
    K.rhs_call(t, x, speed, km, reference, cout, eout, True, work)
    _profiled_rhs(t, x, speed, km, dx, cout, eout, True, work, ALL)
    same = np.array_equal(dx, reference)
    cost = {}
    for mask in (ALL, 0) + tuple(bit for _, bit in PARTS):
        _repeat_rhs(2, t, h, x, speed, km, dx, cout, eout, True, work, mask)
        cost[mask] = _best_cpu(_repeat_rhs, N_EVAL, t, h, x, speed, km, dx, cout, eout, True,
                               work, mask) / N_EVAL
    acc = np.zeros((km.acc.shape[0], 3))
    fa = np.zeros(6 * km.bod.shape[0])
    fu = np.zeros(6 * km.bod.shape[0])
    _repeat_accelerometers(2, t, x, dx, speed, km, acc, fa, fu)
    t_acc = _best_cpu(_repeat_accelerometers, N_EVAL, t, x, dx, speed, km, acc, fa, fu) / N_EVAL
    full = cost[ALL]
    print(f"model {label} ({path}, {km.ndof} DOF, {km.bod.shape[0]} bodies, "
          f"{km.eli.shape[0]} elements, {km.coi.shape[0]} contacts, {km.stoff.shape[0]} "
          f"stations, step {h * 1e3:.3g} ms): one right-hand side {full * 1e6:.3f} us CPU "
          f"(copy == kernels.rhs bitwise: {same})")
    print(f"  {'empty (call of the copy, views)':34s} {cost[0] * 1e6:7.3f} us "
          f"{cost[0] / full * 100:5.1f} %")
    total = sum(cost[bit] - cost[0] for _, bit in PARTS)
    for name, bit in PARTS:
        part = cost[bit] - cost[0]
        print(f"  {name:34s} {part * 1e6:7.3f} us alone, {part / total * 100:5.1f} % of the "
              "parts' sum")
    rest = step - 4.0 * (full - cost[0]) - t_acc
    print(f"  RK4 step (kernels.integrate) {step * 1e6:.2f} us = 4 right-hand sides "
          f"{4.0 * (full - cost[0]) * 1e6:.2f} + accelerometers {t_acc * 1e6:.2f} "
          f"({t_acc / step * 100:.1f} %) + bookkeeping {rest * 1e6:.2f} us "
          f"({rest / step * 100:.1f} %)", flush=True)


def main() -> None:
    import bogie_cli

    labels = [a for a in sys.argv[1:] if a in CASES] or list(CASES)
    print(f"package {Path(bogie_cli.__file__).parent}; load average "
          f"{' '.join(f'{v:.1f}' for v in os.getloadavg())} on {os.cpu_count()} cores "
          "(CPU times, best of 3)")
    for label in labels:
        profile(label)


if __name__ == "__main__":
    main()
