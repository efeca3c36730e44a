"""Coupled flexible fins on a spinning vehicle (docs/theory.md, "Flexible fins on a spinning
vehicle"): the fin patterns in the non-rolling ``pitch_yaw`` channel.

- Independent formulation: a panel's modes live in the spinning body, so on a heavy rigid
  body (its mass and inertia times 1e6, no body aerodynamics) the fin is clamped as in the
  isolated analysis (``analysis/fins.py``), and in non-rolling axes each of its roots ``s``
  is seen as ``s - i p`` and its conjugate as ``conj(s) + i p`` (``c = c_rot e^(-i p t)``):
  the roots of the isolated fin model, shifted, to 1e-6 relative (measured: 5e-9, the
  body's 1e-6 reaction). A flipped or dropped gyroscopic ``2 p c'``, kinematic ``p^2 c``,
  material or aerodynamic damping cross term moves them by the spin's size.
- The whirl's sense: the fin root at ``w_1 + p`` turns with the spin (the forward whirl of
  docs/spin.md, told from its eigenvector as :mod:`servoelastic.stability.whirl` tells it).
- The limit ``p -> 0``: the spinning channel is the pitch and yaw channels side by side.
- The rate seen in the spinning body: in the unsolved rows every term on a fin pattern's
  rate (its material and aerodynamic damping, its lift on the body) acts on ``c' + i p c``,
  so the entry on the other plane's displacement is ``-p`` (pitch rows) or ``+p`` (yaw rows)
  times the entry on the own rate.

The vehicle is the one of tests/validation/test_fin_coupled.py (the bundled example with the
3.2 mm plate coupled, its plates held by the structure tables).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_fin_coupled import carrying, heavy_rigid_modes, plate, with_plate

from servoelastic.aero.model import aerodynamics
from servoelastic.analysis.fins import fin_channel_model
from servoelastic.analysis.models import build_channel_models
from servoelastic.case import load_case
from servoelastic.fins.flutter import fin_flutter_model
from servoelastic.model.fin_channels import flexible_fins, pitch_body_rows, pitch_fin_terms
from servoelastic.model.fin_coupling import fin_rows
from servoelastic.model.pitch import build_pitch_model, pitch_airframe
from servoelastic.model.pitch_yaw import build_pitch_yaw_model, pitch_yaw_airframe
from servoelastic.structure.modes import free_free_modes

P = 20.0  # rad/s


@pytest.fixture(scope="module")
def vehicle():
    return with_plate(carrying(load_case(None), plate()), plate())


def test_on_a_heavy_body_the_fin_roots_are_the_isolated_fins_seen_from_non_rolling_axes(
    vehicle,
) -> None:
    (fin,) = flexible_fins(vehicle)
    flight = replace(vehicle.flight, roll_rate=P)
    isolated = fin_channel_model(
        fin_flutter_model("tail", fin.integrals.modes, flight.mach, flight.speed)
    )
    model = build_pitch_yaw_model(heavy_rigid_modes(vehicle), None, flight, fins=(fin,))
    for qbar in (0.0, 1.0e5):
        own = np.linalg.eigvals(isolated.state_matrix(qbar))
        expected = np.concatenate([own - 1j * P, own + 1j * P])
        roots = np.linalg.eigvals(model.state_matrix(qbar))
        assert roots.size == expected.size + 4  # the rigid alpha, q, beta, r
        for lam in expected:
            nearest = roots[np.argmin(np.abs(roots - lam))]
            assert abs(nearest - lam) <= 1e-6 * abs(lam), (qbar, lam, nearest)


def test_the_fin_root_at_w1_plus_p_is_the_forward_whirl(vehicle) -> None:
    (fin,) = flexible_fins(vehicle)
    flight = replace(vehicle.flight, roll_rate=P)
    model = build_pitch_yaw_model(heavy_rigid_modes(vehicle), None, flight, fins=(fin,))
    w1 = float(fin.integrals.modes.frequencies[0])
    values, vectors = np.linalg.eig(model.state_matrix(0.0))
    k = int(np.argmin(np.abs(values.imag - (w1 + P))))
    assert abs(values[k].imag - (w1 + P)) <= 1e-3 * w1
    names = model.state_names
    pitch = [i for i, n in enumerate(names) if n.startswith("pitch_fin-")]
    yaw = [names.index("yaw_" + names[i].removeprefix("pitch_")) for i in pitch]
    v = vectors[:, k]
    forward = np.sum(np.abs(v[pitch] - 1j * v[yaw]) ** 2)  # c ~ exp(-i w t): with p > 0
    backward = np.sum(np.abs(v[pitch] + 1j * v[yaw]) ** 2)
    assert backward <= 1e-12 * forward


HINGED = {"modes": 8, "root": "hinged", "actuator_stiffness": 200.0, "hinge_inertia": 1.0e-4}


@pytest.mark.parametrize("options", [{}, HINGED], ids=["clamped", "hinged"])
def test_without_spin_the_channel_is_pitch_and_yaw_side_by_side(vehicle, options) -> None:
    """Both loops closed; the hinged control fin (its rotation mode among the eight, the
    command through its actuator spring) carries the static control column too."""
    vehicle = with_plate(vehicle, plate(**options))
    modes = free_free_modes(vehicle.structure, 5, 2)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    fins = flexible_fins(vehicle)
    if options:
        assert "rotation-1" in fins[0].integrals.modes.kinds
    still = replace(vehicle.flight, roll_rate=0.0)
    both = build_pitch_yaw_model(modes, aero, still, dict(vehicle.control), fins=fins)
    pitch = build_pitch_model(modes, aero, vehicle.flight, vehicle.control["pitch"], fins=fins)
    assert both.n_states == 2 * pitch.n_states
    for qbar in (0.0, 5.0e4):
        roots = np.linalg.eigvals(both.state_matrix(qbar))
        for lam in np.linalg.eigvals(pitch.state_matrix(qbar)):
            assert np.sum(np.abs(roots - lam) <= 1e-9 * max(abs(lam), 1.0)) >= 2


def test_every_rate_term_acts_on_the_rate_seen_in_the_spinning_body(vehicle) -> None:
    modes = free_free_modes(vehicle.structure, 5, 2)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    flight = replace(vehicle.flight, roll_rate=P)
    fins = flexible_fins(vehicle)
    spinning, _ = pitch_yaw_airframe(modes, aero, flight, fins=fins)
    plane = pitch_airframe(modes, aero, flight.speed, None, "pitch")
    body = pitch_body_rows(modes, flight.speed)
    terms = tuple(
        pitch_fin_terms(f, modes, flight.speed, flight.mach, "pitch", False) for f in fins
    )
    rows = fin_rows(plane, body, terms)  # the non-spinning plane's unsolved rows
    half, n = rows.E.shape[0], terms[0].count
    E = np.zeros((2 * half, 2 * half))
    E[:half, :half] = E[half:, half:] = rows.E
    unsolved = {"A0": E @ spinning.A0, "A1": E @ spinning.A1}
    plain = {"A0": rows.A0, "A1": rows.A1}
    eta = np.arange(rows.offsets[0], rows.offsets[0] + n)
    rate = eta + n
    # every row but the fin's eta' = eta_dot (a definition of the state, not a rate term)
    kept = np.setdiff1d(np.arange(half), eta)
    for key in ("A0", "A1"):
        scale = np.abs(plain[key]).max()
        on_rate = plain[key][np.ix_(kept, rate)]
        pitch_rows = unsolved[key][np.ix_(kept, eta + half)]  # pitch rows, yaw fin's eta
        yaw_rows = unsolved[key][np.ix_(kept + half, eta)]  # yaw rows, pitch fin's eta
        assert np.abs(on_rate).max() > 0.0
        assert np.allclose(pitch_rows, -P * on_rate, rtol=1e-9, atol=1e-12 * scale), key
        assert np.allclose(yaw_rows, P * on_rate, rtol=1e-9, atol=1e-12 * scale), key
    # the inertia seen from non-rolling axes: a'' = ... + 2 p b' + p^2 a, b'' = ... - 2 p a' + p^2 b
    A0, scale = unsolved["A0"], np.abs(rows.A0).max()
    assert np.allclose(A0[np.ix_(rate, rate + half)], 2.0 * P * np.eye(n), atol=1e-12 * scale)
    assert np.allclose(A0[np.ix_(rate + half, rate)], -2.0 * P * np.eye(n), atol=1e-12 * scale)
    own = A0[np.ix_(rate, eta)] - rows.A0[np.ix_(rate, eta)]
    assert np.allclose(own, P**2 * np.eye(n), atol=1e-12 * scale)


def test_a_spinning_vehicle_builds_its_coupled_fins_in_pitch_yaw(vehicle) -> None:
    spinning = replace(vehicle, flight=replace(vehicle.flight, roll_rate=P))
    models = build_channel_models(spinning, "test")
    names = models["pitch_yaw"].state_names
    assert "pitch_fin-tail-bending-1" in names and "yaw_fin-tail-bending-1_dot" in names
    assert models["pitch_yaw"].state_labels.count("fin-tail-bending-1") == 4


def test_the_mirrored_solve_is_the_whole_solve(vehicle, monkeypatch) -> None:
    """The channel's rows are solved on the pitch plane and mirrored, which keeps the form
    ``[[X, Y], [-Y, X]]`` to the bit (the half-size complex solve of docs/spin.md needs it):
    the same matrices as the solve of both planes at once, to round-off."""
    import servoelastic.model.pitch_yaw as pitch_yaw
    from servoelastic.stability.axisymmetric import complex_half

    modes = free_free_modes(vehicle.structure, 5, 2)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    flight = replace(vehicle.flight, roll_rate=P)
    fins = flexible_fins(vehicle)
    mirrored = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control), fins=fins)
    assert complex_half(mirrored.state_names, mirrored.A0, mirrored.A1) is not None
    monkeypatch.setattr(pitch_yaw, "_mirrored", lambda M, half: False)
    whole = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control), fins=fins)
    for a, b in ((mirrored.A0, whole.A0), (mirrored.A1, whole.A1)):
        assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())


def test_the_other_loops_study_has_the_fin_modes_too(vehicle) -> None:
    """Loops that differ (the yaw gain 1.2 times the pitch one): the yaw loop's study is
    computed on its own rebuilt model, which carries the fin modes as the broken loop's
    does (4 plate modes, 2 bending modes, no gain study, a short grid, to keep it small)."""
    from servoelastic.analysis.channel import run_channel
    from servoelastic.model.build import channel_model

    small = with_plate(vehicle, plate(modes=4))
    control = dict(small.control)
    control["yaw"] = replace(control["yaw"], gain=1.2 * control["yaw"].gain)
    small = replace(
        small,
        control=control,
        flight=replace(small.flight, roll_rate=P),
        analysis=replace(small.analysis, bending_modes=2, gain_sweep=None),
    )
    modes = free_free_modes(small.structure, 2, 2)
    aero = aerodynamics(small.aerodynamics, small.flight, modes.cg_station)
    model = channel_model(small, modes, aero, "pitch_yaw")
    grid = np.linspace(1.0e4, 2.0e5, 21)
    run = run_channel(small, modes, aero, model, grid, gains=None, progress=None)
    assert run.loop_margins is not None
    for loop in ("pitch", "yaw"):
        labels = {
            m["branch"] for point in run.loop_margins[loop].to_dict()["points"]
            for m in point["modes"]
        }  # fmt: skip
        assert any(label.startswith("fin-tail-") for label in labels), (loop, labels)
