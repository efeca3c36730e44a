"""The fin sets' isolated matched crossings in ``envelope.csv`` and the envelope figure
(docs/fins.md, "Across the envelope"): a channel ``fin-<name>`` after the vehicle's, left
out at a Mach number where the fin set is not analysed (None)."""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from servoelastic.flight.envelope import Envelope, EnvelopeMach
from servoelastic.flight.matched import MatchedCrossing, MatchedPoint


def crossing(kind: str, qbar: float, branch: str, altitude: float = 1.0e4) -> MatchedCrossing:
    point = MatchedPoint(
        altitude=altitude, speed=600.0, below_sea_level=False, above_model_top=False
    )
    return MatchedCrossing(kind, True, qbar, 30.0, branch, point, 1, True)


def envelope() -> Envelope:
    pitch = {"pitch": (crossing("flutter", 2.0e5, "bending-1"),)}
    first = EnvelopeMach(
        1.5, None, np.zeros(1), pitch,  # type: ignore[arg-type]
        fins=MappingProxyType({"tail": (crossing("flutter", 2.5e4, "tail-bending-1", 1.3e4),)}),
    )  # fmt: skip
    transonic = EnvelopeMach(
        1.0, None, np.zeros(1), pitch,  # type: ignore[arg-type]
        fins=MappingProxyType({"tail": None}),
    )  # fmt: skip
    return Envelope((transonic, first))


def test_the_csv_has_a_fin_row_where_the_fin_set_is_analysed() -> None:
    from servoelastic.report.envelope_csv import ENVELOPE_COLUMNS, envelope_rows

    rows = [dict(zip(ENVELOPE_COLUMNS, r, strict=True)) for r in envelope_rows(envelope())]
    assert [(r["mach"], r["channel"]) for r in rows] == [
        ("1.0", "pitch"),
        ("1.5", "pitch"),
        ("1.5", "fin-tail"),
    ]
    fin = rows[-1]
    assert (fin["kind"], fin["onset"], fin["branch"]) == ("flutter", "true", "tail-bending-1")
    assert float(fin["dynamic_pressure"]) == 2.5e4 and float(fin["altitude"]) == 1.3e4


def test_the_figure_has_a_row_for_the_fin_set_with_its_onsets() -> None:
    from servoelastic.plot.envelope import envelope_figure

    fig = envelope_figure(envelope())
    assert len(fig.axes) == 4  # pitch and fin-tail, each dynamic pressure and altitude
    q_ax, h_ax = fig.axes[2], fig.axes[3]
    assert q_ax.get_title() == "fin-tail: matched-point crossings"
    marks = {ln.get_label(): ln for ln in q_ax.get_lines() if not ln.get_label().startswith("_")}
    np.testing.assert_allclose(marks["flutter onset"].get_xydata(), [[1.5, 25.0]])
    high = {ln.get_label(): ln for ln in h_ax.get_lines() if not ln.get_label().startswith("_")}
    np.testing.assert_allclose(high["flutter onset"].get_xydata(), [[1.5, 13.0]])
