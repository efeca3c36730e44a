"""The tracker's composition of step matches into a branch order (log-depth scan).

Independent model: the plain loop ``order[k+1] = M_k[order[k]]`` (and, after a previous
order, ``M_k[inverse_k[order[k]]]``) on random permutations; integer results, compared
exactly. A wrong scan offset or a composition in the wrong order fails on any grid of more
than two steps.
"""

import numpy as np
import pytest

from servoelastic.stability.tracking import _compose


def _loop(match, previous):
    nb, steps, n = match.shape
    order = np.empty((nb, steps + 1, n), dtype=np.intp)
    order[:, 0] = np.arange(n) if previous is None else previous[:, 0]
    inverse = None if previous is None else np.argsort(previous, axis=-1)
    for b in range(nb):
        for k in range(steps):
            where = order[b, k] if inverse is None else inverse[b, k, order[b, k]]
            order[b, k + 1] = match[b, k, where]
    return order


@pytest.mark.parametrize("shape", [(1, 400, 18), (3, 7, 5), (2, 1, 4), (4, 129, 12), (1, 0, 3)])
def test_scan_equals_the_loop(shape):
    rng = np.random.default_rng(sum(shape))
    nb, steps, n = shape
    match = np.argsort(rng.random((nb, steps, n)), axis=-1)
    previous = np.argsort(rng.random((nb, steps + 1, n)), axis=-1)
    assert np.array_equal(_compose(match, None), _loop(match, None))
    assert np.array_equal(_compose(match, previous), _loop(match, previous))
