"""What a study's worker processes share before their first design (issue 10 item 4).

``-j N`` workers are forked by a fork server (``multiprocessing``'s ``forkserver`` start
method, :func:`bogie_cli.studies.runner.process_context`): a fresh interpreter, started once per
study, that imports this module and then forks one worker per process slot. Importing it does
what every spawned worker used to repeat on its own (about 1 s of CPU each): the evaluator
modules (scenario simulation, sweep, analytic problems, the compiled-kernel module) and numba's
runtime (:func:`bogie_cli.numba_start.start_numba` first, so cached kernels load without the
lowering registries and ``scipy.linalg``). No kernel is loaded or run here: each worker loads
the kernels its designs need from numba's cache, as before.

The fork server has no threads and no open HDF5 files, which is what made plain ``fork`` of the
study's own process unsafe (numba, the progress thread, h5py's library state); the kernels
compiled in it are numba's runtime helpers only.
"""

from __future__ import annotations

from bogie_cli.numba_start import start_numba

start_numba()

from numba.core.registry import cpu_target  # noqa: E402
from numba.core.runtime import rtsys  # noqa: E402

import bogie_cli.engine.simulate  # noqa: E402,F401  the kernels module, not its kernels
import bogie_cli.simulation  # noqa: E402,F401
import bogie_cli.studies.problems  # noqa: E402,F401
import bogie_cli.studies.sweep  # noqa: E402,F401

# Loading a kernel from numba's cache needs only numba's runtime (start_numba skips the
# registries' refresh, 0.3 s, which the compiler does itself if a worker has to compile):
# the runtime's helpers are compiled once here instead of in every worker.
rtsys.initialize(cpu_target.target_context)
