"""Flexible fins joined to the channel models (docs/theory.md, "Flexible fins coupled with
the body"), checked against their limits and against the equations of motion.

- Limits: very stiff fins give the rigid-fin channel results; a hinged fin on a very stiff
  actuator gives the clamped fin; a heavy rigid body without aerodynamics holds the fin's
  root still, so the coupled model's fin roots are the isolated fin's
  (``analysis/fins.py``).
- Equations: ``x' = A(qbar) x`` of the assembled model, at unit states, satisfies the
  vehicle's momentum, angular momentum and modal equations and the fin's own, each written
  here pointwise on the planform's quadrature (not from the planform moments the code
  uses). They catch a flipped root slope, a dropped fin lift on the body, a lost inertia
  coupling.

The vehicle is the bundled example with a 3.2 mm G10-like plate (E 18.6 GPa, nu 0.12,
1850 kg/m^3, ``coupled = true``) on its tail fin set, as in ``benchmarks/bench_fins.py``, and
the four plates' mass and inertia added to its structure as a point mass at their centroid
(``carrying``): the coupled formulation takes the body's tables to hold them (docs/fins.md,
"Coupled with the body"). Without them a 6 mm plate makes the roll channel's mass matrix
indefinite, which ``couple_fins`` refuses.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.analysis.fins import fin_channel_model
from servoelastic.analysis.models import build_channel_models
from servoelastic.case import CaseError, load_case
from servoelastic.fins.aero import pressure_factors
from servoelastic.fins.flutter import fin_flutter_model
from servoelastic.fins.modes import FinGeometry, fin_modes
from servoelastic.fins.plate_ritz import thickness
from servoelastic.margins.study import margin_study
from servoelastic.model.build import channel_model
from servoelastic.model.fin_channels import flexible_fins
from servoelastic.model.pitch import build_pitch_model
from servoelastic.model.roll import build_roll_model
from servoelastic.stability.crossings import find_instabilities
from servoelastic.stability.sweep import sweep_roots
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import PointMass, Vehicle
from servoelastic.vehicle.fins import FinPlate

E_G10 = 18.6e9


def plate(factor: float = 1.0, thick: float = 0.0032, **options) -> FinPlate:
    return FinPlate.isotropic(
        thick,
        E_G10 * factor,
        0.12,
        1850.0,
        **{"damping_ratio": 0.02, "modes": 8, "coupled": True, **options},
    )


def carrying(vehicle: Vehicle, fin_plate: FinPlate) -> Vehicle:
    """``vehicle`` with its fin sets' plates (``fin_plate`` on each) added to the structure
    as one point mass per set at the plates' centroid: mass ``N int rho h dA``, roll inertia
    ``N int rho h (r + y)^2 dA``, pitch inertia about the centroid ``N int rho h (s - s_c)^2
    dA + (sum cos^2 phi_k) int rho h (r + y)^2 dA`` (``sum cos^2 = 2`` for four panels)."""
    from servoelastic.aero.body import body_radius_at

    aero = vehicle.aerodynamics
    assert aero is not None and aero.body is not None
    masses = []
    for fs in aero.fin_sets:
        geometry = FinGeometry.of(replace(fs, plate=fin_plate))
        x, y, weight = fin_modes(geometry, fin_plate, 1).quadrature(32)
        rho_h = fin_plate.density * thickness(fin_plate, y / geometry.span) * weight
        s = fs.root_leading_edge + x
        radius = body_radius_at(aero.body, fs.root_leading_edge + 0.5 * fs.root_chord) + y
        mass = fs.panels * np.sum(rho_h)
        centroid = float(np.sum(rho_h * s) / np.sum(rho_h))
        radial = float(np.sum(rho_h * radius**2))
        masses.append(
            PointMass(
                station=centroid,
                mass=float(mass),
                pitch_inertia=fs.panels * float(np.sum(rho_h * (s - centroid) ** 2))
                + 0.5 * fs.panels * radial,
                roll_inertia=fs.panels * radial,
            )
        )
    structure = vehicle.structure
    points = (*structure.point_masses, *masses)
    return replace(vehicle, structure=replace(structure, point_masses=points))


def with_plate(vehicle: Vehicle, fin_plate: FinPlate | None) -> Vehicle:
    aero = vehicle.aerodynamics
    assert aero is not None
    sets = tuple(replace(fs, plate=fin_plate) for fs in aero.fin_sets)
    return replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))


def heavy_rigid_modes(vehicle: Vehicle):
    """``vehicle``'s rigid body (no bending or torsion modes), its mass, pitch and roll
    inertia times 1e6: the fin's reaction moves it by 1e-6 of the fin's own motion."""
    modes = free_free_modes(vehicle.structure, 0, 0)
    return replace(
        modes,
        mass=modes.mass * 1e6,
        pitch_inertia=modes.pitch_inertia * 1e6,
        roll_inertia=modes.roll_inertia * 1e6,
    )


@pytest.fixture(scope="module")
def example() -> Vehicle:
    """The bundled example whose structure carries the 3.2 mm plates (no plate on it)."""
    return carrying(load_case(None), plate())


@pytest.fixture(scope="module")
def body(example: Vehicle):
    modes = free_free_modes(example.structure, 5, 2)
    assert example.aerodynamics is not None and example.flight is not None
    return modes, aerodynamics(example.aerodynamics, example.flight, modes.cg_station)


def onsets(vehicle: Vehicle, body, channel: str) -> list[tuple[str, float]]:
    modes, aero = body
    model = channel_model(vehicle, modes, aero, channel)
    grid = vehicle.analysis.dynamic_pressure.values()
    found = find_instabilities(model, sweep_roots(model, grid))
    return [(i.kind, i.dynamic_pressure) for i in found if i.onset]


def test_very_stiff_fins_give_the_rigid_fin_onsets_and_margins(example, body) -> None:
    """E x 1e4 puts the fin's first mode at 1.3 kHz: its quasi-static deflection under load
    scales as 1/E. The onsets a run reports (the lowest flutter, the divergence) of the
    bundled example agree within 1e-4 relative (measured: 3e-5; the stability grid's own
    neutral band grows with the stiff fin's spectral radius). The loop margins at the
    operating and limit dynamic pressures (60 and 80 kPa) move by the fin's residual
    flexibility, exactly 1/E (measured offsets at E x 1e3, 1e4, 1e5: 0.0203, 0.00201,
    0.000201 deg of phase at 60 kPa): within 2e-4 relative at 1e4 (the 80 kPa phase margin,
    7.65 deg, is 1.15e-4 off), and ten times closer at 1e5. The flutter that comes back
    above the divergence (482 kPa) converges as 1/E too, but at 1e4 is 1.2e-3 off: a fin
    1e4 times stiffer still flexes that much under 480 kPa.

    The figures are the bundled body's own tables (not ``carrying`` the plates: its Schur
    complement is positive definite, smallest scaled eigenvalue 0.058 in roll). On the
    carrying body the 1e4 flutter onset is 1.5e-4 off and at 1e3 1.8e-4: the grid's
    neutral band, which this tolerance does not cover."""
    del example, body
    example = load_case(None)
    modes = free_free_modes(example.structure, 5, 2)
    assert example.aerodynamics is not None and example.flight is not None
    body = modes, aerodynamics(example.aerodynamics, example.flight, modes.cg_station)
    stiff = with_plate(example, plate(1e4))
    stiffer = with_plate(example, plate(1e5))
    modes, aero = body
    conditions = np.array([6.0e4, 8.0e4])
    for channel in ("pitch", "roll"):
        rigid = onsets(example, body, channel)[:2]
        flexible = onsets(stiff, body, channel)[:2]
        assert [k for k, _ in flexible] == [k for k, _ in rigid], (rigid, flexible)
        for (_, q0), (_, q1) in zip(rigid, flexible, strict=True):
            assert q1 == pytest.approx(q0, rel=1e-4)
        a, b, c = (
            margin_study(channel_model(v, modes, aero, channel), conditions)
            for v in (example, stiff, stiffer)
        )
        for margin in ("smallest_gain_margin_db", "smallest_phase_margin_deg"):
            ref, m4, m5 = (getattr(m, margin)() for m in (a, b, c))
            assert np.allclose(m4, ref, rtol=2e-4), (channel, margin, m4, ref)
            off4, off5 = np.abs(m4 - ref), np.abs(m5 - ref)
            assert np.all((off5 <= 0.15 * off4) | (off4 <= 1e-9 * np.abs(ref))), (off4, off5)
    assert onsets(example, body, "pitch")[0][0] == "flutter"


def test_a_hinged_fin_on_a_very_stiff_actuator_is_the_clamped_fin(example, body) -> None:
    """Open loop (``control.enabled = false``: no command through the spring), nine modes
    each: the hinged plate on a 1e8 N m/rad actuator (its rotation mode near 20 kHz, not
    among the nine) against the clamped plate. The difference falls as 1/k (4 Pa at 1e7,
    0.4 Pa at 1e8 on the pitch divergence): 1e-5 relative."""
    open_loop = replace(example, control={})
    clamped = with_plate(open_loop, plate(modes=9))
    hinged = with_plate(
        open_loop,
        plate(modes=9, root="hinged", actuator_stiffness=1e8, hinge_inertia=1e-5),
    )
    for channel in ("pitch", "roll"):
        a, b = onsets(clamped, body, channel), onsets(hinged, body, channel)
        assert [k for k, _ in a] == [k for k, _ in b]
        assert len(a) >= 1
        for (_, q0), (_, q1) in zip(a, b, strict=True):
            assert q1 == pytest.approx(q0, rel=1e-5)


def test_a_hinged_control_fin_without_its_rotation_mode_is_refused(example, body) -> None:
    """The command turns a hinged fin through its actuator spring, i.e. through its
    rotation mode: a mode set without ``rotation-1`` would lose the control force."""
    modes, aero = body
    hinged = with_plate(
        example, plate(modes=4, root="hinged", actuator_stiffness=1e8, hinge_inertia=1e-5)
    )
    with pytest.raises(ValueError, match=r"aerodynamics\.fin_set\[0\]\.plate\.modes = 4"):
        channel_model(hinged, modes, aero, "pitch")


def test_a_heavy_rigid_body_without_aerodynamics_holds_the_fin_like_a_clamp(example) -> None:
    """No bending modes (a rigid body), its mass and inertia times 1e6 (the fin's reaction
    moves it by 1e-6 of the fin's own motion) and no body aerodynamics: the coupled pitch
    and roll models' fin roots are the isolated fin's (``analysis/fins.py``: the fin clamped
    on a rigid body), to 1e-6 relative at 100 kPa. The pitch pattern's weight (2 panels of
    4) and the roll pattern's (4) scale both sides of the fin's equations alike."""
    vehicle = with_plate(example, plate())
    (fin,) = flexible_fins(vehicle)
    heavy = heavy_rigid_modes(example)
    flight = example.flight
    isolated = fin_channel_model(
        fin_flutter_model("tail", fin.integrals.modes, flight.mach, flight.speed)
    )
    pitch = build_pitch_model(heavy, None, flight, fins=(fin,))
    roll = build_roll_model(heavy, None, flight, fins=(fin,))
    for qbar in (0.0, 1.0e5):
        expected = np.linalg.eigvals(isolated.state_matrix(qbar))
        for model, rigid in ((pitch, 2), (roll, 1)):
            roots = np.linalg.eigvals(model.state_matrix(qbar))
            assert roots.size == expected.size + rigid
            for lam in expected:
                nearest = roots[np.argmin(np.abs(roots - lam))]
                assert abs(nearest - lam) <= 1e-6 * abs(lam), (model.channel, qbar, lam)


# --- the equations of motion, pointwise ------------------------------------------------


class Planform:
    """The fin's quadrature points, shapes and mass per area, and the body at its root."""

    def __init__(self, vehicle: Vehicle, modes) -> None:
        (fin,) = flexible_fins(vehicle)
        self.fin = fin
        fin_modes = fin.integrals.modes
        self.x, self.y, self.weight = fin_modes.quadrature(32)
        self.w, self.dwdx, _ = fin_modes.shapes(self.x, self.y)
        self.rho_h = 1850.0 * 0.0032 * self.weight  # uniform plate: kg per point
        self.s = fin.root_leading_edge + self.x  # station of each point, m
        s_f = fin.station
        phi = np.atleast_2d(modes.bending_shape(np.array([s_f])))[:, 0]
        slope = np.atleast_2d(modes.bending_slope(np.array([s_f])))[:, 0]
        #: the carried section's downward displacement per unit zeta_j at each point
        self.carried = phi[:, None] + (self.s - s_f)[None, :] * slope[:, None]
        self.root_slope = slope
        self.n_body = modes.n_bending

    def lift(self, a_k: float, a_c: float, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Lift on each point's area per unit qbar (m^2) of each mode's deflection and of its
        velocity (the pressure law of docs/theory.md, "Flexible fins: aerodynamics and
        flutter")."""
        return -a_k * self.dwdx * self.weight, -a_c * self.w / speed * self.weight


@pytest.fixture(scope="module")
def flexible(example: Vehicle) -> Vehicle:
    return with_plate(example, plate())


def test_the_pitch_model_keeps_momentum_and_modal_balance(flexible, body) -> None:
    """A unit fin displacement (or velocity) with the body at rest: the vehicle's z
    momentum ``m u (alpha' - q) - P int rho h w''`` changes by the fin's lift, its angular
    momentum by the lift's moment, each body mode by the lift's virtual work on the carried
    section (``phi_j(s_f) + (s - s_f) phi_j'(s_f)``), ``P = 2`` (two of four panels lift in
    pitch). Dropping the fin lift on the body, or flipping the root slope, breaks one."""
    modes, aero = body
    flight = flexible.flight
    model = build_pitch_model(modes, aero, flight, fins=flexible_fins(flexible))
    pf = Planform(flexible, modes)
    n, nf, u, P = modes.n_bending, pf.fin.integrals.modes.count, flight.speed, 2.0
    a_k, a_c = pressure_factors(flight.mach)
    start = 2 + 2 * n
    fin_rates = slice(start + nf, start + 2 * nf)
    qbar = 8.0e4
    A = model.state_matrix(qbar)
    lift_k, lift_c = pf.lift(a_k, a_c, u)
    for column, lift in ((start, lift_k[0]), (start + nf + 1, lift_c[1])):
        dx = A[:, column]  # x' at a unit fin state
        eta_dd = dx[fin_rates]
        fin_w = eta_dd @ pf.w  # the fin's deflection acceleration at each point (up)
        force = P * qbar * np.sum(lift)  # lift sense
        z_momentum = modes.mass * u * dx[0] - P * np.sum(pf.rho_h * fin_w)
        assert z_momentum == pytest.approx(-force, rel=1e-9)
        arm = pf.s - modes.cg_station
        angular = modes.pitch_inertia * dx[1] - P * np.sum(pf.rho_h * arm * fin_w)
        assert angular == pytest.approx(-P * qbar * np.sum(arm * lift), rel=1e-9)
        for j in range(n):
            modal = modes.bending_generalized_mass[j] * dx[2 + n + j]
            modal -= P * np.sum(pf.rho_h * pf.carried[j] * fin_w)
            work = -P * qbar * np.sum(pf.carried[j] * lift)
            assert modal == pytest.approx(work, rel=1e-8, abs=1e-9 * abs(force))


def test_the_fin_modes_see_the_root_slope_as_incidence(flexible, body) -> None:
    """A unit body-mode displacement ``zeta_j``: the section at the fin's root turns nose
    up by ``phi_j'(s_f)``, so each fin mode is loaded as by that rigid incidence,
    ``qbar a_k phi_j'(s_f) int phi_i dA``, plus the inertia of the root's acceleration
    (``int rho h phi_i z''``, z the carried motion, down). A unit ``alpha``: the same with
    incidence 1. Flipping the root's slope coupling breaks it."""
    modes, aero = body
    flight = flexible.flight
    model = build_pitch_model(modes, aero, flight, fins=flexible_fins(flexible))
    pf = Planform(flexible, modes)
    n, fin_modes, u = modes.n_bending, pf.fin.integrals.modes, flight.speed
    nf = fin_modes.count
    a_k, _ = pressure_factors(flight.mach)
    start = 2 + 2 * n
    qbar = 8.0e4
    A = model.state_matrix(qbar)
    for column, incidence in [(0, 1.0)] + [(2 + j, pf.root_slope[j]) for j in range(n)]:
        dx = A[:, column]
        # the carried section's downward acceleration at each point (q = 0 here)
        z_dd = u * dx[0] + dx[1] * (pf.s - modes.cg_station) + dx[2 + n : start] @ pf.carried
        eta_dd = dx[start + nf : start + 2 * nf]
        lhs = fin_modes.generalized_mass * eta_dd - (pf.w * pf.rho_h) @ z_dd
        rhs = qbar * a_k * incidence * (pf.w @ pf.weight)
        assert np.allclose(lhs, rhs, rtol=1e-8, atol=1e-9 * np.max(np.abs(rhs)))


def test_the_roll_model_keeps_angular_momentum(flexible, body) -> None:
    """Roll: every panel deflects alike (N = 4) along its roll sense; a unit fin
    displacement changes the roll angular momentum ``I_x p' + N int rho h (r + y) w''`` by
    the fins' lift times its radius ``r + y`` (``r`` the body radius at the root)."""
    modes, aero = body
    flight = flexible.flight
    model = build_roll_model(modes, aero, flight, fins=flexible_fins(flexible))
    pf = Planform(flexible, modes)
    n, nf, N = modes.n_torsion, pf.fin.integrals.modes.count, 4.0
    a_k, _ = pressure_factors(flight.mach)
    radius = pf.fin.body_radius + pf.y
    # the boattail, 0.075 m at 5.14 m to 0.066 m at 5.40 m, at the mid-root chord 5.16 m
    assert pf.fin.body_radius == pytest.approx(0.075 - 0.009 * 0.02 / 0.26)
    start = 1 + 2 * n
    qbar = 8.0e4
    dx = model.state_matrix(qbar)[:, start]
    fin_w = dx[start + nf : start + 2 * nf] @ pf.w
    angular = modes.roll_inertia * dx[0] + N * np.sum(pf.rho_h * radius * fin_w)
    moment = N * qbar * np.sum(radius * (-a_k * pf.dwdx[0] * pf.weight))
    assert angular == pytest.approx(moment, rel=1e-9)


def test_fin_states_are_named_after_the_set_and_mode(flexible, body) -> None:
    """States ``fin-tail-<kind>`` and ``..._dot`` after the body's, before the loop's;
    labels ``fin-tail-<kind>`` (the branch names); the yaw mirror keeps them."""
    modes, aero = body
    pitch = channel_model(flexible, modes, aero, "pitch")
    yaw = channel_model(flexible, modes, aero, "yaw")
    start = 2 + 2 * modes.n_bending
    assert pitch.state_names[start : start + 2] == ("fin-tail-bending-1", "fin-tail-torsion-1")
    assert pitch.state_names[start + 8] == "fin-tail-bending-1_dot"
    assert pitch.state_labels[start + 8] == "fin-tail-bending-1"
    assert pitch.state_names[start + 16] == "actuator_1"
    assert yaw.state_names[start:] == pitch.state_names[start:]


# --- the mass coupling: passive, refused when indefinite, opt-in -------------------------


def test_a_structure_holding_the_plates_is_passive_with_the_loops_open() -> None:
    """qbar = 0, loops open (``control = {}``): the coupled channels are a damped passive
    structure, so no root of ``A0`` has a positive real part (the rigid-body roots sit at 0;
    the bound 1e-9 of the spectral radius is round-off). The 6 mm plate (the one the
    indefinite example of docs/fins.md uses) on a body whose tables carry it; the fin rows'
    inertia coupling flipped in sign breaks it (checked)."""
    stiff = plate(thick=0.006)
    vehicle = with_plate(carrying(replace(load_case(None), control={}), stiff), stiff)
    models = build_channel_models(vehicle, "test")
    for channel, model in models.items():
        assert any(name.startswith("fin-tail-") for name in model.state_names), channel
        roots = np.linalg.eigvals(model.A0)
        assert roots.real.max() <= 1e-9 * np.abs(roots).max(), (channel, roots.real.max())


def test_an_indefinite_mass_coupling_is_refused_naming_the_fin_set() -> None:
    """The same 6 mm plates on the bundled body without their inertia: the body's roll
    inertia (0.87 kg m^2) and torsion modes cannot carry the plates' modal inertia, the
    Schur complement ``D - n_p G^T m^-1 G`` is indefinite (the unchecked model had a real
    roll root at +1320 1/s at qbar = 0, loops open): refused, one line."""
    stiff = plate(thick=0.006)
    vehicle = with_plate(replace(load_case(None), control={}), stiff)
    with pytest.raises(CaseError) as caught:  # the ValueError through the CLI's guard
        build_channel_models(vehicle, "test")
    message = str(caught.value)
    assert message.startswith("aerodynamics.fin_set[0].plate.coupled = true: in the roll")
    assert "kg m^2" in message and "structure.roll_inertia_per_length" in message
    assert "\n" not in message


def test_an_uncoupled_plate_leaves_the_channel_models_rigid(example, body) -> None:
    """``coupled = false`` (the default is true): the plate is judged by the isolated fin
    analysis only; the channel models are the rigid-fin ones, state for state and entry for
    entry."""
    modes, aero = body
    loose = with_plate(example, plate(thick=0.006, coupled=False))
    assert flexible_fins(loose) == ()
    for channel in ("pitch", "roll"):
        a = channel_model(example, modes, aero, channel)
        b = channel_model(loose, modes, aero, channel)
        assert b.state_names == a.state_names
        assert np.array_equal(b.A0, a.A0) and np.array_equal(b.A1, a.A1)
