"""Start numba in a process with only what loading cached kernels needs (issue 10 item 1).

Two costs of numba's first compiled call in a process are avoided, neither needed to run a
kernel that is already in the on-disk cache (``cache=True``):

* **Lowering and typing registries.** numba's cache loader first "refreshes" the CPU target
  (``numba.core.caching.Cache.load_overload`` calls ``target_context.refresh()``): it imports
  every lowering module numba has (arrays, typed containers, random generators, polynomials,
  jitclass, datetime, cffi ...) and installs their thousands of implementations and typing
  templates. That is what a *compile* needs; rebuilding a cached function only deserialises its
  object code into the JIT and binds its entry point (``CompileResult._rebuild``), which needs
  numba's runtime (NRT) symbols and nothing of the registries. It cost 0.33 s of CPU per
  process here, a third of a warm ``bogie simulate``. :func:`start_numba` therefore makes the
  cache loader initialise the runtime only; the refresh is left to the compiler, which does it
  itself before every compilation (``numba.core.compiler.CompilerBase``), so a cache miss or a
  function without ``cache=True`` compiles exactly as before.
* **The BLAS probe.** When the registries are loaded (before a compile), one of them,
  ``numba.np.arraymath``, probes at import time whether SciPy's BLAS is there by importing
  ``scipy.linalg.cython_blas``, which imports the whole ``scipy.linalg`` package (and SciPy's
  array-API layer, which touches every lazy submodule of numpy): 0.22 s of CPU, for kernels that
  never call BLAS. The probe's only use is ``numba.np.arraymath._HAVE_BLAS``, read when numba
  compiles ``np.correlate``/``np.convolve`` (its inner product); every BLAS/LAPACK function
  numba compiles (``np.dot``, ``np.linalg.*``) imports ``scipy.linalg.cython_blas`` itself when
  it is typed. So the first refresh imports ``numba.np.arraymath`` with ``scipy.linalg`` held
  back, then sets ``_HAVE_BLAS`` to what the probe would have found (SciPy is a dependency, so
  ``True`` whenever ``scipy.linalg`` can be found).

Compiled code and the on-disk cache are the same as without this module (the cache files are
read and written by numba's own code); only what is imported, and when, changes.
"""

from __future__ import annotations

import importlib.util
import sys

__all__ = ["registries_loaded", "start_numba"]

_STARTED = False


def _import_arraymath_without_probe() -> None:
    """Import ``numba.np.arraymath`` with ``scipy.linalg`` held back (idempotent)."""
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return  # the probe costs nothing more (or has run)
    from numba.core.compiler_lock import global_compiler_lock

    # numba imports this module under its compiler lock (arraymath's own comment: the warning
    # filter it touches is not thread safe); a thread compiling meanwhile waits here.
    with global_compiler_lock:
        if "numba.np.arraymath" in sys.modules:
            return
        # ``None`` in sys.modules makes ``import scipy.linalg...`` raise ImportError, which the
        # probe answers with _HAVE_BLAS = False; the entry is removed right after.
        sys.modules["scipy.linalg"] = None  # type: ignore[assignment]
        try:
            import numba.np.arraymath as arraymath
        finally:
            if sys.modules.get("scipy.linalg", 0) is None:
                del sys.modules["scipy.linalg"]
        try:
            available = importlib.util.find_spec("scipy.linalg") is not None
        except (ImportError, ValueError):
            available = False
        arraymath._HAVE_BLAS = available


def _patch_cache_loader() -> bool:
    """Make numba's cache loader skip the registry refresh; False if numba's code differs."""
    from numba.core import caching
    from numba.core.base import BaseContext
    from numba.core.runtime import rtsys

    cache = getattr(caching, "Cache", None)
    if (cache is None or not hasattr(cache, "_load_overload")
            or not hasattr(cache, "_guard_against_spurious_io_errors")
            or getattr(BaseContext.refresh, "_bogie_lazy", False)):
        return False
    full_refresh = BaseContext.refresh

    def refresh(self):  # the compiler's refresh: arraymath first, without the probe
        _import_arraymath_without_probe()
        full_refresh(self)

    def load_overload(self, sig, target_context):
        # numba's own version refreshes the target first; a cached function needs only the
        # runtime's symbols bound before its object code is loaded.
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    refresh._bogie_lazy = True  # type: ignore[attr-defined]
    BaseContext.refresh = refresh
    cache.load_overload = load_overload
    return True


def start_numba() -> None:
    """Prepare numba for a process that mostly loads cached kernels (idempotent).

    Call it before the first compiled call of the process; afterwards it changes nothing that
    has already been loaded. When numba's internals are not the expected ones, it falls back to
    importing ``numba.np.arraymath`` without the probe at once (the start-up of earlier
    releases).
    """
    global _STARTED
    if _STARTED:
        return
    _STARTED = True
    try:
        patched = _patch_cache_loader()
    except (ImportError, AttributeError):
        patched = False
    if not patched:
        _import_arraymath_without_probe()


def registries_loaded() -> bool:
    """Whether numba's lowering registries are in this process (a compile, or a refresh)."""
    return "numba.np.arraymath" in sys.modules
