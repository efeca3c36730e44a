"""Single-line bugs of the fin verdict (servoelastic.job.verdict_fins) and the fin margin
along the trajectory (servoelastic.flight.trajectory_fins): the factor 1.3225 on the limit
dynamic pressure, and the margin qbar_crit / qbar(t).

The fin analysis is the real one (the bundled example's tail fins with a 3.2 mm isotropic
G10-like plate, E = 18.6 GPa, in memory, as tests/cli/test_cli_fins.py); the requirements
and the flight history are built around its onset so that each assertion sits on one side
of the threshold by 1e-6 relative.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import servoelastic
from servoelastic.analysis.fins import analyse_fin_sets
from servoelastic.flight.trajectory_fins import FinSetHistory
from servoelastic.job.verdict_fins import fin_set_verdict
from servoelastic.vehicle import Requirements
from servoelastic.vehicle.fins import FinPlate

G10 = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, damping_ratio=0.02, modes=8, coupled=False)
FACTOR = 1.3225  # the default stability factor on the limit dynamic pressure (1.15^2)


@pytest.fixture(scope="module")
def tail():
    vehicle = servoelastic.load_case().vehicle
    aero = vehicle.aerodynamics
    sets = tuple(replace(fs, plate=G10) for fs in aero.fin_sets)
    vehicle = replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))
    (analysis,) = analyse_fin_sets(vehicle)
    return analysis


def requirements(limit: float) -> Requirements:
    return Requirements(operating_dynamic_pressure=0.5 * limit, limit_dynamic_pressure=limit)


def test_the_default_factor_is_1_3225(tail) -> None:
    assert requirements(8e4).stability_factor_on_limit_dynamic_pressure == FACTOR


def test_the_factor_multiplies_the_limit(tail) -> None:
    """Onset q_f: a limit just above q_f / 1.3225 fails, just below passes. Dropping the
    factor (onset against the limit alone) or dividing by it passes both."""
    q_f = tail.flutter.flutter_dynamic_pressure
    failing = fin_set_verdict(tail, requirements(q_f / FACTOR * (1 + 1e-6)))
    passing = fin_set_verdict(tail, requirements(q_f / FACTOR * (1 - 1e-6)))
    assert failing.passed is False and passing.passed is True
    (reason,) = failing.reasons
    assert reason.startswith(
        f"fin set 'tail': isolated flutter at {q_f / 1e3:.4g} kPa (tail-bending-1"
    )
    assert "1.3225 x the limit" in reason
    assert failing.ratio(q_f) == pytest.approx(FACTOR, rel=2e-6)


def _history(qbar: list[float], flutter: list[float | None], divergence: list[float | None]):
    n = len(qbar)
    return FinSetHistory(
        name="tail",
        time=np.arange(n, dtype=float),
        dynamic_pressure=np.asarray(qbar, dtype=float),
        analysed=(True,) * n,
        flutter_dynamic_pressure=tuple(flutter),
        flutter_frequency_hz=(30.0,) * n,
        flutter_branch=("tail-bending-1",) * n,
        divergence_dynamic_pressure=tuple(divergence),
        divergence_branch=("tail-torsion-1",) * n,
        tn4197_flutter_mach=(1.0,) * n,
        tn4197_flutter_speed=(300.0,) * n,
    )


def test_the_margin_is_the_lower_onset_over_the_flight_dynamic_pressure() -> None:
    """qbar_crit / qbar(t), qbar_crit the lower of flutter and divergence: inverting the
    ratio, or taking the flutter onset when divergence is lower, changes these numbers."""
    history = _history([5e4, 1e5, 2e4], [2e5, 1.5e5, None], [None, 1.2e5, None])
    assert history.margin == [4.0, 1.2, None]
    assert history.smallest_margin() == (1.2, 1.0, "tail-torsion-1 divergence")


def test_a_trajectory_margin_at_the_factor_fails_naming_the_fin_set_and_time(tail) -> None:
    """A margin just below 1.3225 at t = 1 s fails; just above passes (limit set low so the
    fixed condition passes)."""
    low = requirements(1.0)
    for margin, passed in ((FACTOR * (1 - 1e-6), False), (FACTOR * (1 + 1e-6), True)):
        history = _history([5e4, 1e5], [5e5, margin * 1e5], [None, None])
        judged = fin_set_verdict(tail, low, history)
        assert judged.passed is passed
        assert judged.trajectory_min_margin == pytest.approx(margin, rel=1e-12)
        if not passed:
            (reason,) = judged.reasons
            assert reason.startswith("fin set 'tail': along the trajectory, margin")
            assert "at t = 1 s (tail-bending-1 flutter)" in reason


def test_not_analysed_is_not_judged(tail) -> None:
    """A fin set with no method at the flight's Mach: passed None and a note, not True."""
    still = replace(tail, flutter=replace(tail.flutter, analysed=False, flutter=None))
    judged = fin_set_verdict(still, requirements(8e4))
    assert judged.passed is None and judged.reasons == ()
    assert judged.notes and "not analysed" in judged.notes[0]


def test_an_unconverged_envelope_onset_is_judged_and_said_near(tail) -> None:
    """A fin set's lowest envelope onset whose fixed point did not converge is judged where
    it stopped, and the reason says so; a converged one reads as exact."""
    from servoelastic.flight.envelope import Envelope, EnvelopeMach, MatchedCrossing, MatchedPoint

    onset = MatchedCrossing(
        kind="flutter",
        onset=True,
        dynamic_pressure=2e4,
        frequency_hz=90.0,
        branch="tail-bending-1",
        point=MatchedPoint(altitude=2e4, speed=700.0, below_sea_level=False, above_model_top=False),
        iterations=1,
        converged=False,
    )

    def reasons(crossing: MatchedCrossing) -> tuple[str, ...]:
        point = EnvelopeMach(
            mach=2.4,
            aero=None,  # type: ignore[arg-type]  # not read by the verdict
            dynamic_pressure=np.array([0.0, 1e5]),
            channels={},
            fins={"tail": (crossing,)},
        )
        low = requirements(1e5)
        return tuple(
            r
            for r in fin_set_verdict(tail, low, None, Envelope(points=(point,))).reasons
            if "envelope" in r
        )

    (stopped,) = reasons(onset)
    assert stopped.startswith(
        "fin set 'tail': envelope flutter of tail-bending-1 at Mach 2.4, near 20 kPa"
    )
    assert stopped.endswith("; its fixed point did not converge")
    (exact,) = reasons(replace(onset, converged=True))
    assert ", 20 kPa" in exact and "near" not in exact and "converge" not in exact
