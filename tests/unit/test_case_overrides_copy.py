"""``case.load.apply_overrides`` copies only the path it writes, and never the document.

A study applies each sample's overrides to one stored document (``study.evaluate``), so a
write that reached the document would leak one sample's value into every later sample.
"""

from __future__ import annotations

import copy

import pytest

from servoelastic.case.load import apply_overrides, bundled_case_path, read_toml
from servoelastic.errors import CaseError


def _document() -> dict:
    return {
        "control": {"pitch": {"gain": 0.02, "actuator": {"bandwidth": 100.0}}},
        "structure": {"bending_stiffness": [1.0, 2.0, 3.0]},
        "aerodynamics": {"fin_set": [{"span": 0.1}, {"span": 0.2}]},
    }


def test_the_document_is_never_changed() -> None:
    document = _document()
    before = copy.deepcopy(document)
    out = apply_overrides(
        document,
        [
            "control.pitch.gain=0.05",
            "control.pitch.actuator.bandwidth=80.0",
            "structure.bending_stiffness=[4.0, 5.0, 6.0]",
            "aerodynamics.fin_set.1.span=0.3",
            "flight.mach=2.0",  # a table the document does not have
        ],
    )
    assert document == before
    assert out["control"]["pitch"]["gain"] == 0.05
    assert out["control"]["pitch"]["actuator"]["bandwidth"] == 80.0
    assert out["structure"]["bending_stiffness"] == [4.0, 5.0, 6.0]
    assert out["aerodynamics"]["fin_set"][1]["span"] == 0.3
    assert out["aerodynamics"]["fin_set"][0]["span"] == 0.1
    assert out["flight"] == {"mach": 2.0}


def test_two_overrides_in_one_table_both_hold() -> None:
    # the second override must write into the copy the first one made, not a new copy of
    # the document's table (which would drop the first)
    out = apply_overrides(_document(), ["control.pitch.gain=0.05", "control.pitch.mode='x'"])
    assert out["control"]["pitch"]["gain"] == 0.05
    assert out["control"]["pitch"]["mode"] == "x"
    assert out["control"]["pitch"]["actuator"] == {"bandwidth": 100.0}


def test_an_entry_of_an_array_of_tables_copies_the_array() -> None:
    document = _document()
    out = apply_overrides(document, ["aerodynamics.fin_set.0.span=0.5"])
    assert out["aerodynamics"]["fin_set"] is not document["aerodynamics"]["fin_set"]
    assert document["aerodynamics"]["fin_set"][0]["span"] == 0.1
    # the entry not on the path is shared, the schema only reads it
    assert out["aerodynamics"]["fin_set"][1] is document["aerodynamics"]["fin_set"][1]


def test_the_bundled_case_equals_a_deep_copy_with_the_override() -> None:
    document = read_toml(bundled_case_path())
    expected = copy.deepcopy(document)
    expected["control"]["pitch"]["gain"] = 0.031
    assert apply_overrides(document, ["control.pitch.gain=0.031"]) == expected
    assert document != expected


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("control.pitch.gain.x.y=1", "control.pitch.gain.x is not a table"),
        ("aerodynamics.fin_set.5.span=1", "aerodynamics.fin_set.5 does not exist"),
        ("structure.bending_stiffness.7=1", "index 7 does not exist"),
        ("structure.bending_stiffness.x=1", "the parent of 'x' is not a table"),
    ],
)
def test_bad_paths_are_refused_and_leave_the_document(override: str, message: str) -> None:
    document = _document()
    before = copy.deepcopy(document)
    with pytest.raises(CaseError, match=message):
        apply_overrides(document, [override])
    assert document == before
