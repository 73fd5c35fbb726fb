"""``bogie_cli.numba_start``: numba starts without ``scipy.linalg`` and behaves as before.

Each check runs in a fresh interpreter (the trick only acts before numba's first compiled call
of a process). Not a physics model: the reference is numba's own behaviour without the trick
(``_HAVE_BLAS`` as its probe sets it, BLAS-backed ``np.dot`` equal to numpy's).
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(code: str) -> str:
    environment = {**os.environ, "NUMBA_CACHE_DIR": os.environ.get(
        "NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))}
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, text=True,
                          capture_output=True, env=environment, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_compiled_call_without_scipy_linalg_and_blas_probe_as_numba_sets_it():
    # The probe's value in a plain process is the reference: the trick must give the same.
    plain = _run("""
        import numba.np.arraymath as m
        print(m._HAVE_BLAS)
    """)
    out = _run("""
        import sys
        import numba
        import numpy as np
        from bogie_cli.numba_start import start_numba

        start_numba()

        @numba.njit
        def total(x):
            s = 0.0
            for v in x:
                s += v
            return s

        assert total(np.arange(4.0)) == 6.0
        import numba.np.arraymath as m
        print(m._HAVE_BLAS, "scipy.linalg" in sys.modules)
    """)
    assert out == f"{plain} False"


@pytest.mark.slow  # compiles np.dot and np.correlate from scratch (about 10 s here)
def test_blas_functions_still_compile_and_import_scipy_linalg_on_demand():
    # np.dot and np.correlate (the probe's one reader) after the trick: numba imports
    # scipy.linalg when it types them, and the results equal numpy's (exact for these
    # integer-valued float64 inputs: every product and partial sum is exactly representable).
    out = _run("""
        import sys
        import numba
        import numpy as np
        from bogie_cli.numba_start import start_numba

        start_numba()

        @numba.njit
        def both(a, b):
            return np.dot(a, b), np.correlate(a, b)

        a = np.arange(1.0, 7.0)
        b = np.arange(2.0, 8.0)
        dot, corr = both(a, b)
        assert dot == np.dot(a, b)
        assert np.array_equal(corr, np.correlate(a, b))
        print("scipy.linalg" in sys.modules)
    """)
    assert out == "True"


def test_cached_kernels_load_without_the_registries_and_a_later_compile_loads_them():
    # A kernel from the on-disk cache runs with numba's lowering registries never imported
    # (the 0.33 s start-up skipped); its results equal the uncompiled Python function's
    # (exact: integer arithmetic). A function compiled afterwards in the same process gets the
    # full registries from the compiler's own refresh, still without scipy.linalg.
    out = _run("""
        import sys
        import numba
        import numpy as np
        from bogie_cli.numba_start import registries_loaded, start_numba

        start_numba()
        from bogie_cli.engine import kernels

        sizes = (9, 26, 14)
        got = kernels.work_size(*sizes)
        assert got == kernels.work_size.py_func(*sizes), got
        hits = sum(kernels.work_size.stats.cache_hits.values())
        loaded_after_cache = registries_loaded()

        @numba.njit
        def scaled(x):
            return 2.0 * x.sum()

        assert scaled(np.arange(4.0)) == 12.0
        print(hits, loaded_after_cache, registries_loaded(), "scipy.linalg" in sys.modules)
    """)
    hits, after_cache, after_compile, linalg = out.split()
    if hits == "0":
        pytest.skip("kernels.work_size was not in the numba cache (compiled here instead)")
    assert (after_cache, after_compile, linalg) == ("False", "True", "False")
