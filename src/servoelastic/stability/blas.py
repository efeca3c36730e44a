"""One BLAS thread for the many small dense problems of a sweep, cheaply.

``threadpoolctl.threadpool_limits(1)`` builds a new ``ThreadpoolController`` on every call,
which walks every shared library loaded in the process to find the BLAS and OpenMP pools:
about 1.3-1.5 ms in a run's process (after the pipeline has loaded its libraries), against
0.02 ms for ``limit`` on a controller made once; a sweep, a crossing search and a margin
study each set the limit, the spinning case's run 71 times (``python
benchmarks/bench_blas_limit.py --set flight.roll_rate=20`` prints all three figures).
:func:`one_thread` keeps one controller, made after numpy's and scipy's BLAS are loaded
(scipy ships its own OpenBLAS, loaded with ``scipy.linalg``; a controller sees only the
libraries loaded when it is made).
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from functools import cache
from typing import Any, cast

import numpy as np
import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS before the controller is made)
from threadpoolctl import ThreadpoolController

__all__ = ["one_thread"]


@cache
def _controller() -> ThreadpoolController:
    np.linalg.eigvals(np.eye(2))  # numpy's BLAS/LAPACK loaded (it is, with numpy)
    return ThreadpoolController()


def one_thread() -> AbstractContextManager[Any]:
    """A context manager: every BLAS and OpenMP pool at one thread inside, the previous
    counts restored on exit (as ``threadpool_limits(1)``)."""
    return cast(AbstractContextManager[Any], _controller().limit(limits=1))
