"""Speed of the contact-table builder (``contact.geometry.contact_geometry``).

Prints the wall time to build a 401-position table for S1002 on UIC60 (Manchester A-2.2 setup)
and the ratio against a naive baseline measured in the same run: a dense brute-force search
(numpy, per lateral position a scan of 1001 roll angles with the full wheel-rail gap evaluated at
each, keeping the roll that best equalises the two gaps). Never asserts; run as

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/contact_table.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bogie_cli.contact.geometry import contact_geometry, place_rail
from bogie_cli.io.profile_files import read_profile

REPO = Path(__file__).resolve().parents[1]
POSITIONS = 401
BASELINE_POSITIONS = 8  # the baseline is slow: time a subset and scale per position


def build(wheel, rail, n):
    return contact_geometry(wheel, rail, gauge=1.435, back_to_back=1.360, wheel_radius=0.460,
                            inclination=0.0, y_max=0.010, points=n)


def brute_force(wheel, rail, ys, rolls=np.linspace(-0.015, 0.015, 1001)):
    placed = place_rail(rail, 1.435, 0.0)
    s, rho = wheel.sample(2e-5)
    u, H = placed.sample(2e-5)
    b = 0.68 + wheel.flange_back_offset
    out = []
    for y in ys:
        c, sn = np.cos(rolls)[:, None], np.sin(rolls)[:, None]
        minima = []
        for sigma in (1.0, -1.0):
            Y = sigma * (b + s)[None, :]
            Z = -(0.46 + rho)[None, :]
            ut = sigma * (y + Y * c - Z * sn)
            gap = Y * sn + Z * c - np.interp(ut, u, H, left=np.nan, right=np.nan)
            minima.append(np.nanmin(gap, axis=1))
        k = int(np.argmin(np.abs(minima[0] - minima[1])))
        out.append(rolls[k])
    return np.array(out)


def main() -> None:
    wheel = read_profile(REPO / "profiles" / "s1002_wheel_mbench_v3.prw")
    rail = read_profile(REPO / "profiles" / "uic60_rail_mbench_v3_canted_1in40.prr")
    build(wheel, rail, 5)  # load/compile the numba kernels outside the timing

    repeats = 3
    t0 = time.perf_counter()
    for _ in range(repeats):
        geometry = build(wheel, rail, POSITIONS)
    fast = (time.perf_counter() - t0) / repeats

    t0 = time.perf_counter()
    wheel2 = read_profile(REPO / "profiles" / "s1002_wheel_mbench_v3.prw")
    rail2 = read_profile(REPO / "profiles" / "uic60_rail_mbench_v3_canted_1in40.prr")
    build(wheel2, rail2, POSITIONS)
    with_reading = time.perf_counter() - t0

    ys = geometry.table.lateral_displacement
    pick = np.linspace(0, POSITIONS - 1, BASELINE_POSITIONS).astype(int)
    t0 = time.perf_counter()
    rolls = brute_force(wheel, rail, ys[pick])
    naive = (time.perf_counter() - t0) / BASELINE_POSITIONS * POSITIONS
    roll_diff = np.max(np.abs(rolls - geometry.table.wheelset_roll[pick]))

    print(f"contact table, {POSITIONS} lateral positions (S1002 / UIC60, A-2.2 setup)")
    print(f"  contact_geometry (numba, Illinois root on the roll): {fast:.3f} s")
    print(f"  including reading and fitting both profiles:        {with_reading:.3f} s")
    print(f"  naive brute force (numpy, 1001 rolls per position): {naive:.3f} s "
          f"(timed on {BASELINE_POSITIONS} positions, scaled)")
    print(f"  speed-up vs naive: {naive / fast:.1f}x   (target: table under 2 s)")
    print(f"  max |roll difference| brute force vs solver: {roll_diff:.2e} rad "
          f"(brute-force grid step {0.03 / 1000:.1e} rad)")


if __name__ == "__main__":
    main()
