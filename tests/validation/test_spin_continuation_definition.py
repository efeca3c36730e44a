"""The continuations that name the spinning example's margin rows start from the root of
their definition: every row's whole fine path tracked.

A margin row is named after the nominal root that its gain or phase continuation starts
from (``crossing_roots``). The definition is the row's whole lattice, ``t`` from 0 to the
row's margin in equal steps of at most 0.3 dB or 2 deg, every root tracked by the sweep's
tracker (``continuation._fine_root``; computed here from the tracker alone). The study
computes it the cheap way (``continuation.continued_roots``): one shared path per loop
and direction on part of the farthest row's lattice, checked by the chain of nearest
roots (``nearest_chain``), refined at its unclear steps, a row left unclear falling back
to its lattice, a phase lead continued as the conjugate of a lag (``mirrored``).
Independent model: the definition itself, row by row, without cache. Both starts are
eigenvalues of the same nominal matrix (``t = 0``), so they are compared
exactly (no tolerance), and so are the names the rows get (``name_crossings`` against the
same with every continuation replaced by the definition). The case is the bundled example
spinning at 20 rad/s (the coupled ``pitch_yaw`` channel, 32 states, whose whirls lie
close: paths are refined and some rows fall back), at dynamic pressures where phase paths
are refined (270 kPa), where gain rows fall back to the lattice (450, 480 kPa) and where
near-zero-frequency gain rows sit among coincident roots (510 kPa).
"""

from __future__ import annotations

import numpy as np
import pytest

QBARS = (2.7e5, 4.5e5, 4.8e5, 5.1e5)


@pytest.fixture(scope="module")
def spinning():
    from servoelastic.analysis.channel import NAMING_POINTS
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models
    from servoelastic.margins.nominal_naming import NominalRoots
    from servoelastic.stability.sweep import thinned_grid

    vehicle = load_case(None, ["flight.roll_rate=20"])
    assert vehicle.analysis.dynamic_pressure is not None
    model = build_loop_models(vehicle)["pitch_yaw"]
    naming = thinned_grid(vehicle.analysis.dynamic_pressure.values(), NAMING_POINTS)
    return model, naming, NominalRoots.on_grid(model, naming)


def _definition(loop, factor_of, spans, step, omegas, solved=None, mirrored=False):
    """Each row's start on its own fine path, every root tracked (``solved`` and
    ``mirrored`` unused: a lead's lattice is solved at its own, negative, ``t``)."""
    from servoelastic.margins.continuation import tracked_roots

    out = []
    for span, omega in zip(spans, omegas, strict=True):
        fine = max(int(np.ceil(abs(span) / step)), 2) + 1
        tracked = tracked_roots(loop, factor_of(np.linspace(0.0, span, fine)))
        out.append(complex(tracked[0, int(np.argmin(np.abs(tracked[-1] - 1j * omega)))]))
    return out


@pytest.mark.parametrize("q", QBARS)
def test_every_row_starts_from_its_definitions_root(spinning, q):
    from servoelastic.margins import continuation
    from servoelastic.margins import crossing_roots as cr
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins

    model, _, _ = spinning
    loop = open_loop(model, q)
    margins = loop_margins(loop, label=False)
    rows = leads = 0
    for factor_of, step, pairs in (
        (cr._gain_factors, cr.GAIN_STEP_DB, [(g.db, g.frequency) for g in margins.gain_margins]),
        (
            cr._phase_factors,
            cr.PHASE_STEP_DEG,
            [(p.deg, p.frequency) for p in margins.phase_margins],
        ),
    ):
        spans, omegas = [s for s, _ in pairs], [w for _, w in pairs]
        # the phase rows as the study continues them: a lead (t < 0) as the mirror of a lag
        mirrored = factor_of is cr._phase_factors
        cheap = continuation.continued_roots(loop, factor_of, spans, step, omegas, None, mirrored)
        assert cheap == _definition(loop, factor_of, spans, step, omegas), (q, pairs)
        rows += len(pairs)
        leads += sum(mirrored and s < 0.0 for s in spans)
    assert rows >= 4 and leads >= 1


def test_the_rows_names_are_the_definitions(spinning, monkeypatch):
    from servoelastic.margins import crossing_roots as cr
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins

    model, naming, nominal = spinning
    cheap, defined = [], []
    for q in QBARS:
        loop = open_loop(model, q)
        margins = loop_margins(loop, label=False)
        cheap.append(cr.name_crossings(model, loop, margins, naming, nominal))
    monkeypatch.setattr(cr, "continued_roots", _definition)
    for q in QBARS:
        loop = open_loop(model, q)
        margins = loop_margins(loop, label=False)
        defined.append(cr.name_crossings(model, loop, margins, naming, nominal))
    names = [[r.branch for r in (*m.gain_margins, *m.phase_margins)] for m in cheap]
    assert names == [[r.branch for r in (*m.gain_margins, *m.phase_margins)] for m in defined]
    # many rows and names, so that a constant name could not pass
    assert sum(map(len, names)) >= 30 and len({n for row in names for n in row}) >= 4
