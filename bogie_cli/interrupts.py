"""SIGTERM and SIGINT end a command without leaving anything behind (issue 14 item 5).

Python's default action for SIGTERM ends the process at once: no ``finally`` runs, so a temporary
result file, a write lock or a pool of worker processes would outlive the command. While a block
of :func:`cleanup_on_signals` runs (a result file is being written, a lock is held, worker
processes evaluate jobs), SIGTERM instead raises :class:`Terminated` (exit code 143) in the main
thread, and the code that holds a resource releases it on the way out:
:func:`bogie_cli.io.hdf5.atomic_h5` deletes its temporary file (the target stays as it was),
:func:`bogie_cli.io.hdf5.write_lock` removes its lock, :class:`bogie_cli.studies.runner.JobRunner`
terminates its workers. SIGINT (Ctrl-C) raises :class:`KeyboardInterrupt` as always, with the
same clean-up.

Outside such blocks SIGTERM keeps its default action, on purpose: a signal handler written in
Python runs only between two bytecodes of the main thread, so during a compiled (numba) kernel it
would wait until the kernel returns, possibly minutes. Where nothing needs cleaning up the
process had better die at once. Inside a block that runs a kernel in this process (``optimize
-j 1`` holds its lock for the whole run) the signal takes effect when the current evaluation
returns; with ``-j N`` the main process only waits for its workers and reacts immediately.

Worker processes are stopped by their parent, and by the kernel if the parent dies without
cleaning up (SIGKILL): :func:`die_with_parent`.
"""

from __future__ import annotations

import _thread
import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator

#: Exit code of a command ended by SIGTERM (128 + 15, as a shell reports it).
TERMINATED_EXIT_CODE = 128 + signal.SIGTERM


class Terminated(SystemExit):
    """SIGTERM arrived while a command held a resource; raised to unwind it.

    A :class:`SystemExit` (code 143) so that everything that cleans up on the way out
    (``except BaseException`` around a temporary file, the checkpoint of an interrupted study,
    the runner stopping its workers) does so, no ``except Exception`` swallows it, and the
    command ends with the shell's code for SIGTERM. (A :class:`KeyboardInterrupt` would not do:
    typer turns it into a silent exit 130.)
    """

    def __init__(self, signum: int = signal.SIGTERM):
        self.signum = signum
        super().__init__(TERMINATED_EXIT_CODE)

    def __str__(self) -> str:
        return f"terminated by {signal.Signals(self.signum).name}"


_depth = 0
_saved: dict[int, object] = {}
_saved_unraisablehook: object | None = None
_announced = False


def _raise_terminated(signum: int, frame: object) -> None:
    global _announced
    # Said now: the clean-up that follows may take a moment (workers are joined). Once: the
    # signal is sent again when its first exception was swallowed by a finaliser.
    if not _announced:
        _announced = True
        with contextlib.suppress(OSError, ValueError):
            sys.stderr.write(f"bogie: terminated by {signal.Signals(signum).name}; removing "
                             "temporary files and locks, stopping worker processes (finished "
                             "result files are kept)\n")
            sys.stderr.flush()
    raise Terminated(signum)


def _redeliver_terminated(unraisable: object) -> None:
    """``sys.unraisablehook`` while a block runs: a :class:`Terminated` raised inside a finaliser.

    Python runs a signal handler between any two bytecodes of the main thread, including those
    of a ``__del__`` method or a weakref callback run by the garbage collector. An exception
    raised there cannot propagate: the interpreter prints "Exception ignored in ..." with a
    traceback and carries on, so the command would neither clean up nor end (seen in CI: SIGTERM
    during an HDF5 write landed in ``WeakValueDictionary``'s callback). The signal is therefore
    sent again, silently, 10 ms later from a short-lived thread: sent from here, its handler would
    run at the next bytecode of this hook, inside the same finaliser (and ``Thread.start`` waits
    for the thread, so it would run there too); by then the main thread has left the finaliser
    and the exception unwinds as intended (if it lands in a finaliser again, this repeats). Every
    other unraisable exception goes to the hook that was installed before.
    """
    exc = getattr(unraisable, "exc_value", None)
    if isinstance(exc, Terminated):
        _thread.start_new_thread(_send_later, (exc.signum,))
        return
    previous = _saved_unraisablehook or sys.__unraisablehook__
    previous(unraisable)  # type: ignore[operator]


def _send_later(signum: int) -> None:
    time.sleep(0.01)
    os.kill(os.getpid(), signum)


@contextlib.contextmanager
def cleanup_on_signals() -> Iterator[None]:
    """While the block runs, SIGTERM raises :class:`Terminated` in the main thread.

    Blocks nest; the previous handler is restored when the outermost one ends. In a thread
    other than the main thread (where Python cannot install handlers) the block runs unchanged.
    """
    global _depth, _saved_unraisablehook, _announced
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if _depth == 0:
        try:
            _saved[signal.SIGTERM] = signal.signal(signal.SIGTERM, _raise_terminated)
        except (ValueError, OSError):  # an embedding interpreter without signal support
            _saved.pop(signal.SIGTERM, None)
        else:
            _saved_unraisablehook = sys.unraisablehook
            sys.unraisablehook = _redeliver_terminated
    _depth += 1
    try:
        yield
    finally:
        _depth -= 1
        if _depth == 0 and signal.SIGTERM in _saved:
            signal.signal(signal.SIGTERM, _saved.pop(signal.SIGTERM))  # type: ignore[arg-type]
            sys.unraisablehook = _saved_unraisablehook or sys.__unraisablehook__
            _saved_unraisablehook = None
            # A later block in the same process (an in-process caller running several
            # commands) announces its own termination again.
            _announced = False


def die_with_parent(parent: int | None = None) -> None:
    """Make the kernel kill this (worker) process when its parent dies (Linux; elsewhere a no-op).

    A worker evaluating a job holds the interpreter inside a compiled kernel, so a watchdog thread
    could not run; ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` needs no cooperation. ``parent`` is the
    pid the worker was started by: if that process is already gone when this runs, exit now.
    """
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        pr_set_pdeathsig = 1
        libc.prctl(pr_set_pdeathsig, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):  # no libc prctl: the parent's clean-up must do
        return
    if parent is not None and os.getppid() != parent:
        os._exit(1)


def ignore_interrupts_in_worker() -> None:
    """Ctrl-C reaches every process of the terminal's process group; a worker leaves it to its
    parent, which stops the workers itself (no traceback from each worker)."""
    with contextlib.suppress(ValueError, OSError):
        signal.signal(signal.SIGINT, signal.SIG_IGN)
