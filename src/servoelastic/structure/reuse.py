"""Free-free modes of a structure that differs from an already solved one only in bending.

A study perturbs a few case keys per sample (docs/study.md); most of the modal solution
does not depend on them. What each structure input invalidates:

- ``bending_stiffness`` scaled by one factor ``c`` along the whole table (a study key with
  ``applies = "factor"``): nothing but the bending frequencies, which scale by ``sqrt(c)``.
  The stiffness matrix and the energy operator are ``c`` times the solved ones and the mass
  matrix is unchanged, so the subspace iteration from the same start vectors runs through
  the same subspaces (its convergence test is relative, hence as many passes) and its Ritz
  vectors are the solved ones; the Ritz values are ``c`` times theirs
  (:func:`scaled_bending_modes`). Agrees with a new solve to rounding
  (``tests/unit/test_structure_reuse.py``);
- ``bending_stiffness`` changed otherwise, or ``bending_damping_ratio``: the bending modes
  only; the mesh, the mass properties and the torsion modes are those of the solved
  structure (:func:`bending_only_change`);
- anything else (the mass tables, stations, point masses, propellant, mesh size, the
  torsion tables or damping): everything, with the centre of mass and so the aerodynamics.
"""

from __future__ import annotations

import pickle
from dataclasses import replace

import numpy as np

from servoelastic.structure.modes import ModalResult, free_free_modes
from servoelastic.vehicle import Structure

#: Largest relative spread of ``new / old`` over the stiffness table that still counts as one
#: factor: a table scaled entry by entry by ``c`` (``[v * c for v in table]``) has ratios
#: within one rounding of ``c`` (2.2e-16 relative); 8 ulps leave room for a chained factor.
FACTOR_RTOL = 8 * float(np.finfo(float).eps)


def bending_only_change(old: Structure, new: Structure) -> bool:
    """Whether ``new`` equals ``old`` in everything but ``bending_stiffness`` and
    ``bending_damping_ratio`` (so its mass properties, mesh and torsion modes are
    ``old``'s)."""
    blank = np.zeros(0)
    a = replace(old, bending_stiffness=blank, bending_damping_ratio=0.0)
    b = replace(new, bending_stiffness=blank, bending_damping_ratio=0.0)
    return same_data(a, b)


def stiffness_factor(old: Structure, new: Structure) -> float | None:
    """The factor ``c`` with ``new.bending_stiffness = c * old.bending_stiffness`` entry by
    entry (to :data:`FACTOR_RTOL`) when that is the only difference from ``old`` besides the
    bending damping ratio; ``None`` otherwise."""
    if not bending_only_change(old, new):
        return None
    return _factor(old, new)


def _factor(old: Structure, new: Structure) -> float | None:
    # stiffness_factor once the rest is known to be equal
    a = np.asarray(old.bending_stiffness, dtype=float)
    b = np.asarray(new.bending_stiffness, dtype=float)
    if a.shape != b.shape or a.size == 0 or np.any(a <= 0.0) or np.any(b <= 0.0):
        return None
    ratio = b / a
    c = float(np.median(ratio))
    if np.max(np.abs(ratio - c)) > FACTOR_RTOL * c:
        return None
    return c


def scaled_bending_modes(
    solved: ModalResult, factor: float, bending_damping_ratio: float
) -> ModalResult:
    """``solved`` with its bending stiffness scaled by ``factor``: the bending frequencies
    (rad/s) times ``sqrt(factor)``, every shape, generalised mass and mass property kept,
    the bending damping ratio set to ``bending_damping_ratio``."""
    return replace(
        solved,
        bending_frequency=solved.bending_frequency * np.sqrt(factor),
        bending_damping_ratio=np.full(solved.n_bending, bending_damping_ratio),
    )


def modes_from_solved(
    solved_structure: Structure,
    solved: ModalResult,
    structure: Structure,
    bending_modes: int,
    torsion_modes: int,
) -> tuple[ModalResult, str]:
    """``free_free_modes(structure, bending_modes, torsion_modes)`` reusing ``solved`` (the
    modes of ``solved_structure``) as far as the change allows, and how: ``"scaled"``
    (frequencies scaled for a stiffness factor), ``"bending"`` (the bending modes re-solved,
    the torsion modes kept, for another bending-only change) or ``"solved"`` (a new solve:
    another change, or other mode counts)."""
    same_counts = solved.n_bending == bending_modes and solved.n_torsion == torsion_modes
    if not same_counts or not bending_only_change(solved_structure, structure):
        return free_free_modes(structure, bending_modes, torsion_modes), "solved"
    factor = _factor(solved_structure, structure)
    if factor is not None:
        return scaled_bending_modes(solved, factor, structure.bending_damping_ratio), "scaled"
    bending = free_free_modes(structure, bending_modes, 0)
    kept = replace(
        bending,
        torsion_frequency=solved.torsion_frequency,
        torsion_damping_ratio=solved.torsion_damping_ratio,
        torsion_generalized_inertia=solved.torsion_generalized_inertia,
        torsion_dofs=solved.torsion_dofs,
        torsion_midside_dofs=solved.torsion_midside_dofs,
    )
    return kept, "bending"


def same_data(a: object, b: object) -> bool:
    """Structural equality of frozen data holding arrays (dataclasses, tuples, arrays)."""
    # equal pickles are equal data (50 us against 200 us for the field-by-field walk of a
    # study's structure; a control loop's in a study sample: `python
    # benchmarks/bench_study.py --sample-stages`, "whether yaw mirrors pitch"; a NaN is
    # then equal to itself, as the same input should be); unequal ones may still hold
    # equal data (-0.0 and 0.0, 1 and 1.0), and some data does not pickle: walked
    try:
        if pickle.dumps(a) == pickle.dumps(b):
            return True
    except (TypeError, AttributeError, pickle.PicklingError):
        pass
    return _walked_equal(a, b)


def _walked_equal(a: object, b: object) -> bool:
    """:func:`same_data`, field by field."""
    from dataclasses import fields, is_dataclass

    if is_dataclass(a) and is_dataclass(b) and not isinstance(a, type):
        return type(a) is type(b) and all(
            _walked_equal(getattr(a, f.name), getattr(b, f.name)) for f in fields(a)
        )
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_walked_equal(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


__all__ = [
    "FACTOR_RTOL",
    "bending_only_change",
    "modes_from_solved",
    "same_data",
    "scaled_bending_modes",
    "stiffness_factor",
]
