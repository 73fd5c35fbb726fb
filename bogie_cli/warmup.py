"""Compile the numba kernels once, into the on-disk cache, before a user's first command.

``make setup`` runs ``python -m bogie_cli.warmup``: tiny runs of the single wheelset and model A
through the public entry points (:func:`bogie_cli.simulation.simulate_to_file`) and the wear
post-processor on the model A result (ECF-A contact search, Hertz, FASTSIM), so every kernel a
shipped scenario needs is compiled and stored in ``NUMBA_CACHE_DIR`` (numba's ``cache=True``).
Only public entry points are called, so the warm-up follows the engine wherever its kernels live.

``--verbose`` prints each stage's wall time and the compile time of every compiled function
(numba's ``numba:compile`` events; a function compiled inside another one is counted in its own
row and subtracted from its caller's ``own`` time).

Commands call :func:`announce_if_cold` first: checking the cache index files costs a few
``stat`` calls, and a cold cache gets one line on stderr instead of a silent 15 s wait.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
SCENARIOS = PACKAGE.parent / "scenarios"

#: Modules with ``cache=True`` kernels, checked for a cold cache, and what a cold one costs
#: (measured by ``python -m bogie_cli.warmup --verbose`` on a 2-core machine).
ENGINE_MODULES = ("engine/kernels.py",)
CONTACT_MODULES = ("contact/ecfa.py", "contact/fastsim.py")
ENGINE_COMPILE_TEXT = "compiling the engine, once: ~15 s"
CONTACT_COMPILE_TEXT = "compiling the contact kernels, once: ~10 s"


def _cache_folders(source: Path) -> list[Path]:
    """Folders where numba keeps the cache of ``source`` (numba.core.caching locators)."""
    folders = []
    user_dir = os.environ.get("NUMBA_CACHE_DIR")
    if user_dir:
        # _UserProvidedCacheLocator: <NUMBA_CACHE_DIR>/<parent name>_<sha1 of the parent path>
        parent = os.path.dirname(os.path.abspath(source))
        digest = hashlib.sha1(parent.encode()).hexdigest()
        folders.append(Path(user_dir) / f"{os.path.basename(parent)}_{digest}")
    folders.append(source.parent / "__pycache__")  # _InTreeCacheLocator
    return folders


def is_cold(modules: Iterable[str] = ENGINE_MODULES) -> bool:
    """Whether a kernel module has no cache index at least as new as its source.

    numba invalidates an index whose recorded source stamp (mtime, size) differs from the file,
    so an index older than the source will be recompiled; this is the cheap proxy of that test.

    Parameters
    ----------
    modules : iterable of str
        Module files relative to the package, e.g. ``"engine/kernels.py"``.
    """
    for module in modules:
        source = PACKAGE / module
        try:
            stamp = source.stat().st_mtime
        except OSError:
            continue
        stem = source.stem + "."
        fresh = False
        for folder in _cache_folders(source):
            try:
                entries = list(os.scandir(folder))
            except OSError:
                continue
            fresh = any(entry.name.startswith(stem) and entry.name.endswith(".nbi")
                        and entry.stat().st_mtime >= stamp for entry in entries)
            if fresh:
                break
        if not fresh:
            return True
    return False


def announce_if_cold(echo: Callable[[str], None], contact: bool = False) -> None:
    """Say on ``echo`` (stderr in the CLI) that a compile is coming when the cache is cold.

    Parameters
    ----------
    echo : callable
        Prints one line.
    contact : bool
        Check the contact kernels of the wear post-processor instead of the engine.
    """
    modules, text = ((CONTACT_MODULES, CONTACT_COMPILE_TEXT) if contact
                     else (ENGINE_MODULES, ENGINE_COMPILE_TEXT))
    if os.environ.get("NUMBA_DISABLE_JIT") == "1" or not is_cold(modules):
        return
    echo(f"bogie: {text} (stored in {os.environ.get('NUMBA_CACHE_DIR') or '__pycache__'}; "
         "`make setup` does it ahead)")


class _CompileRecorder:
    """Collects numba's ``numba:compile`` events: (name, signature, inclusive, own) [s]."""

    def __init__(self) -> None:
        self.rows: list[tuple[str, str, float, float]] = []
        self._stack: list[list] = []

    def __enter__(self) -> _CompileRecorder:
        from numba.core import event

        recorder = self

        class Listener(event.Listener):
            def on_start(self, ev):
                recorder._stack.append([time.perf_counter(), 0.0])

            def on_end(self, ev):
                start, children = recorder._stack.pop()
                elapsed = time.perf_counter() - start
                if recorder._stack:
                    recorder._stack[-1][1] += elapsed
                dispatcher = ev.data["dispatcher"]
                name = f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__qualname__}"
                signature = ", ".join(str(arg) for arg in ev.data["args"])
                recorder.rows.append((name, signature, elapsed, elapsed - children))

        self._listener = Listener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc) -> None:
        from numba.core import event

        event.unregister("numba:compile", self._listener)


