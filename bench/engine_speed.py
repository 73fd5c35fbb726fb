"""Engine speed: model A, 2 km of tangent track with ERRI B176 low-level irregularities, 200 km/h.

Prints the real-time factor of the compiled engine (fixed-step RK4), the speed-up against
``scipy.integrate.solve_ivp`` (RK45) on the same right-hand side written in numpy (checked
equal to the kernel's at a random state), the first-call (compile/cache load) time and the peak
memory of the process. Never asserts.

Run: NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/engine_speed.py
"""

from __future__ import annotations

import math
import resource
import time

import numpy as np

T_START = time.perf_counter()
from bogie_cli.config.solver import SolverConfig  # noqa: E402
from bogie_cli.config.vehicle import VehicleConfig  # noqa: E402
from bogie_cli.engine.assembly import assemble  # noqa: E402
from bogie_cli.engine.simulate import evaluate_rhs, run_simulation  # noqa: E402
from bogie_cli.track.alignment import tangent  # noqa: E402
from bogie_cli.track.build import PsdIrregularitySpec, build_tables  # noqa: E402
from bogie_cli.units import GRAVITY  # noqa: E402
from bogie_cli.vehicle import codes as C  # noqa: E402

SPEED = 200.0 / 3.6  # [m/s]
DISTANCE = 2000.0  # [m]


