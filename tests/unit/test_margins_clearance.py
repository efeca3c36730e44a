"""The MIL-F-9490D data file, the clearance rows and the margin study's JSON form."""

import json
from dataclasses import replace

import numpy as np
import pytest

from servoelastic.case.requirements import RequirementsSection
from servoelastic.margins.clearance import (
    default_requirements,
    margin_table_document,
    requirement_class,
)
from servoelastic.margins.study import analyse_loop, margin_study
from servoelastic.margins.synthetic import SyntheticPitch, synthetic_pitch_channel
from servoelastic.vehicle import Requirements


def test_data_file_defaults_equal_core_and_case_defaults():
    """The core's Requirements defaults, the case section's defaults and the data file are
    one table (issue 6: the default is MIL-F-9490D's, stored as data)."""
    from_file = default_requirements(4e4, 6e4)
    assert from_file == Requirements(4e4, 6e4)
    section = RequirementsSection(operating_dynamic_pressure=4e4, limit_dynamic_pressure=6e4)
    assert section.to_requirements() == from_file
    assert from_file.stability_factor_on_limit_dynamic_pressure == pytest.approx(1.15**2)


def test_data_file_carries_its_citation():
    """The table says where it comes from and that it is not checked against the text."""
    source = margin_table_document()["source"]
    assert source["document"] == "MIL-F-9490D" and source["paragraph"] == "3.1.3.6"
    assert source["verified_against_primary_text"] is False


@pytest.mark.parametrize(
    ("branch", "hz", "row"),
    [
        ("rigid", 1.0, "rigid"),
        ("rigid", 0.05, "aeroelastic"),
        ("bending-2", 30.0, "aeroelastic"),
        ("torsion-1", 50.0, "aeroelastic"),
        ("pole-1", 1.0, "rigid"),
    ],
)
def test_requirement_class(branch, hz, row):
    """Rigid branches at or above 0.06 Hz take the rigid row; structural ones and anything
    below 0.06 Hz the aeroelastic row."""
    assert requirement_class(branch, hz, 0.06) == row


def test_crossing_is_held_to_the_row_of_its_branch_only():
    """The row follows the branch (the root that goes unstable), never dominant_branch:
    a bending-1 root under a rigid-dominated L is aeroelastic only; a rigid-dominated
    crossing whose root is the loop's sensor root is held to the rigid row."""
    from servoelastic.margins.clearance import requirement_classes
    from servoelastic.margins.margins import GainMargin

    crossing = GainMargin(10.0, 2 * np.pi * 9.0, "bending-1", "rigid")
    assert requirement_classes(crossing, 0.06) == {"aeroelastic"}
    sensor = GainMargin(10.0, 2 * np.pi * 9.0, "sensor", "torsion-1")
    assert requirement_classes(sensor, 0.06) == {"rigid"}
    assert requirement_classes(GainMargin(10.0, 60.0, "rigid", ""), 0.06) == {"rigid"}


def test_clearance_passes_nominal_and_fails_high_gain():
    """The synthetic channel clears at 50/80 kPa at its nominal gain; at 4x the gain it
    is unstable at the stability point and fails."""
    rows = margin_study(
        synthetic_pitch_channel(), np.array([5e4]), default_requirements(5e4, 8e4)
    ).clearance
    assert [r.condition for r in rows] == ["operating"] * 2 + ["limit"] * 2 + ["stability"]
    assert all(r.passed for r in rows)
    assert rows[-1].dynamic_pressure == pytest.approx(1.3225 * 8e4)
    hot = synthetic_pitch_channel(SyntheticPitch(gain=4 * 0.35))
    hot_rows = margin_study(hot, np.array([5e4]), default_requirements(5e4, 8e4)).clearance
    assert not all(r.passed for r in hot_rows)


def test_study_to_dict_is_json_ready():
    """``to_dict`` holds the keys the CLI and report read, with plain JSON types."""
    study = margin_study(synthetic_pitch_channel(), np.linspace(0.0, 1e5, 3))
    data = json.loads(json.dumps(study.to_dict(), allow_nan=True))
    point = data["points"][1]
    for key in (
        "gain_margins",
        "phase_margins",
        "closed_loop_stable",
        "encirclements",
        "open_loop_rhp_poles",
        "dynamic_pressure",
        "modes",
    ):
        assert key in point
    assert set(point["gain_margins"][0]) >= {"db", "frequency_hz", "branch", "direction"}
    assert set(point["phase_margins"][0]) >= {"deg", "frequency_hz", "branch"}
    assert data["cleared"] is None


@pytest.mark.parametrize("qbar", [-1.0, np.nan, np.inf])
def test_bad_dynamic_pressure_is_rejected(qbar):
    """A negative or non-finite dynamic pressure is an error, not a silent result."""
    with pytest.raises(ValueError, match="dynamic pressure"):
        analyse_loop(synthetic_pitch_channel(), qbar)


def test_study_of_channel_without_loop_is_rejected():
    """No loop, no margins: a clear error naming the channel."""
    with pytest.raises(ValueError, match="'pitch' has no control loop"):
        margin_study(replace(synthetic_pitch_channel(), loop=None), np.array([1e4]))


def test_a_condition_on_the_margin_grid_reuses_that_analysis():
    """The operating qbar is a point of the study's grid: its condition is that point's
    analysis itself (not analysed twice), and equals a fresh analysis at the same qbar with
    the same naming grid; the limit qbar, off the grid, is analysed on its own."""
    model = synthetic_pitch_channel()
    grid = np.array([0.0, 2.5e4, 5e4, 7.5e4])
    study = margin_study(model, grid, default_requirements(5e4, 8e4), naming_grid=grid)
    conditions = dict(study.conditions)
    assert conditions["operating"] is study.analyses[2]
    assert all(conditions["limit"] is not a for a in study.analyses)
    fresh = analyse_loop(model, 5e4, naming_grid=grid)
    assert conditions["operating"].to_dict() == fresh.to_dict()
