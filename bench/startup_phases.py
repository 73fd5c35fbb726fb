"""CPU time of each phase of a warm ``bogie simulate scenarios/default.yaml -q``, in one process.

Issue 10 item 1 asks for the whole start-up to be accounted for. The child process imports the
command's modules in a fixed order (each import group timed), then runs the real command
(``bogie_cli.cli.main.run``) with timing wrappers around its phases (scenario loading, contact
table, topology, track synthesis, assembly, automatic time step, numba cache loads, integration,
metrics, the file write and its dimension scales); the time between two wrapped phases is
printed as the glue before the next. CPU time (``time.process_time``), the minimum of each phase
over ``--runs`` fresh processes, so a loaded shared machine inflates the figures less than wall
time would. ``--checkout`` times another checkout of the repository (e.g. a ``git worktree`` of
an earlier commit; give its numba cache in ``NUMBA_CACHE_DIR``) for a before/after table.
Printed, never asserted.

    NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/startup_phases.py [--runs 5]
        [--checkout PATH]
"""

import json
import os
import subprocess
import sys
import time

if sys.argv[1:2] == ["child"]:
    rows = []
    last = [time.process_time()]

    def mark(label):
        now = time.process_time()
        rows.append([label, now - last[0]])
        last[0] = now

    rows.append(["interpreter start (to the script's first line)", last[0]])

    import numpy  # noqa: F401

    mark("import numpy")
    import typer  # noqa: F401

    import bogie_cli.cli.main as m

    mark("import typer + cli.main (17 command modules)")

    import pydantic  # noqa: F401
    import typer._adapters  # noqa: F401

    mark("import pydantic (+ typer adapters)")
    import bogie_cli.config.scenario

    mark("import config.scenario (schema: 52 models)")

    import numba  # noqa: F401

    mark("import numba (+ llvmlite, scipy top level)")
    import bogie_cli.engine.kernels

    mark("import engine.kernels (~40 dispatchers)")
    import bogie_cli.engine.simulate
    import bogie_cli.simulation

    mark("import engine.simulate, simulation (rest)")

    import h5py  # noqa: F401

    import bogie_cli.io.hdf5

    mark("import h5py, io.hdf5")
    import bogie_cli.cli.common
    import bogie_cli.cli.progress

    mark("import cli.progress, cli.common")
    import bogie_cli.post.comfort
    import bogie_cli.post.safety
    import bogie_cli.post.wear

    mark("import post.comfort/safety/wear")
    import bogie_cli.contact.geometry
    import bogie_cli.control.elements
    import bogie_cli.engine.assembly
    import bogie_cli.io.contact_cache
    import bogie_cli.track_build

    mark("import contact.geometry, contact_cache, assembly, track_build, control")
    try:
        import bogie_cli.io.step_cache
    except ImportError:
        pass
    import bogie_cli.engine.stability
    import bogie_cli.engine.step_size
    import bogie_cli.io.axes
    import bogie_cli.provenance

    mark("import step_cache, stability, axes, provenance")
    S = bogie_cli.simulation
    import bogie_cli.io.axes as AX
    from bogie_cli.engine import simulate as ES

    def wrap(owner, name, label):
        f = getattr(owner, name)
        before, _, label_ = label.rpartition("|")

        def g(*a, **k):
            mark(before or "(CLI, typer parsing, glue before " + label_ + ")")
            r = f(*a, **k)
            mark(label_)
            return r

        setattr(owner, name, g)

    wrap(S, "load_scenario", "load_scenario (YAML + validation)")
    wrap(S, "contact_table_for", "contact table (from io.contact_cache)")
    import bogie_cli.engine.assembly as EA

    wrap(EA, "build_topology", "build_topology")
    import bogie_cli.track_build as TB

    wrap(TB, "build_track_tables", "track synthesis (build_track_tables, 4 FFTs)")
    wrap(EA, "assemble", "assemble")
    import bogie_cli.engine.step_size as SS

    wrap(
        SS,
        "automatic_time_step",
        "automatic time step (static equilibrium, Jacobian, eigenvalues)",
    )
    wrap(ES, "run_simulation", "run_simulation (integration of 36 s at 5 ms, outputs)")
    wrap(S, "compute_metrics", "compute_metrics (comfort, safety, wear)")
    wrap(
        AX,
        "attach_time_axes",
        "write: header, scenario text, 276 datasets + 552 attributes"
        "|write: attach_time_axes (dimension scales)",
    )
    wrap(S, "write_metrics", "write: metrics (26)")
    from bogie_cli.numba_start import start_numba

    start_numba()
    from numba.core import caching

    wrap(
        caching.Cache,
        "load_overload",
        "kernel loads from numba's cache (with the registry refresh where it is done)",
    )
    argv = ["simulate", "scenarios/default.yaml", "-o", sys.argv[2], "--quiet"]
    try:
        m.run(argv)
    except SystemExit:
        pass
    mark("(close file, rename, rest of the command)")
    merged = {}
    for label, value in rows:
        merged[label] = merged.get(label, 0.0) + value
    print(json.dumps(merged))
    os._exit(0)
import argparse
import tempfile
from pathlib import Path

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--runs", type=int, default=5)
parser.add_argument("--checkout", type=Path, default=Path(__file__).resolve().parents[1])
args = parser.parse_args()
n = args.runs
runs = []
root = str(args.checkout.resolve())
env = dict(os.environ)
env.setdefault("NUMBA_CACHE_DIR", str(Path(root) / ".numba_cache"))
env["PYTHONPATH"] = root
# bytecode cached as an installed package has it (see bench/startup.py)
env.pop("PYTHONDONTWRITEBYTECODE", None)
env.setdefault("PYTHONPYCACHEPREFIX", str(Path(tempfile.gettempdir()) / "bogie_bench_pycache"))
output = str(Path(tempfile.mkdtemp()) / "run.h5")
subprocess.run(
    [sys.executable, __file__, "child", output], capture_output=True, env=env, cwd=root
)  # fills the bytecode and numba caches
for _ in range(n):
    out = subprocess.run(
        [sys.executable, __file__, "child", output],
        capture_output=True,
        text=True,
        env=env,
        cwd=root,
    )
    runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
labels = list(runs[0])
total = 0.0
for label in labels:
    v = min(r.get(label, 0.0) for r in runs)
    total += v
    if v >= 0.0005:
        print(f"{1000 * v:7.0f} ms  {label}")
best_run = 1000 * min(sum(r.values()) for r in runs)
load = " ".join(f"{x:.1f}" for x in os.getloadavg())
print(f"{1000 * total:7.0f} ms  sum of the per-phase minima (min of {n} runs) in {root}; "
      f"best whole run {best_run:.0f} ms CPU; load average {load}")
