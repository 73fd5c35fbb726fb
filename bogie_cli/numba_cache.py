"""One numba cache folder per state of the kernel sources (no stale compiled callees).

numba's on-disk cache (``cache=True``) checks a compiled function against its *own* source file
only (modification time and size). The engine's kernels in ``engine/kernels.py`` call compiled
functions of other files (``control/dampers.py``, ``contact/polach.py`` ...) and freeze
constants of others (``vehicle/codes.py``, ``control/layout.py``, ``units.py``) into their code:
after an edit of such a file alone, numba would load the kernel compiled with the old callee,
and a run would silently use old physics (seen once: a benchmark ran stale damper code).

:func:`select_cache_folder` therefore points ``NUMBA_CACHE_DIR`` at a subfolder ``src-<key>``
of the folder the user chose, where the key digests the path, modification time [ns] and size
of every file compiled code can depend on (:data:`KERNEL_SOURCES`). Any edit of any of them
gives a fresh folder, so everything is compiled again from the current sources, as numba does
when a function's own file changes. It runs when the package is imported, before any kernel
module is (a locator is chosen when a function is decorated). Child processes inherit the
chosen folder; selecting again in them keeps it (the ``src-`` component is recognised).
Without ``NUMBA_CACHE_DIR`` numba caches beside the sources (``__pycache__``) and nothing is
changed. ``python -m bogie_cli.warmup`` removes the folders of other source states.

Cost: one ``stat`` per source file (about 30 files, ~0.2 ms).
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from pathlib import Path

__all__ = ["KERNEL_SOURCES", "cache_key", "select_cache_folder", "stale_folders"]

PACKAGE = Path(__file__).resolve().parent

#: Package folders and files whose contents compiled code can depend on (relative paths): every
#: module with compiled functions and every module they import from (constants are frozen into
#: compiled code). ``tests/unit/test_numba_cache.py`` derives that set from the imports and
#: fails when a module is missing here. Not the rest of ``engine/`` (assembly, step size,
#: stability are plain Python): an edit there must not recompile everything.
KERNEL_SOURCES = ("contact", "control", "benchmarks", "engine/kernels.py", "vehicle/codes.py",
                  "studies/problems.py", "units.py", "errors.py")

_COMPONENT = re.compile(r"^src-[0-9a-f]{16}$")


def _source_files() -> list[Path]:
    files: list[Path] = []
    for entry in KERNEL_SOURCES:
        path = PACKAGE / entry
        if path.is_dir():
            files.extend(sorted(p for p in path.iterdir() if p.suffix == ".py"))
        elif path.is_file():
            files.append(path)
    return files


def cache_key() -> str:
    """Digest of the kernel sources' paths, modification times [ns] and sizes [byte]."""
    digest = hashlib.sha1()
    for path in _source_files():
        try:
            stat = path.stat()
        except OSError:
            continue
        digest.update(f"{path.relative_to(PACKAGE)}\0{stat.st_mtime_ns}\0{stat.st_size}\n"
                      .encode())
    return digest.hexdigest()[:16]


def _base(folder: str) -> str:
    """The user's folder: ``folder`` without a trailing ``src-<key>`` component."""
    head, tail = os.path.split(os.path.normpath(folder))
    return head if _COMPONENT.match(tail) else folder


def select_cache_folder() -> str | None:
    """Point ``NUMBA_CACHE_DIR`` at ``<user folder>/src-<key>``; the folder chosen, or ``None``.

    Idempotent; also updates numba's configuration if numba was imported first.
    """
    user = os.environ.get("NUMBA_CACHE_DIR")
    if not user:
        return None
    folder = os.path.join(_base(user), f"src-{cache_key()}")
    os.environ["NUMBA_CACHE_DIR"] = folder
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = folder
    return folder


def stale_folders() -> list[Path]:
    """Sibling ``src-<key>`` folders of the selected one (other source states) [paths]."""
    current = os.environ.get("NUMBA_CACHE_DIR")
    if not current or not _COMPONENT.match(os.path.basename(os.path.normpath(current))):
        return []
    base = Path(_base(current))
    try:
        return sorted(p for p in base.iterdir()
                      if p.is_dir() and _COMPONENT.match(p.name) and p != Path(current))
    except OSError:
        return []
