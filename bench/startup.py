"""Whole-process start-up of the everyday commands, against bare interpreter start-up.

Targets (issue 10 item 1), warm compile cache: ``bogie --help`` < 0.3 s, ``bogie inspect RESULT``
< 0.8 s, ``bogie simulate scenarios/default.yaml`` < 1.2 s (warm: the contact-table cache of
``io.contact_cache`` holds the profile pair's table and ``io.step_cache`` the automatic time
step; the "cache cold" row empties both before each run, which is what every run cost before
the caches). Each figure is the best of ``--repeat`` whole-process timings; the baselines
(``python -c pass`` and the process that only imports the CLI entry module) are measured in the
same run, so the ratios compare like with like on a shared machine. Printed, never asserted.

``--baseline CHECKOUT`` runs every ``bogie`` row a second time in another checkout of the
repository (e.g. a ``git worktree`` of an earlier commit, with its own warm numba cache in
``CHECKOUT/.numba_cache`` or ``--baseline-numba-cache``), alternating with this one, and prints
each figure's ratio to it: before and after in one run, at one load.

The child processes compile bytecode into a fresh ``PYTHONPYCACHEPREFIX`` (filled by the
first, untimed run), as an installed package has its ``.pyc`` files: with
``PYTHONDONTWRITEBYTECODE=1`` in the environment (as on the shared machine) every module whose
``__pycache__`` entry is missing or stale would be compiled from source in every process
(0.3 s of the simulate figure here). ``--source`` keeps the environment as it is.

    .venv/bin/python bench/startup.py [--repeat 3] [--compression none|lzf|gzip] [--source]
        [--baseline CHECKOUT [--baseline-numba-cache FOLDER]]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "scenarios" / "default.yaml"


def timed(command: list[str], cold_cache: str | None = None,
          checkout: tuple[Path, str] | None = None) -> float:
    """Wall time of ``command``; with ``cold_cache`` a fresh, empty contact-table cache; with
    ``checkout`` (folder, numba cache) run in that checkout instead of this one."""
    environment = dict(os.environ)
    cwd = REPO
    if checkout is not None:
        cwd, environment["NUMBA_CACHE_DIR"] = checkout[0], checkout[1]
    if cold_cache is not None:
        import shutil

        shutil.rmtree(cold_cache, ignore_errors=True)
        environment["BOGIE_CACHE_DIR"] = cold_cache
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, cwd=cwd, capture_output=True, env=environment)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    # CPU of the process (user + system): on a loaded machine it tracks the work done far more
    # closely than the wall time does.
    _CPU.append((after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime))
    return wall


_CPU: list[float] = []


def best(command: list[str], repeat: int, cold_cache: str | None = None
         ) -> tuple[float, list[float]]:
    del _CPU[:]
    walls = [timed(command, cold_cache) for _ in range(repeat)]
    _BEST_CPU[" ".join(command) + str(cold_cache)] = min(_CPU)
    return min(walls), walls


def best_pair(command: list[str], repeat: int, cold_cache: str | None,
              checkout: tuple[Path, str]) -> tuple[tuple[float, float], tuple[float, float]]:
    """Best (wall, CPU) of ``command`` here and in ``checkout``, runs alternating."""
    here: list[tuple[float, float]] = []
    there: list[tuple[float, float]] = []
    for _ in range(repeat):
        for runs, where in ((here, None), (there, checkout)):
            del _CPU[:]
            wall = timed(command, cold_cache, where)
            runs.append((wall, _CPU[0]))
    return ((min(w for w, _ in here), min(c for _, c in here)),
            (min(w for w, _ in there), min(c for _, c in there)))


_BEST_CPU: dict[str, float] = {}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--compression", default=None,
                        help="solver.compression for the simulate run (default: the scenario's)")
    parser.add_argument("--source", action="store_true",
                        help="no bytecode cache of its own (the environment's setting)")
    parser.add_argument("--baseline", type=Path, default=None,
                        help="another checkout: every bogie row is also run there")
    parser.add_argument("--baseline-numba-cache", default=None,
                        help="numba cache of the baseline (default: BASELINE/.numba_cache)")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", str(REPO / ".numba_cache"))
    python = sys.executable
    bogie = [python, "-m", "bogie_cli.cli.main"]
    with tempfile.TemporaryDirectory() as folder:
        if not args.source:
            os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
            os.environ["PYTHONPYCACHEPREFIX"] = str(Path(folder) / "pycache")
        out = str(Path(folder) / "run.h5")
        simulate = [*bogie, "simulate", str(SCENARIO), "-o", out, "--quiet"]
        if args.compression:
            simulate += ["--set", f"solver.compression={args.compression}"]
        timed(simulate)  # fills the numba cache if it is cold (the first run may compile)
        cold = str(Path(folder) / "cold_cache")
        rows = [
            ("python -c pass", [python, "-c", "pass"], None, None),
            ("import bogie_cli.cli.main", [python, "-c", "import bogie_cli.cli.main"], None,
             None),
            ("bogie --help", [*bogie, "--help"], 0.3, None),
            ("bogie inspect RESULT", [*bogie, "inspect", out], 0.8, None),
            # Baseline of the contact-table cache (io.contact_cache): every run builds the
            # profile cone's table, as each process did before the cache.
            ("bogie simulate, cache cold", simulate, None, cold),
            ("bogie simulate default.yaml", simulate, 1.2, None),
        ]
        results = [(label, *best(command, args.repeat, cache), target,
                    _BEST_CPU[" ".join(command) + str(cache)])
                   for label, command, target, cache in rows]
        size = os.path.getsize(out) / 1e6
    bare = results[0][1]  # wall of `python -c pass`
    entry = results[1][1]
    print(f"whole-process wall time, best of {args.repeat} (warm cache; bytecode "
          f"{'as the environment has it' if args.source else 'cached'}; load average "
          f"{' '.join(f'{v:.1f}' for v in os.getloadavg())}); ratios against "
          "`python -c pass` and the CLI import-only process measured in this run")
    for label, wall, walls, target, cpu in results:
        goal = f"  target < {target:.1f} s" if target else ""
        print(f"  {label:30s} {wall:6.3f} s  x{wall / bare:5.1f} bare  x{wall / entry:5.2f} "
              f"import-only  CPU {cpu:.3f} s  (all: {', '.join(f'{w:.3f}' for w in walls)})"
              f"{goal}")
    print(f"  result file of the simulate run: {size:.2f} MB"
          + (f" (compression {args.compression})" if args.compression else ""))
    if args.baseline is not None:
        baseline_table(args, rows_of_bogie)
    compression_table(args.repeat)


def baseline_table(args: argparse.Namespace, rows: list) -> None:
    """Each bogie row here and in the baseline checkout, alternating (best of --repeat)."""
    checkout = (args.baseline.resolve(), str(args.baseline_numba_cache
                                             or args.baseline.resolve() / ".numba_cache"))
    with tempfile.TemporaryDirectory() as folder:
        out = str(Path(folder) / "run.h5")
        simulate = [sys.executable, "-m", "bogie_cli.cli.main", "simulate", str(SCENARIO),
                    "-o", out, "--quiet"]
        # fill both numba caches (and the baseline's contact cache) before timing
        timed(simulate)
        timed(simulate, checkout=checkout)
        cold = str(Path(folder) / "cold_cache")
        results = []
        for label, command, cache in rows(simulate, out, cold):
            (wall, cpu), (base_wall, base_cpu) = best_pair(command, args.repeat, cache,
                                                           checkout)
            results.append((label, wall, cpu, base_wall, base_cpu))
    print(f"against the baseline checkout {checkout[0]} (best of {args.repeat}, runs "
          f"alternating; load average {' '.join(f'{v:.1f}' for v in os.getloadavg())})")
    for label, wall, cpu, base_wall, base_cpu in results:
        print(f"  {label:30s} wall {wall:6.3f} s (baseline {base_wall:6.3f} s, "
              f"x{wall / base_wall:5.2f})  CPU {cpu:6.3f} s (baseline {base_cpu:6.3f} s, "
              f"x{cpu / base_cpu:5.2f})")


def rows_of_bogie(simulate: list[str], out: str, cold: str) -> list:
    """(label, command, cold cache folder) of the bogie rows compared with a baseline."""
    bogie = simulate[:3]
    return [("bogie --help", [*bogie, "--help"], None),
            ("bogie inspect RESULT", [*bogie, "inspect", out], None),
            ("bogie simulate, cache cold", simulate, cold),
            ("bogie simulate default.yaml", simulate, None)]


def compression_table(repeat: int) -> None:
    """Write time and size of the default run's result file for each ``solver.compression``
    (in this process: one simulation, then best of ``repeat`` writes per setting)."""
    from bogie_cli.simulation import load_scenario, run_scenario, write_result

    loaded = load_scenario(SCENARIO, {}, None)
    outcome = run_scenario(loaded)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for setting in ("none", "lzf", "gzip"):
            variant = load_scenario(SCENARIO, {"solver.compression": setting}, None)
            out = Path(folder) / f"{setting}.h5"
            walls = []
            for _ in range(repeat):
                start = time.perf_counter()
                write_result(out, variant, outcome)
                walls.append(time.perf_counter() - start)
            rows.append((setting, min(walls), os.path.getsize(out) / 1e6))
    base_wall, base_size = rows[0][1], rows[0][2]
    print("HDF5 write of the default run (in process, best of "
          f"{repeat}); ratios against compression none")
    for setting, wall, size in rows:
        print(f"  solver.compression={setting:5s} write {wall:.3f} s (x{wall / base_wall:.2f})  "
              f"file {size:.2f} MB ({100.0 * (size / base_size - 1.0):+.0f} %)")


if __name__ == "__main__":
    main()
