"""A fin set's planform must lie over the body where its lift acts: the area centroid of
the trapezoid, x_c = x_LE + (c_r^2 + c_r c_t + c_t^2 + x_t (c_r + 2 c_t)) / (3 (c_r + c_t))
(x_t the tip's leading-edge offset), must not lie aft of the body's last station; a swept
tip may overhang it.

Exact geometry: the bundled example's tail fin (x_LE 4.95 m, c_r 0.42 m, c_t 0.19 m, body
to 5.4 m) has its centroid at the aft end for x_t = ((5.4 - 4.95) * 3 * 0.61 - 0.2923) / 0.8
= 0.66394 m; 0.66 m is accepted, 0.67 m refused. A formula that dropped the tip chord's
factor 2 (or the factor 3) would move that boundary past one of the two.
"""

import pytest

import servoelastic
from servoelastic.case import CaseError

ROOT_LE, ROOT, TIP, END = 4.95, 0.42, 0.19, 5.4


def centroid(offset: float) -> float:
    return ROOT_LE + (ROOT**2 + ROOT * TIP + TIP**2 + offset * (ROOT + 2 * TIP)) / (
        3 * (ROOT + TIP)
    )


def test_boundary_offset_is_where_the_centroid_reaches_the_aft_end() -> None:
    boundary = ((END - ROOT_LE) * 3 * (ROOT + TIP) - (ROOT**2 + ROOT * TIP + TIP**2)) / (
        ROOT + 2 * TIP
    )
    assert centroid(boundary) == pytest.approx(END, abs=1e-12)
    assert 0.66 < boundary < 0.67


def test_a_tip_overhanging_the_aft_end_is_accepted_while_the_centroid_is_on_the_body() -> None:
    # the tip's trailing edge is at 4.95 + 0.66 + 0.19 = 5.80 m, 0.4 m past the aft end
    case = servoelastic.load_case(
        overrides={"aerodynamics.fin_set.0.tip_leading_edge_offset": 0.66}
    )
    (fin,) = case.vehicle.aerodynamics.fin_sets
    assert fin.tip_leading_edge_offset == 0.66


def test_a_centroid_past_the_aft_end_is_refused_naming_the_fin() -> None:
    with pytest.raises(CaseError) as error:
        servoelastic.load_case(overrides={"aerodynamics.fin_set.0.tip_leading_edge_offset": 0.67})
    message = str(error.value)
    assert message.startswith("aerodynamics.fin_set[0].tip_chord = 0.19: ")
    assert f"centroid lies at {centroid(0.67):.6g} m, off the body" in message