def _stages(folder: Path) -> list[tuple[str, Callable[[], None]]]:
    from bogie_cli.simulation import simulate_to_file

    model_a = folder / "model_a.h5"

    def wheelset() -> None:
        simulate_to_file(SCENARIOS / "paper_b_wheelset.yaml", folder / "wheelset.h5",
                         {"distance": 20.0, "post.settle_distance": 0.0})

    def vehicle() -> None:
        simulate_to_file(SCENARIOS / "default.yaml", model_a,
                         {"distance": 20.0, "post.settle_distance": 0.0})

    def wear() -> None:
        # Through the command itself: the wear pipeline's modules may move, the command stays.
        from bogie_cli.cli.main import run

        messages = io.StringIO()
        try:
            with contextlib.redirect_stderr(messages):
                run(["wear", str(model_a)])
        except SystemExit as stop:
            if stop.code not in (0, None):
                raise RuntimeError(f"bogie wear exited with {stop.code}: "
                                   f"{messages.getvalue().strip()}") from None

    return [("single wheelset (simulate)", wheelset), ("model A (simulate)", vehicle),
            ("contact kernels (wear post-processor)", wear)]


def warm_up(verbose: int = 0, echo: Callable[[str], None] = print) -> float:
    """Run the warm-up stages; return the total wall time [s].

    Parameters
    ----------
    verbose : int
        1: print each stage's time and the compile time of each function taking 0.05 s or
        more; 2: of every compiled function.
    echo : callable
        Prints one line.
    """
    total = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder, _CompileRecorder() as recorder:
        for label, stage in _stages(Path(folder)):
            start = time.perf_counter()
            before = len(recorder.rows)
            with contextlib.redirect_stdout(io.StringIO()):  # the commands' own summaries
                stage()
            compiled = recorder.rows[before:]
            compile_time = sum(own for *_, own in compiled)
            if verbose:
                echo(f"{label}: {time.perf_counter() - start:.2f} s wall, "
                     f"{len(compiled)} compiled functions, {compile_time:.2f} s compiling")
    elapsed = time.perf_counter() - total
    if verbose and recorder.rows:
        compile_total = sum(own for *_, own in recorder.rows)
        echo(f"compile share by function (own time excludes functions compiled inside it; "
             f"total {compile_total:.2f} s of {elapsed:.2f} s):")
        by_name: dict[str, list[float]] = {}
        for name, _, inclusive, own in recorder.rows:
            if name.startswith("numba.") and verbose < 2:
                # numba's own implementations (np.empty, str(), exception messages, ...)
                # compiled for the kernels' calls: one row, or each with -vv
                name = "numba library implementations used by the kernels"
            row = by_name.setdefault(name, [0.0, 0.0, 0])
            row[0] += own
            row[1] += inclusive
            row[2] += 1
        for name, (own, inclusive, count) in sorted(by_name.items(), key=lambda kv: -kv[1][0]):
            if own < 0.05 and verbose < 2:
                continue
            echo(f"  {own:6.2f} s own {100.0 * own / compile_total:5.1f} %  "
                 f"(inclusive {inclusive:6.2f} s, {count} compile{'s' * (count > 1)})  {name}")
            if count > 1 and verbose >= 2:
                # More than one specialisation of one kernel: each signature costs a compile.
                for other, signature, inclusive_one, _ in recorder.rows:
                    if other == name:
                        echo(f"      {inclusive_one:6.2f} s  ({signature})")
    return elapsed


def main(argv: list[str] | None = None) -> int:
    """``python -m bogie_cli.warmup [--verbose]``."""
    parser = argparse.ArgumentParser(prog="python -m bogie_cli.warmup",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="stage times and per-function compile times (-vv: every function)")
    args = parser.parse_args(argv)
    from bogie_cli.numba_cache import stale_folders

    for folder in stale_folders():  # compiled code of other source states: never loaded again
        shutil.rmtree(folder, ignore_errors=True)
    cold = is_cold(ENGINE_MODULES) or is_cold(CONTACT_MODULES)
    print(f"bogie warm-up: {'compiling the numba kernels into' if cold else 'checking'} "
          f"{os.environ.get('NUMBA_CACHE_DIR') or 'the __pycache__ folders'}", file=sys.stderr)
    elapsed = warm_up(verbose=args.verbose)
    print(f"bogie warm-up: done in {elapsed:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
