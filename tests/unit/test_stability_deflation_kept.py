"""The structural deflation is kept by the bits of its pencil
(:func:`servoelastic.stability.structural.deflate_structural`): the same matrices give the
same object, computed once; other bits, a copy or a changed matrix never read a kept one;
the kept arrays are read-only copies, never the caller's."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability import structural
from servoelastic.stability.structural import _deflate, deflate_structural
from servoelastic.stability.synthetic import section_model, with_held_integrator


@pytest.fixture
def model():
    structural._KEPT.clear()
    return with_held_integrator(section_model(), feedback=0.3)


def _equal(a, b) -> None:
    for name in ("basis", "A0", "A1", "null_vectors"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_the_same_pencil_is_deflated_once(model, monkeypatch) -> None:
    calls = []
    monkeypatch.setattr(structural, "_deflate", lambda a0, a1: calls.append(1) or _deflate(a0, a1))
    first = deflate_structural(model.A0, model.A1)
    again = deflate_structural(model.A0.copy(), np.asfortranarray(model.A1))
    assert again is first and len(calls) == 1
    assert first.n_structural == 2
    _equal(first, _deflate(np.array(model.A0), np.array(model.A1)))
    # a pencil that differs in one bit, or in the order of its matrices, is deflated anew
    nudged = model.A1.copy()
    nudged[0, 0] = np.nextafter(nudged[0, 0], np.inf)
    assert deflate_structural(model.A0, nudged) is not first
    assert deflate_structural(model.A1, model.A0) is not first
    assert len(calls) == 3


def test_the_kept_arrays_are_read_only_copies(model) -> None:
    B0, B1 = np.eye(2), 2.0 * np.eye(2)
    bare = deflate_structural(B0, B1)
    assert bare.n_structural == 0  # its own deflation, kept as copies of the caller's
    assert B0.flags.writeable and B1.flags.writeable
    assert not bare.A0.flags.writeable and not bare.A1.flags.writeable
    A0 = np.array(model.A0)
    A1 = np.array(model.A1)
    deflation = deflate_structural(A0, A1)
    for array in (deflation.basis, deflation.A0, deflation.A1, deflation.null_vectors):
        assert not array.flags.writeable
    assert A0.flags.writeable and A1.flags.writeable
    before = deflation.A0.copy()
    A0 *= 2.0  # the caller's matrix changes: its deflation is another one
    np.testing.assert_array_equal(deflation.A0, before)
    assert deflate_structural(A0, A1) is not deflation


def test_the_store_is_bounded(model, monkeypatch) -> None:
    monkeypatch.setattr(structural, "KEPT_DEFLATIONS", 2)
    first = deflate_structural(model.A0, model.A1)
    for k in range(2):
        deflate_structural(model.A0 * (k + 2.0), model.A1)
    assert len(structural._KEPT) <= 2
    assert deflate_structural(model.A0, model.A1) is not first  # emptied, computed again