def numpy_rhs_factory(model):
    """The kernel's equations for model A (rigid conical contact) in vectorised numpy."""
    a = model.arrays
    bod, tmap, pmap, minv = a["bod"], a["tmap"], a["pmap"], a["minv"]
    eli, elf, coi, cof, stoff, bst = a["eli"], a["elf"], a["coi"], a["cof"], a["stoff"], a["bst"]
    eidx, ecoef = a["eidx"][:, :6], a["ecoef"]
    etps, etpr, etpc, etvs, etvr, etvc = (a[k] for k in ("etps", "etpr", "etpc", "etvs",
                                                          "etvr", "etvc"))
    assert np.all(coi[:, 1] == C.CM_RIGID) and np.all(eli[:, 0] <= C.E_ROTATIONAL)
    trk, start, step = model.trk, model.track_start, model.track_step
    n = trk.shape[1]
    ndof = model.ndof
    nb = bod.shape[0]
    fi_t, j_t = tmap[:, 0].astype(int), tmap[:, 1].astype(int)
    fi_p, row_p = pmap[:, 0].astype(int), pmap[:, 1].astype(int)
    bcont = coi[:, 0]
    p = cof.T

    def stations(t):
        u = np.clip((SPEED * t + stoff - start) / step, 0.0, n - 1 - 1e-12)
        i = u.astype(int)
        w = u - i
        return (trk[:, i] * (1 - w) + trk[:, i + 1] * w).T  # (nst, rows)

    def rhs(t, x):
        stv = stations(t)
        q, qd = x[:ndof], x[ndof:2 * ndof]
        full = np.bincount(fi_t, tmap[:, 2] * q[j_t], 6 * nb)
        fullv = np.bincount(fi_t, tmap[:, 2] * qd[j_t], 6 * nb)
        kb = bst[fi_p // 6]
        full += np.bincount(fi_p, pmap[:, 2] * stv[kb, row_p], 6 * nb)
        fullv += np.bincount(fi_p, pmap[:, 2] * SPEED * stv[kb, row_p + C.TR_DERIV_SHIFT],
                             6 * nb)
        force = np.zeros(6 * nb)
        sb = stv[bst]
        kap, cant = sb[:, C.TR_KAPPA], sb[:, C.TR_CANT]
        v2 = SPEED**2
        force[1::6] += bod[:, 0] * (-v2 * kap * np.cos(cant) - GRAVITY * np.sin(cant))
        force[2::6] += bod[:, 0] * (v2 * kap * np.sin(cant) - GRAVITY * (np.cos(cant) - 1))
        force[3::6] -= bod[:, 1] * v2 * sb[:, C.TR_DDCANT]
        force[5::6] -= bod[:, 3] * v2 * sb[:, C.TR_DKAPPA]
        d = (ecoef * full[eidx]).sum(1) + (etpc * stv[etps, etpr]).sum(1)
        dd = (ecoef * fullv[eidx]).sum(1) + SPEED * (etvc * stv[etvs, etvr]).sum(1)
        f = elf[:, 6] * d + elf[:, 7] * dd
        np.add.at(force, eidx.ravel(), (-f[:, None] * ecoef).ravel())
        # Rigid conical contacts (wheelset at the body reference: px = 0 for model A).
        kc = stv[coi[:, 4]]
        o = 6 * bcont
        r0, lam, bb = p[C.C_R0], p[C.C_LAM], p[C.C_B]
        al, cl, gd = kc[:, C.TR_AL], kc[:, C.TR_CL], kc[:, C.TR_GD]
        kap = kc[:, C.TR_KAPPA]
        yl = full[o + 1] - al - 0.5 * gd
        yr = full[o + 1] - al + 0.5 * gd
        phrel = full[o + 3] - cl / (2 * p[C.C_BRAIL])
        grav = (coi[:, 3] & C.FLAG_GRAVITY) != 0
        spin = (coi[:, 3] & C.FLAG_SPIN) != 0
        cone = np.arctan(lam)
        dl = cone + np.where(grav, phrel, 0.0)
        dr = cone - np.where(grav, phrel, 0.0)
        rl, rr = r0 + lam * yl, r0 - lam * yr
        vx, vy, vps = fullv[o], fullv[o + 1], fullv[o + 5]
        xil = -kap * bb + vx / SPEED - bb * vps / SPEED - lam * yl / r0
        xir = kap * bb + vx / SPEED + bb * vps / SPEED + lam * yr / r0
        xiy = vy / SPEED - full[o + 5]
        spl = np.where(spin, (vps + SPEED * kap) / SPEED - np.sin(dl) / r0, 0.0)
        spr = np.where(spin, (vps + SPEED * kap) / SPEED + np.sin(dr) / r0, 0.0)
        ffl = np.where(yl > p[C.C_CLEAR], -p[C.C_KFL] * (yl - p[C.C_CLEAR]), 0.0)
        ffr = np.where(yr < -p[C.C_CLEAR], -p[C.C_KFL] * (yr + p[C.C_CLEAR]), 0.0)
        fz, mx = force[o + 2] * p[C.C_SHARE], force[o + 3] * p[C.C_SHARE]
        ql0 = p[C.C_QS] - 0.5 * fz - 0.5 * mx / bb
        qr0 = p[C.C_QS] - 0.5 * fz + 0.5 * mx / bb
        nl, nr = ql0 / np.cos(dl), qr0 / np.cos(dr)
        for _ in range(2):
            fxl, fxr = -p[C.C_F11] * xil, -p[C.C_F11] * xir
            fyl = -p[C.C_F22] * xiy - p[C.C_F23] * spl
            fyr = -p[C.C_F22] * xiy - p[C.C_F23] * spr
            mzl = p[C.C_F23] * xiy - p[C.C_F33] * spl
            mzr = p[C.C_F23] * xiy - p[C.C_F33] * spr
            def eps(fx, fy, nn, law=coi[:, 2]):
                lim = p[C.C_MU] * nn
                u = np.hypot(fx, fy) / np.maximum(lim, 1e-300)
                e = np.where(u >= 3.0, 1.0 / np.maximum(u, 1e-300), 1 - u / 3 + u * u / 27)
                return np.where(law == C.LAW_LINEAR, 1.0, np.where(nn > 0, e, 0.0))

            el, er = eps(fxl, fyl, nl), eps(fxr, fyr, nr)
            fxl, fyl, mzl = fxl * el, fyl * el, mzl * el
            fxr, fyr, mzr = fxr * er, fyr * er, mzr * er
            yyl = fyl + ffl - np.where(grav, nl * np.sin(dl), 0.0)
            yyr = fyr + ffr + np.where(grav, nr * np.sin(dr), 0.0)
            mlat = (rl * yyl + rr * yyr) / (2 * bb)
            nl, nr = (ql0 - mlat) / np.cos(dl), (qr0 + mlat) / np.cos(dr)
        ql, qr = nl * np.cos(dl), nr * np.cos(dr)
        for sign, fx, yy, qq, rad in ((1, fxl, yyl, ql, rl), (-1, fxr, yyr, qr, rr)):
            py, pz, fz_ = sign * bb, -rad, qq - p[C.C_QS]
            np.add.at(force, o, fx)
            np.add.at(force, o + 4, fx * pz)
            np.add.at(force, o + 5, -fx * py)
            np.add.at(force, o + 1, yy)
            np.add.at(force, o + 3, -yy * pz)
            np.add.at(force, o + 2, fz_)
            np.add.at(force, o + 3, fz_ * py)
        np.add.at(force, o + 5, mzl + mzr)
        gen = np.bincount(j_t, tmap[:, 3] * force[fi_t], ndof)
        return np.concatenate([qd, minv[:ndof, :ndof] @ gen])

    return rhs


def main() -> None:
    t0 = time.perf_counter()
    track = build_tables([tangent(DISTANCE + 40.0)], length=DISTANCE + 60.0, step=0.25, seed=1,
                         start=-15.0, irregularities=PsdIrregularitySpec("erri_b176", "low"))
    model = assemble(VehicleConfig.model_validate({"model": "model_a"}), track)
    duration = DISTANCE / SPEED
    print(f"model A, {model.ndof} DOF, {DISTANCE:.0f} m tangent, ERRI B176 low (track module), "
          f"{SPEED * 3.6:.0f} km/h, {duration:.1f} s simulated; imports {t0 - T_START:.2f} s")
    t = time.perf_counter()
    run_simulation(model, SPEED, 0.01)
    run_simulation(model, SPEED, 0.01, SolverConfig())  # the automatic step's Jacobian kernel
    print(f"first call (compile or cache load): {time.perf_counter() - t:.2f} s")
    results = {}
    for h in (5e-4, 1e-3, 2.5e-3, 5e-3):
        solver = SolverConfig(time_step=h, output_rate=200.0)
        t = time.perf_counter()
        out = run_simulation(model, SPEED, duration, solver, start_distance=0.0)
        wall = time.perf_counter() - t
        results[h] = (wall, out)
        acc = out.carbody_acceleration[out.distance > 100.0]
        print(f"RK4 h = {h:.1e} s: {wall:.3f} s wall, real-time factor {duration / wall:7.1f}; "
              f"car body lateral/vertical RMS {acc[:, :, 1].std():.4f}/"
              f"{acc[:, :, 2].std():.4f} m/s^2")
    # The default: RK4 with the automatic step (engine.step_size) chosen from the speed.
    solver = SolverConfig(output_rate=200.0)
    t = time.perf_counter()
    out = run_simulation(model, SPEED, duration, solver, start_distance=0.0)
    wall = time.perf_counter() - t
    results["RK4 automatic step (default)"] = (wall, out)
    print(f"RK4 automatic step (default, h = {out.time[1] - out.time[0]:.1e} s between outputs): "
          f"{wall:.3f} s wall, real-time factor {duration / wall:7.1f}")
    solver = SolverConfig(method="dopri5", time_step=1e-3, relative_tolerance=1e-5,
                          absolute_tolerance=1e-8)
    run_simulation(model, SPEED, 0.01, solver)
    t = time.perf_counter()
    out = run_simulation(model, SPEED, duration, solver, start_distance=0.0)
    wall = time.perf_counter() - t
    results["dopri5"] = (wall, out)
    print(f"DOPRI5 rtol 1e-5 atol 1e-8: {wall:.3f} s wall, real-time factor "
          f"{duration / wall:7.1f}")
    ref = results[5e-4][1]
    for h, (_, out) in results.items():
        n = min(len(out.time), len(ref.time))
        dy = out.lateral_force[:n] - ref.lateral_force[:n]
        da = out.carbody_acceleration[:n] - ref.carbody_acceleration[:n]
        ey = np.sqrt(np.mean(dy**2)) / np.sqrt(np.mean(ref.lateral_force[:n] ** 2))
        ea = np.sqrt(np.mean(da**2)) / ref.carbody_acceleration.std()
        label = h if isinstance(h, str) else f"RK4 h = {h:.1e} s"
        print(f"{label} vs RK4 5e-4 s: relative RMS difference of wheel lateral forces "
              f"{ey:.1e}, of car body accelerations {ea:.1e}")
    # Numpy baseline: same equations, scipy RK45, on the first 2 s, scaled to the full run.
    rhs_np = numpy_rhs_factory(model)
    x = np.random.default_rng(3).normal(size=model.nstate) * 1e-3
    k_engine, _ = evaluate_rhs(model, SPEED, x, 100.0)
    k_numpy = rhs_np(100.0 / SPEED, x)
    err = np.abs(k_engine - k_numpy).max() / np.abs(k_engine).max()
    print(f"numpy right-hand side vs compiled: max relative difference {err:.1e}")
    from scipy.integrate import solve_ivp

    span = 2.0
    t = time.perf_counter()
    sol = solve_ivp(rhs_np, (0.0, span), np.zeros(model.nstate), method="RK45", rtol=1e-6,
                    atol=1e-9, t_eval=np.arange(0.0, span, 1 / 200.0))
    wall_np = (time.perf_counter() - t) * duration / span
    print(f"solve_ivp RK45 (numpy rhs, rtol 1e-6): {sol.nfev} evaluations in {span} s "
          f"simulated, scaled to the full run {wall_np:.1f} s (real-time factor "
          f"{duration / wall_np:.2f})")
    for h, (wall, _) in results.items():
        label = h if isinstance(h, str) else f"RK4 h = {h:.1e} s"
        print(f"speed-up of compiled {label} over solve_ivp: {wall_np / wall:8.1f}x")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak resident memory of the process: {peak:.0f} MB")
    if not math.isfinite(err):
        print("warning: numpy baseline differs from the kernel")


if __name__ == "__main__":
    main()
