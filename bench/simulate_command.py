"""Whole-process time and peak memory of `bogie simulate` on the default scenario.

Target (foundation issue): model A, 2 km tangent, ERRI B176 low, 200 km/h completes in under
3 s as a whole process on a warm compile cache, with peak memory under 500 MB. Printed, never
asserted. The baseline measured in the same run is the import-only process (interpreter start,
numpy/scipy/numba/h5py/pydantic imports), so the ratio shows how much of the wall time is the
simulation and post-processing themselves.

    .venv/bin/python bench/simulate_command.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "scenarios" / "default.yaml"


def timed(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, cwd=REPO, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", str(REPO / ".numba_cache"))
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "run.h5"
        simulate = [sys.executable, "-m", "bogie_cli.cli.main", "simulate", str(SCENARIO),
                    "-o", str(out), "--quiet"]
        timed(simulate)  # warm the numba cache (first run may compile)
        walls = [timed(simulate) for _ in range(args.repeat)]
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
        imports = [timed([sys.executable, "-c",
                          "import bogie_cli.cli.main, bogie_cli.simulation, bogie_cli.engine"
                          ".simulate, bogie_cli.post.comfort, bogie_cli.config.scenario"])
                   for _ in range(args.repeat)]
    best, base = min(walls), min(imports)
    print(f"bogie simulate {SCENARIO.relative_to(REPO)} (2 km, 36 s simulated): best of "
          f"{args.repeat} warm runs {best:.2f} s wall (all: {', '.join(f'{w:.2f}' for w in walls)})"
          f"; target < 3 s")
    print(f"whole-process real-time factor: {36.0 / best:.1f}")
    print(f"import-only baseline process: {base:.2f} s; simulate/baseline ratio {best / base:.2f}"
          f" (simulation + post-processing + writing: {best - base:.2f} s)")
    print(f"peak resident memory of the child processes: {peak_mb:.0f} MB; target < 500 MB")


if __name__ == "__main__":
    main()
