"""Work the sweep and its refinement share instead of repeating, with the same numbers.

- :func:`servoelastic.stability.crossings.refine` solves each dynamic pressure's
  eigenproblem once (``brentq`` evaluates both bracket ends again, and its root is one of
  its evaluations): counted, and its crossing compared to the bit with the plain
  (unshared) refinement written out here.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from servoelastic.stability import crossings as crossings_module
from servoelastic.stability.crossings import QBAR_RTOL, Crossing, refine
from servoelastic.stability.sign_changes import sign_changes
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.sweep import sweep_roots
from servoelastic.stability.synthetic import hump_model, vehicle_like_model


def _plain_refine(deflation, q, roots, tol, change) -> Crossing:
    """The refinement with every evaluation solved (no shared solves)."""
    a, b = change.start, change.stop
    qa, qb = float(q[a]), float(q[b])
    la, lb = complex(roots[a, change.branch]), complex(roots[b, change.branch])

    def continued(qq: float) -> complex:
        guess = la + (qq - qa) / (qb - qa) * (lb - la)
        values = np.linalg.eigvals(deflation.A0 + qq * deflation.A1)
        return complex(values[np.argmin(np.abs(values - guess))])

    fa, fb = continued(qa).real, continued(qb).real
    if fa == 0.0:
        qc = qa
    elif fb == 0.0:
        qc = qb
    elif np.sign(fa) == np.sign(fb):
        qc = qa
    else:
        qc = float(brentq(lambda x: continued(x).real, qa, qb, xtol=1e-300, rtol=QBAR_RTOL))
    root = continued(qc)
    if abs(root.imag) <= float(np.interp(qc, q, tol)):
        return Crossing("divergence", qc, complex(root.real, 0.0))
    return Crossing("flutter", qc, root)


@pytest.mark.parametrize(
    ("model", "grid"),
    [
        (hump_model(), np.linspace(0.0, 800.0, 41)),
        (vehicle_like_model(), np.linspace(0.0, 2.0e5, 81)),
    ],
)
def test_refine_solves_each_dynamic_pressure_once_with_the_same_crossing(
    model, grid, monkeypatch
) -> None:
    sweep = sweep_roots(model, grid)
    deflation = deflate_structural(model.A0, model.A1)
    changes = [
        c
        for c in sign_changes(sweep.roots, sweep.zero_tolerance, sweep.structural)
        if c.branch < deflation.A0.shape[0]
    ]
    assert changes, "the model must cross the axis on the grid"
    original = np.linalg.eigvals
    for change in changes:
        expected = _plain_refine(deflation, grid, sweep.roots, sweep.zero_tolerance, change)
        solved: list[bytes] = []

        def counting(matrix, solved=solved):
            solved.append(np.asarray(matrix).tobytes())
            return original(matrix)

        monkeypatch.setattr(crossings_module.np.linalg, "eigvals", counting)
        found = refine(deflation, grid, sweep.roots, sweep.zero_tolerance, change)
        monkeypatch.setattr(crossings_module.np.linalg, "eigvals", original)
        assert found == expected  # to the bit
        assert len(solved) == len(set(solved)) >= 2  # each matrix once, both ends included
