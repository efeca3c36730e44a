"""A study sample that fails in a solver is recorded with its reason, not raised."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from servoelastic.case.load import bundled_case_path
from servoelastic.study import evaluate
from servoelastic.study.run import prepare_study

STUDY = """
[study]
samples = 3
[[study.parameter]]
key = "control.pitch.gain"
distribution = "uniform"
low = 0.0
high = 0.05
"""


def test_solver_failure_is_a_row_with_the_reason(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    case = tmp_path / "c.toml"
    case.write_text(bundled_case_path().read_text() + STUDY)
    fast = ["analysis.dynamic_pressure.points=11", "analysis.bending_modes=1"]
    spec = prepare_study(case, [*fast, "analysis.torsion_modes=0", "control.roll.enabled=false"])

    def singular(*_: object, **__: object) -> None:
        raise np.linalg.LinAlgError("Eigenvalues did not converge")

    monkeypatch.setattr(evaluate, "channel_quantities", singular)
    row = evaluate.evaluate_sample(spec, 1)
    assert row["error"] == "LinAlgError: Eigenvalues did not converge"
    assert row["unstable"] is None and row["pitch.flutter_dynamic_pressure"] is None
    assert row["sample"] == 1 and 0.0 <= row["control.pitch.gain"] <= 0.05
