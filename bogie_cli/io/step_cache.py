"""Content-keyed on-disk cache of the automatic RK4 time step (``engine.step_size``).

The automatic step of a run is the spectral radius of the vehicle's state matrix, linearised
at its static equilibrium on tangent track with linear creep (``engine.stability``), combined
with the speed, the output rate and the shortest track wavelength. Finding it costs a static
equilibrium and a Jacobian, that is loading two more compiled kernels from numba's cache
(0.15 s of CPU of a warm ``bogie simulate`` on this machine, an eighth of the command), while
its inputs are the same from one run of a scenario to the next. So :func:`cached_step` stores
it once per inputs and later processes read it back.

Key and validity
----------------
The key is the SHA-256 of: the cache format, the bogie, numpy and numba versions, the host CPU
name numba compiles for, the source text of every module the linearised model's right-hand
side and the step rule are computed by (``engine``, ``contact``, ``control``, ``vehicle``,
``units``), every array of the *linearised* model exactly as the compiled kernels receive it
(its dtype, shape and bytes; the tangent track and linear creep law included), and the speed,
output rate and shortest wavelength by their exact hexadecimal form. The linearisation
replaces the run's track by tangent track, so the runs of one vehicle at one speed share an
entry whatever their irregularity seed. Editing any of these gives a new key, so an entry is
never stale.

An entry is a two-line text file: the key, then the step as a hexadecimal float; anything else
(a truncated or foreign file) is ignored and the step computed again. Entries are written to a
temporary file and renamed into place. The folder is the ``step/`` folder beside the contact
tables of :mod:`bogie_cli.io.contact_cache` (``$BOGIE_CACHE_DIR``, ``off`` disables both).
An unwritable folder only costs the computation.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["cached_step", "step_cache_directory", "step_key"]

#: Version of the entry layout; part of the key.
CACHE_FORMAT = 1

_PACKAGE = Path(__file__).resolve().parents[1]
#: Folders and modules (relative to the package) whose source determines the step.
_SOURCE_FOLDERS = ("engine", "contact", "control", "vehicle")
_SOURCE_FILES = ("units.py",)

_code_digest: str | None = None


def step_cache_directory() -> Path | None:
    """Folder of the step entries, or None when the cache is switched off."""
    from bogie_cli.io.contact_cache import cache_directory

    contact = cache_directory()
    return None if contact is None else contact.parent / "step"


def _code() -> str:
    global _code_digest
    if _code_digest is None:
        digest = hashlib.sha256()
        sources = [path for folder in _SOURCE_FOLDERS
                   for path in sorted((_PACKAGE / folder).glob("*.py"))]
        sources += [_PACKAGE / name for name in _SOURCE_FILES]
        for path in sources:
            digest.update(str(path.relative_to(_PACKAGE)).encode())
            try:
                digest.update(path.read_bytes())
            except OSError:
                digest.update(b"missing")
        _code_digest = digest.hexdigest()
    return _code_digest


def _platform() -> str:
    import numba
    from llvmlite import binding

    from bogie_cli import __version__

    return f"{__version__}|{np.__version__}|{numba.__version__}|{binding.get_host_cpu_name()}"


def step_key(kernel_model: Any, speed: float, output_rate: float,
             shortest_wavelength: float) -> str:
    """Key of the automatic step of a linearised model (64 hexadecimal digits).

    Parameters
    ----------
    kernel_model : KernelModel
        The linearised model as the kernels receive it (``engine.stability.linear_model(model)
        .kernel_model()``).
    speed : float
        Vehicle speed [m/s].
    output_rate : float
        Output sample rate [Hz].
    shortest_wavelength : float
        Shortest track wavelength of the excitation [m].
    """
    digest = hashlib.sha256()
    digest.update(f"{CACHE_FORMAT}|{_platform()}|{_code()}".encode())
    for name, value in zip(kernel_model._fields, kernel_model, strict=True):
        array = np.ascontiguousarray(value)
        digest.update(f"|{name}|{array.dtype.str}|{array.shape}|".encode())
        digest.update(array.tobytes())
    for value in (speed, output_rate, shortest_wavelength):
        digest.update(f"|{float(value).hex()}".encode())
    return digest.hexdigest()


def _read(path: Path, key: str) -> float | None:
    try:
        lines = path.read_text(encoding="ascii").split("\n")
    except (OSError, UnicodeDecodeError):
        return None
    if len(lines) < 2 or lines[0] != key:
        return None
    try:
        step = float.fromhex(lines[1])
    except ValueError:
        return None
    return step if math.isfinite(step) and step > 0 else None


def _write(directory: Path, path: Path, key: str, step: float) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(prefix=".step-", suffix=".tmp", dir=directory)
    except OSError:
        return
    try:
        with os.fdopen(handle, "w", encoding="ascii") as stream:
            stream.write(f"{key}\n{float(step).hex()}\n")
        os.replace(temporary, path)
    except OSError:
        try:
            os.remove(temporary)
        except OSError:
            pass


def cached_step(model: Any, speed: float, output_rate: float, shortest_wavelength: float,
                compute: Callable[[], float]) -> float:
    """The automatic step of ``model`` from the cache, else ``compute()`` stored for next time.

    Parameters
    ----------
    model : AssembledModel
        The vehicle on its run's track (linearised here for the key, as the step rule does).
    speed, output_rate, shortest_wavelength : float
        As :func:`bogie_cli.engine.step_size.automatic_time_step` takes them [m/s, Hz, m].
    compute : callable
        Computes the step when it is not cached [s]; what it raises propagates, and a step
        that is not finite and positive is returned without being stored.

    Returns
    -------
    float
        Time step [s], bitwise the value ``compute()`` gives.
    """
    directory = step_cache_directory()
    if directory is None:
        return compute()
    from bogie_cli.engine.stability import linear_model

    key = step_key(linear_model(model).kernel_model(), speed, output_rate, shortest_wavelength)
    path = directory / f"step-{key}.txt"
    step = _read(path, key)
    if step is not None:
        return step
    step = compute()
    if isinstance(step, float) and math.isfinite(step) and step > 0:
        _write(directory, path, key, step)
    return step
