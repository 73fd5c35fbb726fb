"""Cost of one Polach evaluation (with Kalker's coefficients) as the time loop calls it, and
its agreement with the direct evaluation of the equations (prints; asserts nothing).

Run: ``NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/creep_law_call.py``

The baseline is the straightforward kernel as it stood at commit d782e0f (``_polach_before``
and ``_kalker_before`` below: each quotient its own division, Kalker's 1/C interpolation with a
division per Poisson column), compiled and timed in the same process as
:func:`bogie_cli.contact.polach.polach_nb`. Figures: ns per call (CPU time), best of 9 passes
run alternately over the same 200 000 contacts varying slowly as in a time history (a/b
0.33-3, Q 30-110 kN, creepages up to 2e-3, spin -0.4 to 0.6 1/m, as in the model B/C runs),
and the ratio. Agreement: the largest difference of Fx and Fy relative to mu Q, and relative
to the force itself where it exceeds 1e-6 and 1e-2 mu Q, over a dense grid of creepage, spin,
a/b and load, with constant and with falling friction.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
from numba import njit

from bogie_cli.contact.kalker import KALKER_TABLE_E3, kalker_coefficients_nb
from bogie_cli.contact.polach import polach_nb


@njit(cache=True)
def _kalker_before(axis_ratio, nu, table):
    if axis_ratio <= 1.0:
        g = axis_ratio
        case = 0
    else:
        g = 1.0 / axis_ratio
        case = 1
    if g < 0.1 - 1.0e-12:
        return math.nan, math.nan, math.nan  # (the grid stays on the table)
    position = 10.0 * g - 1.0
    row = min(max(int(position), 0), 8)
    weight = position - row
    w0 = (nu - 0.25) * (nu - 0.5) * 8.0
    w1 = -(nu - 0.5) * nu * 16.0
    w2 = nu * (nu - 0.25) * 8.0
    return (_nu_before(table, case, row, weight, 0, w0, w1, w2),
            _nu_before(table, case, row, weight, 1, w0, w1, w2),
            _nu_before(table, case, row, weight, 2, w0, w1, w2))


@njit(cache=True)
def _nu_before(table, case, row, weight, coefficient, w0, w1, w2):
    inverse = 0.0
    for column in range(3):
        value = (1.0 - weight) * table[case, row, coefficient, column] + weight * table[
            case, row + 1, coefficient, column]
        lagrange = w0 if column == 0 else (w1 if column == 1 else w2)
        inverse += lagrange / value
    return 1.0 / inverse


@njit(cache=True)
def _polach_before(a, b, q, friction, xi, eta, phi, g, nu, k_a, k_s, big_a, big_b, v, table):
    if not (a > 0.0 and b > 0.0 and q > 0.0 and friction > 0.0):
        return 0.0, 0.0, 0.0
    c11, c22, c23 = _kalker_before(a / b, nu, table)
    eta_c = eta + phi * a
    if abs(eta_c) <= abs(eta):
        eta_c = eta
    s_c = math.sqrt(xi * xi + eta_c * eta_c)
    if s_c <= 0.0:
        return 0.0, 0.0, 0.0
    mu = friction * ((1.0 - big_a) * math.exp(-big_b * v * s_c) + big_a)
    s = math.sqrt(xi * xi + eta * eta)
    fx = 0.0
    fy = 0.0
    if s > 0.0:
        c_jj = math.sqrt((c11 * xi / s) ** 2 + (c22 * eta / s) ** 2)
        eps = 0.25 * g * math.pi * a * b * c_jj * s_c / (q * mu)
        ka = k_a * eps
        force = 2.0 * q * mu / math.pi * (ka / (1.0 + ka * ka) + math.atan(k_s * eps))
        fx = -force * xi / s_c
        fy = -force * eta / s_c
    if phi != 0.0:
        shape = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
        eps_m = 8.0 / 3.0 * g * b * math.sqrt(a * b) * c23 * s_c / (q * mu * shape)
        e2 = eps_m * eps_m
        delta = (e2 - 1.0) / (e2 + 1.0)
        k_m = abs(eps_m) * (delta**3 / 3.0 - delta**2 / 2.0 + 1.0 / 6.0) - math.sqrt(
            max(0.0, 1.0 - delta * delta) ** 3) / 3.0
        fy += 9.0 / 16.0 * a * q * mu * k_m * shape * phi / s_c
    return fx, fy, 0.0


@njit(cache=True)
def _loop_new(a, b, q, xi, eta, phi, decay, repeats, table):
    s = 0.0
    for _ in range(repeats):
        for k in range(a.size):
            f = polach_nb(a[k], b[k], q[k], 0.35, xi[k], eta[k], phi[k], 8.2e10, 0.28, 1.0,
                          0.4, 0.4, decay, 69.4, table)
            s += f[0] + f[1]
    return s


@njit(cache=True)
def _loop_before(a, b, q, xi, eta, phi, decay, repeats, table):
    s = 0.0
    for _ in range(repeats):
        for k in range(a.size):
            f = _polach_before(a[k], b[k], q[k], 0.35, xi[k], eta[k], phi[k], 8.2e10, 0.28, 1.0,
                               0.4, 0.4, decay, 69.4, table)
            s += f[0] + f[1]
    return s


@njit(cache=True)
def _loop_kalker(ratio, repeats, table, before):
    s = 0.0
    for _ in range(repeats):
        for k in range(ratio.size):
            c = (_kalker_before(ratio[k], 0.28, table) if before
                 else kalker_coefficients_nb(ratio[k], 0.28, table))
            s += c[0] + c[1] + c[2]
    return s


@njit(cache=True)
def _grid(a, b, q, xi, eta, phi, decay, table, out):
    for k in range(a.size):
        f0 = _polach_before(a[k], b[k], q[k], 0.35, xi[k], eta[k], phi[k], 8.2e10, 0.28, 0.8,
                            0.4, 0.4, decay, 69.4, table)
        f1 = polach_nb(a[k], b[k], q[k], 0.35, xi[k], eta[k], phi[k], 8.2e10, 0.28, 0.8, 0.4,
                       0.4, decay, 69.4, table)
        out[0, k] = f0[0]
        out[1, k] = f0[1]
        out[2, k] = f1[0]
        out[3, k] = f1[1]


def _ns_per_call(before, now, n, passes=9):
    """Best CPU time per call of each of two loops, run alternately (so that a change of clock
    or of the machine's load during the measurement affects both alike) [ns]."""
    best = [math.inf, math.inf]
    for _ in range(passes):
        for k, fn in enumerate((before, now)):
            cpu = time.process_time()
            fn()
            best[k] = min(best[k], time.process_time() - cpu)
    return best[0] / n * 1e9, best[1] / n * 1e9


def main() -> None:
    table = KALKER_TABLE_E3
    rng = np.random.default_rng(7)
    n = 200_000
    # Slowly varying inputs, as one wheel sees them from step to step (shuffled contacts would
    # time branch mispredictions the time loop does not have): a few periods of each with noise.
    t = np.linspace(0.0, 1.0, n)

    def wave(mean, amplitude, periods, noise):
        return (mean + amplitude * np.sin(2.0 * np.pi * periods * t + rng.uniform(0, 6.3))
                + noise * rng.normal(size=n))

    c = wave(5.5e-3, 2e-3, 7, 1e-5)
    ratio = np.exp(wave(0.0, 1.1, 5, 1e-3))
    a, b = c * np.sqrt(ratio), c / np.sqrt(ratio)
    q = wave(7e4, 4e4, 11, 1e2)
    xi = wave(0.0, 2e-3, 13, 1e-5)
    eta = wave(0.0, 2e-3, 9, 1e-5)
    phi = wave(0.1, 0.5, 17, 1e-3)
    repeats = 5

    # agreement over a dense grid (outer product of creepage, spin, a/b, load)
    cr = np.concatenate([-np.logspace(-7, -1, 13), [0.0], np.logspace(-7, -1, 13)])
    sp = np.concatenate([-np.logspace(-3, 1, 9), [0.0], np.logspace(-3, 1, 9)])
    g = np.exp(np.linspace(np.log(0.11), np.log(9.0), 15))
    loads = np.array([1e3, 2e4, 6e4, 1.5e5])
    XI, ETA, PHI, G, Q = (v.ravel() for v in np.meshgrid(cr, cr, sp, g, loads, indexing="ij"))
    A, B = 5e-3 * np.sqrt(G), 5e-3 / np.sqrt(G)
    for decay in (0.0, 0.6):
        out = np.empty((4, XI.size))
        _grid(A, B, Q, XI, ETA, PHI, decay, table, out)
        scale = 0.35 * Q
        err_mu_q = 0.0
        err_rel = [0.0, 0.0]
        for k in range(2):
            d = np.abs(out[k + 2] - out[k])
            err_mu_q = max(err_mu_q, float(np.max(d / scale)))
            for j, floor in enumerate((1e-6, 1e-2)):
                big = np.abs(out[k]) > floor * scale
                err_rel[j] = max(err_rel[j], float(np.max(d[big] / np.abs(out[k][big]))))
        same = np.mean(out[2:] == out[:2])
        print(f"grid of {XI.size} contacts, B = {decay} s/m: max |dF|/(mu Q) {err_mu_q:.2e}; "
              f"max |dF|/|F| where |F| > 1e-6 mu Q {err_rel[0]:.2e}, > 1e-2 mu Q "
              f"{err_rel[1]:.2e}; bitwise equal {100 * same:.1f} %")
    print("  (where |F| << mu Q, Fy is the difference of the creepage and spin parts, each of "
          "order mu Q: a relative difference there is their round-off over the small remainder)")

    print(f"load average {os.getloadavg()[0]:.1f}; ns per call (CPU time, best of 9 alternating "
          f"passes over {n} contacts x {repeats})")
    _loop_kalker(ratio[:10], 1, table, True)
    _loop_kalker(ratio[:10], 1, table, False)
    kb, kn = _ns_per_call(lambda: _loop_kalker(ratio, repeats, table, True),
                          lambda: _loop_kalker(ratio, repeats, table, False), n * repeats)
    print(f"Kalker C11, C22, C23 : before {kb:6.1f} ns, now {kn:6.1f} ns, ratio {kb / kn:.2f}")
    for decay in (0.0, 0.6):
        _loop_before(a[:10], b[:10], q[:10], xi[:10], eta[:10], phi[:10], decay, 1, table)
        _loop_new(a[:10], b[:10], q[:10], xi[:10], eta[:10], phi[:10], decay, 1, table)
        tb, tn = _ns_per_call(
            lambda d=decay: _loop_before(a, b, q, xi, eta, phi, d, repeats, table),
            lambda d=decay: _loop_new(a, b, q, xi, eta, phi, d, repeats, table), n * repeats)
        print(f"Polach, B = {decay} s/m  : before {tb:6.1f} ns, now {tn:6.1f} ns, "
              f"ratio {tb / tn:.2f}")

if __name__ == "__main__":
    main()
