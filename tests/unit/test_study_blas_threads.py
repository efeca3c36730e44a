"""A study worker runs one BLAS thread in every OpenBLAS the core uses, scipy's included.

threadpoolctl limits only the libraries loaded when the limit is set; scipy ships its own
OpenBLAS, loaded on the first ``import scipy.linalg``. Checked in a fresh interpreter, where
scipy is not imported yet (in this test process it already is).
"""

from __future__ import annotations

import json
import subprocess
import sys

SCRIPT = """
import json, sys
from servoelastic.study.evaluate import one_blas_thread
assert "scipy.linalg" not in sys.modules, "the check needs scipy not imported yet"
limit = one_blas_thread()
import scipy.linalg
from threadpoolctl import threadpool_info
print(json.dumps([(i["filepath"], i["num_threads"]) for i in threadpool_info()
                  if i["user_api"] == "blas"]))
"""


def test_scipy_and_numpy_blas_limited_to_one_thread() -> None:
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True
    )
    libraries = json.loads(done.stdout)
    assert len(libraries) >= 2, libraries  # numpy's OpenBLAS and scipy's own
    assert all(threads == 1 for _, threads in libraries), libraries
