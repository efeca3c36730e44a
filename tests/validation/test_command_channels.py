"""Yaw and roll commands (docs/loads.md, "Yaw and roll commands").

- On the bundled example (cruciform fins, the yaw loop a copy of the pitch loop) the yaw
  plane is the pitch plane mirrored (docs/theory.md, "Yaw equals pitch"): a yaw doublet's
  sideslip, yaw rate, modal coordinates, gyro, deflection and yaw-plane loads equal a pitch
  doublet's angle of attack, pitch rate, ... to rounding.
- A roll step's steady roll rate equals the closed roll loop's DC gain, ``-e_p A^-1 B_e``
  times the amplitude, computed by python-control's ``dcgain`` on the exported closed-loop
  state space (``model/export.py`` ``to_statespace``, its ``reference`` input) with the
  roll-rate state as output: an independent route from the response's time integration.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.analysis.response import NO_ROLL_LOADS, analyse_response
from servoelastic.case import load_case
from servoelastic.report.response_json import response_document

DOUBLET = "{kind='doublet', amplitude=0.05, start=0.05, width=0.05}"
SHORT = ["response.duration=0.4", "response.stations=9"]


def _document(channel: str) -> dict:
    command = DOUBLET.replace("{", f"{{channel='{channel}', ")
    vehicle = load_case(overrides=[f"response.command=[{command}]", *SHORT])
    return response_document(analyse_response(vehicle))


def test_a_yaw_command_is_the_pitch_command_mirrored():
    pitch, yaw = _document("pitch"), _document("yaw")
    assert yaw["inputs"]["channel"] == "yaw" and pitch["inputs"]["channel"] == "pitch"
    mirror = {
        "alpha": "beta", "q": "r", "zeta_1": "eta_1", "zeta_dot_5": "eta_dot_5",
        "sensed_rate": "sensed_rate", "deflection": "deflection",
        "deflection_rate": "deflection_rate", "normal_acceleration": "lateral_acceleration",
        "pitch_acceleration": "yaw_acceleration", "load_factor": "load_factor",
    }  # fmt: skip
    for ours, theirs in mirror.items():
        a = np.array(pitch["outputs"][ours])
        assert np.max(np.abs(a)) > 0.0, ours
        np.testing.assert_allclose(
            yaw["outputs"][theirs], a, rtol=0, atol=1e-12 * np.max(np.abs(a)), err_msg=ours
        )
    for key in ("bending_moment", "shear_force"):
        a = np.array(pitch["loads"][key])
        assert np.max(np.abs(a)) > 1e-3, key  # N m, N: the command loads the body
        np.testing.assert_allclose(yaw["loads"][key], a, rtol=0, atol=1e-12 * np.abs(a).max())
    assert yaw["peaks"]["bending_moment"]["station"] == pitch["peaks"]["bending_moment"]["station"]
    assert set(yaw["outputs"]["units"]) >= {"beta", "r", "lateral_acceleration"}


def test_a_roll_step_settles_at_the_closed_loop_dc_gain():
    control = pytest.importorskip("control")
    from servoelastic.analysis.response import pitch_setup
    from servoelastic.model.export import to_statespace

    # a roll loop with a finite DC gain: a first-order actuator (the example's integrates)
    # and a gyro without the washout zero; stable at -0.005 (the roots are checked below)
    loop = [
        "control.roll.actuator={numerator=[1.0], denominator=[0.002, 1.0]}",
        "control.roll.sensor={numerator=[1.0], denominator=[0.0002777777777777778, "
        "0.023333333333333334, 1.0]}",
        "control.roll.gain=-0.005",
    ]
    amplitude, start, duration = 0.1, 0.05, 3.0
    command = f"response.command=[{{channel='roll', amplitude={amplitude}, start={start}}}]"
    vehicle = load_case(overrides=[*loop, command, f"response.duration={duration}"])
    analysis = analyse_response(vehicle)
    assert NO_ROLL_LOADS in analysis.warnings
    r = analysis.events.response
    assert analysis.channel == "roll" and r.state_names[0] == "p"
    # the roll loop carries the analysis's torsion modes (model/roll.py: p, gamma_i, gamma_dot_i)
    twist = [n for n in r.state_names if n.startswith("gamma_")]
    assert len(twist) == 2 * vehicle.analysis.torsion_modes > 0
    assert not np.any(r.bending_moment) and not np.any(r.shear_force)
    qbar = analysis.events.dynamic_pressure
    channel = pitch_setup(vehicle, "roll").channel
    sys = to_statespace(channel, qbar)
    roots = np.linalg.eigvals(sys.A)
    assert roots.real.max() < 0.0
    # what is left of the slowest transient at the end: the tolerance's budget
    slowest = -roots.real.max()
    left = np.exp(-slowest * (duration - start))
    assert left < 1e-9
    p_row = np.zeros((1, sys.nstates))
    p_row[0, 0] = 1.0
    dc = float(np.squeeze(control.dcgain(control.ss(sys.A, sys.B, p_row, 0.0))))
    assert abs(dc) > 0.1  # a real steady roll rate, rad/s per rad/s
    p_end = r.states[-1, 0]
    assert p_end == pytest.approx(dc * amplitude, rel=1e-9)  # the transient left, < 1e-9
    # the gyro reads the steady rate too (the torsion modes are at rest)
    assert r.sensed_rate[-1] == pytest.approx(p_end, rel=1e-6)
    # the steady aileron deflection balances the fins' roll damping (model/roll.py's p
    # equation at rest): qbar sum e_A delta = qbar / u sum D_j p
    from servoelastic.aero.model import aerodynamics

    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, analysis.cg_station)
    damping = sum(d.damping for d in aero.roll_dampers)
    effectiveness = sum(c.effectiveness for c in aero.control_inputs("roll"))
    held = damping * p_end / (vehicle.flight.speed * effectiveness)
    assert abs(held) > 1e-5  # rad
    assert r.deflection[-1] == pytest.approx(held, rel=1e-8)
    # settled, every state derivative vanishes: x' = A x + B_e e = 0 (A x alone is -B_e e,
    # not small); the aileron rate with it
    scale = np.abs(sys.A @ r.states[-1]).max()
    assert scale > 1e-4  # |B_e e|: gain 0.005 x amplitude 0.1 through the actuator
    assert np.abs(r.state_derivatives[-1]).max() < 1e-6 * scale
    assert abs(r.deflection_rate[-1]) < 1e-6 * abs(held) * np.abs(roots).max()
    # the JSON keeps every k-th sample, k = ceil((T - 1) / 400), of the inputs too
    import math

    doc = response_document(analysis)
    k = math.ceil((r.time.size - 1) / 400)
    assert k > 1 and doc["inputs"]["stored_every"] == k
    np.testing.assert_array_equal(doc["time"], r.time[::k])
    np.testing.assert_array_equal(doc["inputs"]["reference"], analysis.events.reference[::k])
    np.testing.assert_array_equal(doc["inputs"]["gust_velocity"], np.zeros(r.time[::k].size))
    np.testing.assert_array_equal(doc["outputs"]["p"], r.states[::k, 0])
    np.testing.assert_array_equal(doc["outputs"]["deflection"], r.deflection[::k])
    assert np.shape(doc["loads"]["bending_moment"]) == (r.time[::k].size, r.stations.size)


def test_a_roll_response_is_not_set_against_the_bending_capacity():
    # a rotation about the axis does not bend the body: even with a capacity there is no
    # margin (a zero moment's would be infinite), and the verdict notes why
    from servoelastic.job import verdict_loads

    capacity = "structure.bending_capacity=[100, 200, 300, 400, 500, 500, 400, 300, 100]"
    roll = "response.command=[{channel='roll', amplitude=0.1, start=0.05}]"
    vehicle = load_case(overrides=[capacity, roll, *SHORT])
    assert vehicle.bending_capacity is not None
    analysis = analyse_response(vehicle)
    assert analysis.bending_capacity is None and analysis.margin_of_safety is None
    judged = verdict_loads.loads_verdict(analysis, None, vehicle.requirements)
    assert judged is not None and judged.passed is None
    assert verdict_loads.NO_ROLL_LOADS in judged.notes


def test_mixed_planes_and_missing_loops_are_refused():
    from servoelastic.errors import CaseError

    both = "response.command=[{channel='pitch', amplitude=0.1}, {channel='yaw', amplitude=0.1}]"
    with pytest.raises(CaseError, match=r"response\.command\[1\]\.channel = 'yaw': one loop"):
        analyse_response(load_case(overrides=[both, *SHORT]))
    gust = "response.gust=[{velocity=5.0, gradient_length=20.0}]"
    roll = "response.command=[{channel='roll', amplitude=0.1}]"
    with pytest.raises(CaseError, match=r"command\[0\]\.channel = 'roll': one loop .*gusts"):
        analyse_response(load_case(overrides=[gust, roll, *SHORT]))
    off = "control.roll.enabled=false"
    with pytest.raises(CaseError, match=r"no \[control\.roll\] loop"):
        analyse_response(load_case(overrides=[off, roll, *SHORT]))
