"""Study processes keep freed memory between evaluations (runner.tune_allocator).

Reference: glibc's documented malloc behaviour (mallopt(3)): with the dynamic thresholds a
freed block at the top of the heap above the trim threshold is returned to the system, so
the next allocation of the same size faults its pages in again (one minor fault per 4 kB
page); with M_TRIM_THRESHOLD and M_MMAP_THRESHOLD raised it is reused. The check counts minor
page faults (getrusage) of a loop that allocates and writes eight 4 MB arrays and frees them
(as a run's histories), five times, in fresh interpreters with the tuning on (after one
run_job, as in every study process) and off (BOGIE_MALLOC=default): 32 MB is 8192 pages, so
the untuned loop faults at least 4 x 2048 times after its first pass (about half of its pages,
4079 per pass measured: the trim keeps up to twice the largest block; a quarter is asserted)
and the tuned one fewer than 1000 (a margin for the interpreter's own allocations). Linux
with glibc only.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

_LOOP = """
import json, resource
import numpy as np
from bogie_cli.studies.runner import EvaluatorSpec, Job, run_job, tune_allocator
run_job(Job(EvaluatorSpec.problem("zdt1"), {f"x{i + 1}": 0.5 for i in range(30)}))
def one_pass():
    blocks = [np.ones(512 * 1024) for _ in range(8)]  # 8 x 4 MB, like a run's histories
    del blocks
one_pass()  # the first pass faults its pages in either way
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(4):
    one_pass()
after = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
print(json.dumps({"faults": after - before, "tuned": tune_allocator()}))
"""


def _faults(environment: dict[str, str]) -> dict:
    result = subprocess.run([sys.executable, "-c", _LOOP], capture_output=True, text=True,
                            env=environment, timeout=120, check=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc mallopt (Linux)")
def test_study_process_reuses_freed_memory():
    environment = {key: value for key, value in os.environ.items()
                   if not key.startswith("MALLOC_")}
    environment.pop("BOGIE_MALLOC", None)
    tuned = _faults(environment)
    if not tuned["tuned"]:
        pytest.skip("mallopt is not available (not glibc)")
    default = _faults({**environment, "BOGIE_MALLOC": "default"})
    assert default["tuned"] is False
    assert default["faults"] >= 4 * 2048, default
    assert tuned["faults"] < 1000, tuned
