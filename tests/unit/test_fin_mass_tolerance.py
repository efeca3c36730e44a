"""The coupled mass matrix's definiteness check (``model/fin_coupling.py``,
:func:`check_mass_coupling`) on a one-motion, one-mode case whose Schur complement is known in
closed form: with the body's ``D = d`` and the fin's ``G = g``, ``m``, ``n_p``, the scaled
participation ``n_p g^2 / (m d)`` is the one eigenvalue ``lambda``, and the mass matrix is
refused when ``1 - lambda`` is at most :data:`SCHUR_TOLERANCE` (1e-6) (docs/theory.md,
"Flexible fins coupled with the body", "Inertia")."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.model.fin_coupling import (
    SCHUR_TOLERANCE,
    BodyRows,
    FinTerms,
    IndefiniteFinMass,
    check_mass_coupling,
)


def _body(*d: float) -> BodyRows:
    k = len(d)
    return BodyRows(
        cols=tuple(range(k)),
        mult=np.ones(k),
        scale=np.array(d),
        extra=np.zeros((k, k)),
        elastic=(),
        elastic_states=(),
        names=("roll", "heave")[:k],
        units=("kg m^2", "kg")[:k],
    )


def _fin(ratio: float, d: float, where: str, g: tuple[float, ...] = (1.0,)) -> FinTerms:
    """One fin mode whose scaled participation is ``ratio`` along the first motion:
    ``n_p g^2 / (m d)``; ``g`` the shape of ``G`` over the motions."""
    mass, weight = 0.5, 4.0
    shape = np.array(g) / g[0]
    inertia = np.sqrt(ratio * mass * d / weight) * shape
    zero = np.zeros((1, shape.size))
    return FinTerms(
        name="fin-1",
        kinds=("bending-1",),
        mass=np.array([mass]),
        omega=np.array([100.0]),
        damping_ratio=0.01,
        weight=weight,
        inertia=inertia[None, :],
        lift=zero.T,
        lift_rate=zero.T,
        carried=np.zeros((1, shape.size)),
        stiffness=np.zeros((1, 1)),
        damping=np.zeros((1, 1)),
        control=np.zeros(1),
        control_static=np.zeros(1),
        control_body=np.zeros(shape.size),
        where=where,
    )


def test_the_tolerance_is_one_in_a_million() -> None:
    """Accepted at ``1 - lambda = 1.5e-6``, refused at ``0.5e-6``: the bound lies between
    (a doubled or halved tolerance moves it out of that interval)."""
    assert SCHUR_TOLERANCE == 1.0e-6
    d = 2.0
    check_mass_coupling("roll", _body(d), (_fin(1.0 - 1.5e-6, d, "aerodynamics.fin_set[0]"),))
    with pytest.raises(IndefiniteFinMass):
        check_mass_coupling("roll", _body(d), (_fin(1.0 - 0.5e-6, d, "aerodynamics.fin_set[0]"),))


@pytest.mark.parametrize(
    ("where", "index"), [("aerodynamics.fin_set[3]", 3), ("aerodynamics.fin_set", -1)]
)
def test_the_refusal_names_the_fin_set_and_its_index(where: str, index: int) -> None:
    """The refusal's message names the set's case path, the channel and the motion with its
    unit; its ``index`` is the set's place among ``[[aerodynamics.fin_set]]``, -1 when the
    path has none."""
    d = 2.0
    with pytest.raises(IndefiniteFinMass) as caught:
        check_mass_coupling("roll", _body(d), (_fin(1.2, d, where),))
    error = caught.value
    assert error.index == index
    assert error.head.startswith(f"{where}.plate.coupled = true: in the roll channel")
    assert "kg m^2" in error.head and "led by roll" in error.head
    assert error.advice == f", or set {where}.plate.coupled = false"
    # the plates' inertia along the failing motion is n_p g^2 / m = 1.2 d, the body's d
    assert "inertia 2.4 kg m^2 reaches the body's 2 kg m^2" in error.head


def test_the_failing_motion_of_two_is_named_with_its_inertias() -> None:
    """Two motions, ``D = (2, 8)`` and ``G`` along ``(1, 1)``: the participation is of rank
    one, its eigenvector along ``G_k / sqrt(D_k)``, led by the first motion; with that one's
    acceleration 1 the motion is ``G_k / D_k`` over the first's, ``(1, 0.25)``, the body's
    inertia along it ``2 + 8 * 0.25^2 = 2.5`` and the plates' ``n_p (G . motion)^2 / m``:
    with ``n_p G_1^2 / m = 1.2 / 0.625`` (the eigenvalue ``n_p/m sum G_k^2/D_k``, ``G_k``
    all ``G_1``, at 1.2), ``1.92 * 1.25^2 = 3``."""
    ratio = 1.2 * 0.5 / 0.625  # n_p G_1^2 / (m D_1), so that the eigenvalue is 1.2
    with pytest.raises(IndefiniteFinMass) as caught:
        check_mass_coupling(
            "pitch", _body(2.0, 8.0), (_fin(ratio, 2.0, "aerodynamics.fin_set[1]", (1.0, 1.0)),)
        )
    head = caught.value.head
    assert "inertia 3 kg m^2 reaches the body's 2.5 kg m^2 (in the motion led by roll)" in head
