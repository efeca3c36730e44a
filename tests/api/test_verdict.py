"""The verdict (servoelastic.job.verdict) on the bundled example and with the README's notch.

Regression values (``servoelastic run`` on the bundled example, printed by the docs'
worked example): without the notch the pitch aeroelastic margin rows fail at 60 kPa
(operating) and 80 kPa (limit), so the vehicle fails; with the notch at first bending
they pass (tests/cli/test_cli_run_notch.py). The ratio checks are exact identities.
"""

from __future__ import annotations

from typing import Any

import pytest

import servoelastic

FAST: dict[str, Any] = {"analysis.gain_sweep": {"channel": "pitch", "values": [0.025]}}
NOTCH = [{"numerator": [1.0, 5.6386, 794.83], "denominator": [1.0, 28.193, 794.83]}]


@pytest.fixture(scope="module")
def baseline() -> servoelastic.Result:
    return servoelastic.run(servoelastic.load_case(overrides=FAST))


def test_bundled_example_fails_on_the_aeroelastic_rows(baseline) -> None:
    """Regression: FAIL, the failing rows are pitch's (and mirrored yaw's) operating and
    limit aeroelastic rows at 60 and 80 kPa; roll passes."""
    verdict = baseline.verdict
    assert verdict.passed is False
    pitch = verdict["pitch"]
    assert pitch.passed is False
    rows = [(r.condition, r.requirement, r.dynamic_pressure) for r in pitch.failing_rows]
    assert rows == [("operating", "aeroelastic", 60e3), ("limit", "aeroelastic", 80e3)]
    assert verdict["yaw"].mirrored_from == "pitch" and verdict["yaw"].passed is False
    assert verdict["roll"].passed is True and verdict["roll"].reasons == ()
    data = baseline.to_dict()["verdict"]
    assert data["pass"] is False
    assert len(data["channels"]["pitch"]["failing_margin_rows"]) == 2


def test_flutter_ratio_is_the_lowest_onset_over_the_limit(baseline) -> None:
    """The verdict's flutter and divergence figures are the lowest onsets of the
    instabilities list, divided by requirements.limit_dynamic_pressure; the required
    ratio is the case's stability factor (1.3225 by default)."""
    limit = baseline.vehicle.requirements.limit_dynamic_pressure
    for name, channel in baseline.channels.items():
        item = baseline.verdict[name]
        for kind in ("flutter", "divergence"):
            onsets = [i for i in channel.instabilities if i.kind == kind and i.onset]
            lowest = min((i.dynamic_pressure for i in onsets), default=None)
            assert getattr(item, f"{kind}_dynamic_pressure") == lowest
            ratio = getattr(item, f"{kind}_ratio")
            assert ratio == (None if lowest is None else pytest.approx(lowest / limit))
        assert item.required_ratio == 1.3225


def test_an_onset_below_the_required_ratio_fails() -> None:
    """Raising the stability factor above the flutter ratio (1.35) fails pitch on flutter
    too, with the reason naming the branch."""
    case = servoelastic.load_case(
        overrides={**FAST, "requirements.stability_factor_on_limit_dynamic_pressure": 1.5}
    )
    pitch = servoelastic.run(case).verdict["pitch"]
    assert any(r.startswith("flutter onset of bending-1") for r in pitch.reasons)


def test_notch_passes() -> None:
    """Regression: with the notch every row passes and the vehicle passes."""
    case = servoelastic.load_case(overrides={**FAST, "control.pitch.compensator": NOTCH})
    verdict = servoelastic.run(case).verdict
    assert verdict.passed is True
    assert all(item.failing_rows == () for item in verdict.channels)


def test_an_envelope_onset_below_the_required_ratio_fails(baseline) -> None:
    """With a matched-point envelope the verdict judges every Mach: an envelope flutter
    onset at 0.5 x limit (constructed, at Mach 3) fails pitch with a reason naming the
    Mach and branch, while the same run without that crossing keeps pitch's own reasons
    only. The lowest envelope onset is reported per channel with its Mach number."""
    from dataclasses import replace

    from servoelastic.flight.envelope import Envelope, EnvelopeMach, MatchedCrossing, MatchedPoint
    from servoelastic.job.verdict import verdict

    run = baseline.pipeline
    limit = run.vehicle.requirements.limit_dynamic_pressure
    low = MatchedCrossing(
        kind="flutter",
        onset=True,
        dynamic_pressure=0.5 * limit,
        frequency_hz=5.0,
        branch="bending-1",
        point=MatchedPoint(
            altitude=25e3, speed=900.0, below_sea_level=False, above_model_top=False
        ),
        iterations=1,
        converged=True,
    )
    high = replace(low, dynamic_pressure=3.0 * limit)
    envelope = Envelope(
        points=(
            EnvelopeMach(
                mach=3.0,
                aero=run.aero,
                dynamic_pressure=run.dynamic_pressure,
                channels={"pitch": (low,)},
                warnings=("fin panels outside their range",),
            ),
            EnvelopeMach(
                mach=4.0,
                aero=run.aero,
                dynamic_pressure=run.dynamic_pressure,
                channels={"pitch": (high,)},
            ),
        )
    )
    judged = verdict(replace(run, envelope=envelope))["pitch"]
    assert judged.envelope_flutter == low and judged.envelope_flutter_mach == 3.0
    assert any(
        r.startswith("envelope: flutter onset of bending-1 at Mach 3") for r in judged.reasons
    )
    assert not any("did not converge" in r for r in judged.reasons)
    # an unconverged fixed point is judged where it stopped, and said to be near
    stopped = replace(envelope.points[0], channels={"pitch": (replace(low, converged=False),)})
    near = verdict(replace(run, envelope=replace(envelope, points=(stopped,))))["pitch"]
    assert any(
        r.startswith("envelope: flutter onset of bending-1 at Mach 3, near ")
        and r.endswith("; its fixed point did not converge")
        for r in near.reasons
    ), near.reasons
    clean = verdict(replace(run, envelope=replace(envelope, points=envelope.points[1:])))["pitch"]
    assert clean.envelope_flutter == high
    assert not any(r.startswith("envelope:") for r in clean.reasons)
    whole = verdict(replace(run, envelope=envelope))
    assert whole["roll"].envelope_flutter is None
    assert "envelope at Mach 3: fin panels outside their range" in whole.warnings
