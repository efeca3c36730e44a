"""``stability.blas.one_thread`` limits every BLAS to one thread, as ``threadpool_limits(1)``.

It keeps one threadpoolctl controller instead of making one per call; the limit must still
reach numpy's and scipy's OpenBLAS both, and the previous counts must come back on exit.
"""

from __future__ import annotations

import json
import subprocess
import sys

from threadpoolctl import threadpool_info, threadpool_limits

from servoelastic.stability.blas import one_thread


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_one_thread_inside_and_restored_after() -> None:
    with threadpool_limits(2):  # a known count before, other than 1
        before = _blas_threads()
        assert before and all(t == 2 for t in before), before
        with one_thread():
            inside = _blas_threads()
            with one_thread():  # nested: still one, and the outer one still holds after
                pass
            after_nested = _blas_threads()
        assert _blas_threads() == before
    assert len(inside) == len(before) and all(t == 1 for t in inside), inside
    assert all(t == 1 for t in after_nested), after_nested


SCRIPT = """
import json
from servoelastic.stability.blas import one_thread
from threadpoolctl import threadpool_info, threadpool_limits
with threadpool_limits(2):
    with one_thread():
        print(json.dumps([(i["filepath"], i["num_threads"]) for i in threadpool_info()
                          if i["user_api"] == "blas"]))
"""


def test_scipy_and_numpy_blas_both_limited_in_a_fresh_process() -> None:
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True
    )
    libraries = json.loads(done.stdout)
    assert len(libraries) >= 2, libraries  # numpy's OpenBLAS and scipy's own
    assert all(threads == 1 for _, threads in libraries), libraries
