"""The report's Thrust subsection, from a hand-written ``results.json["propulsion"]``."""

from __future__ import annotations

from servoelastic.report.content import Heading, Paragraph, Table
from servoelastic.report.propulsion_content import propulsion_blocks

PROPULSION = {
    "thrust": 48000.0,
    "nozzle_station": 5.14,
    "follower": False,
    "drag": 1500.0,
    "drag_distribution": "length",
    "gimbals": [{"channels": ["pitch", "yaw"], "station": 5.14}],
    "time": None,
    "curve": None,
    "loaded_modes": [
        {
            "index": 1,
            "unloaded_frequency_hz": 4.487,
            "loaded_frequency_hz": 3.9,
            "loaded_growth_rate_1_s": 0.0,
            "stable": True,
        },
        {
            "index": 2,
            "unloaded_frequency_hz": 12.67,
            "loaded_frequency_hz": 0.0,
            "loaded_growth_rate_1_s": 1.5,
            "stable": False,
        },
    ],
}


def test_no_propulsion_no_section() -> None:
    assert propulsion_blocks({"propulsion": None}) == []
    assert propulsion_blocks({}) == []


def test_thrust_section_states_the_load_and_both_frequencies() -> None:
    """Constant thrust (no curve time), along the axis, drag, a gimbal; a mode that grows
    under thrust is shown with its growth rate."""
    blocks = propulsion_blocks({"propulsion": PROPULSION})
    assert blocks[0] == Heading(3, "Thrust")
    assert isinstance(blocks[1], Paragraph)
    text = blocks[1].text
    assert text.startswith("Thrust 48000 N at station 5.14 m, fixed along the body axis")
    assert "axial drag 1500 N (length)" in text
    assert "Gimballed nozzle: pitch, yaw at 5.14 m." in text
    table = blocks[2]
    assert isinstance(table, Table)
    assert table.rows == (
        ("1", "4.487", "3.9", "stable"),
        ("2", "12.67", "0", "grows at 1.5 1/s"),
    )
