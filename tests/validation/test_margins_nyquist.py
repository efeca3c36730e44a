"""Nyquist verdict against closed-loop eigenvalues; gain margin against the eigenvalue
gain factor; the notch that turns a phase-stabilised bending mode gain-stabilised."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from servoelastic.margins.frequency_response import OpenLoop, open_loop
from servoelastic.margins.margins import loop_margins
from servoelastic.margins.nyquist import nyquist
from servoelastic.margins.synthetic import synthetic_pitch_channel

finite = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(1, 5),
    data=st.data(),
    gain=st.floats(-20.0, 20.0),
    integrators=st.integers(0, 2),
)
def test_nyquist_count_equals_eigenvalue_count(n, data, gain, integrators):
    """Independent model: eigenvalues of A + gain B C. For random small loops, stable or
    not, with 0-2 integrators (open-loop poles at the origin, indented around), the Nyquist
    count Z = N + P equals the number of closed-loop eigenvalues with Re > 0. Loops with a
    closed-loop root within 1e-4 of the axis are excluded (the count is then ill-posed at
    any tolerance)."""
    A = np.array(data.draw(st.lists(finite, min_size=n * n, max_size=n * n))).reshape(n, n)
    B = np.array(data.draw(st.lists(finite, min_size=n, max_size=n)))
    C = np.array(data.draw(st.lists(finite, min_size=n, max_size=n)))
    for _ in range(integrators):  # an integrator in front: x0' = u, x' = A x + B x0
        m = A.shape[0]
        A = np.block([[np.zeros((1, 1)), np.zeros((1, m))], [B[:, None], A]])
        B = np.concatenate([[1.0], np.zeros(m)])
        C = np.concatenate([[0.0], C])
    loop = OpenLoop(A, B, C, gain)
    closed = np.linalg.eigvals(loop.closed_loop_matrix())
    opened = np.linalg.eigvals(A)
    assume(np.min(np.abs(closed.real)) > 1e-4)
    assume(np.all((np.abs(opened.real) > 1e-4) | (np.abs(opened) < 1e-12)))
    result = nyquist(loop)
    assert not result.marginal
    assert result.closed_loop_unstable_poles == int(np.sum(closed.real > 0))
    assert result.stable == result.eigen_stable


def test_synthetic_channel_verdicts_agree_over_dynamic_pressure():
    """Independent model: closed-loop eigenvalues, over 0 .. 400 kPa on the synthetic
    channel (integrator, rigid double pole at the origin at qbar = 0, 1 %-damped bending
    mode); the loop goes unstable inside the range, so both verdicts are exercised."""
    model = synthetic_pitch_channel()
    verdicts = []
    for q in np.linspace(0.0, 4e5, 41):
        result = nyquist(open_loop(model, q))
        assert result.agree, q
        # the ChannelModel's own closed loop (A0 + qbar A1 at the loop gain) is the reference
        roots = np.linalg.eigvals(model.state_matrix(q))
        roots = roots[np.abs(roots) > 1e-6]  # the fixed root at the origin (trap 1)
        assert result.closed_loop_unstable_poles == int(np.sum(roots.real > 0.0)), q
        verdicts.append(result.stable)
    assert verdicts[0] and not verdicts[-1]


def test_fixed_integrator_mode_is_not_an_instability():
    """docs/theory.md, "Structural zero roots": the actuator integrator behind the gyro's zero
    at s = 0 is a
    closed-loop root at exactly 0 for every qbar; neither verdict calls it unstable."""
    model = synthetic_pitch_channel()
    loop = open_loop(model, 5e4)
    closed = np.linalg.eigvals(loop.closed_loop_matrix())
    assert np.min(np.abs(closed)) < 1e-9
    result = nyquist(loop)
    assert result.stable and result.eigen_stable
    assert 0.0 in result.imaginary_axis_poles


def _critical_factor(loop: OpenLoop, lo: float, hi: float) -> float:
    def unstable(f: float) -> bool:
        # the fixed root at the origin (trap 1) is left out; any other root with Re > 0 counts
        roots = np.linalg.eigvals(loop.closed_loop_matrix(f))
        return bool(np.max(roots[np.abs(roots) > 1e-6].real) > 0.0)

    assert not unstable(lo) and unstable(hi)
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if not unstable(mid) else (lo, mid)
    return float(np.sqrt(lo * hi))


@pytest.mark.parametrize("qbar", [3e4, 8e4])
def test_gain_margin_equals_eigenvalue_gain_factor(qbar):
    """Independent model: bisection on the gain factor f of the closed-loop eigenvalues of
    A + f*gain*B C, same model and qbar. The smallest upward gain margin is the factor at
    which the closed loop first goes unstable; agreement 1e-6 dB (bisection to 1e-12)."""
    loop = open_loop(synthetic_pitch_channel(), qbar)
    margins = loop_margins(loop)
    upward = min(g.db for g in margins.gain_margins if g.db > 0)
    factor = _critical_factor(loop, 1.0, 10 ** (upward / 20) * 4)
    assert 20 * np.log10(factor) == pytest.approx(upward, abs=1e-6)


def test_notch_turns_bending_mode_from_phase_to_gain_stabilised():
    """Design check (issue 6, item 5): on the synthetic channel at 100 kPa the 12 Hz bending
    mode's resonance rises above 0 dB (phase-stabilised); a notch at 12 Hz (depth
    z_z/z_p = 0.04, -28 dB) puts its peak below 0 dB (gain-stabilised). The peak must fall by
    at least 15 dB (of the notch's 28 dB depth, some is lost to its phase lag moving the
    crossover)."""
    w = 2 * np.pi * 12.0
    plain = loop_margins(open_loop(synthetic_pitch_channel(), 1e5))
    notched = loop_margins(open_loop(synthetic_pitch_channel(notch_frequency=w), 1e5))
    (before,) = [m for m in plain.modes if m.branch == "bending-1"]
    (after,) = [m for m in notched.modes if m.branch == "bending-1"]
    assert before.kind == "phase" and before.peak_db > 0.0
    assert after.kind == "gain" and after.peak_db < 0.0
    assert before.peak_db - after.peak_db > 15.0
    assert any(p.branch == "bending-1" for p in plain.phase_margins)
    assert not any(p.branch == "bending-1" for p in notched.phase_margins)


@pytest.mark.parametrize("k", [-30.0, -3.0, -0.5, 0.5, 3.0, 30.0])
def test_undamped_mode_on_the_axis_is_indented(k):
    """Independent model: eigenvalues of A + k B C. L = k (s + 0.5) / ((s^2 + 4)(s + 1) s)
    has open-loop poles at 0 and +-2j on the axis (an undamped mode and an integrator, both
    indented around); Z = N + P must equal the closed-loop eigenvalue count, either sign."""
    import scipy.signal

    den = np.polymul(np.polymul([1.0, 0.0, 4.0], [1.0, 1.0]), [1.0, 0.0])
    A, B, C, _ = scipy.signal.tf2ss([1.0, 0.5], den)
    loop = OpenLoop(A, B.ravel(), -C.ravel(), k)
    result = nyquist(loop)
    assert np.allclose(sorted(result.imaginary_axis_poles), [0.0, 2.0], atol=1e-6)
    closed = np.linalg.eigvals(loop.closed_loop_matrix())
    assert result.closed_loop_unstable_poles == int(np.sum(closed.real > 1e-9))
    assert result.stable == result.eigen_stable


def _modal_loop(rng, modes, min_log_damping):
    """A random loop of lightly damped modes (damping 10^-3..10^-1, 1-1000 rad/s) in a
    random basis, with random coupling: the structure of a multi-mode ASE loop."""
    n = 2 * modes
    A = np.zeros((n, n))
    for i in range(modes):
        w, z = 10 ** rng.uniform(0, 3), 10 ** rng.uniform(min_log_damping, -1)
        A[2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = [[0, 1], [-w * w, -2 * z * w]]
    A += rng.normal(scale=0.1, size=(n, n)) * rng.uniform(0, 1)
    T = rng.normal(size=(n, n))
    A = T @ A @ np.linalg.inv(T)
    gain = rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-3, 0)
    return OpenLoop(A, rng.normal(size=n), rng.normal(size=n), gain)


@pytest.mark.parametrize("seed", range(30))
def test_lightly_damped_multi_mode_loops(seed):
    """Independent model: closed-loop eigenvalues. Loops of 3-20 lightly damped modes
    (6-40 states), where a resonance narrower than any log grid's step must not be
    stepped over (a full turn of 1 + L between two samples looks like none): Z = N + P
    equals the count of closed-loop eigenvalues with Re > 0."""
    rng = np.random.default_rng(1000 + seed)
    loop = _modal_loop(rng, int(rng.integers(3, 21)), -3)
    closed = np.linalg.eigvals(loop.closed_loop_matrix())
    assume_ok = np.min(np.abs(closed.real)) > 1e-6
    if not assume_ok:
        pytest.skip("closed-loop root on the axis to 1e-6: ill-posed count")
    result = nyquist(loop)
    assert not result.marginal
    assert result.closed_loop_unstable_poles == int(np.sum(closed.real > 0))


def test_crossings_match_a_brute_force_grid():
    """Independent model: L from the eigen-decomposition (a sum of modal residues, fine for
    this diagonalisable loop) on a dense 2e5-point log grid; its sign changes of log|L| and
    of Im L (with Re L < 0) on a 24-state lightly damped loop equal the crossings we report."""
    from servoelastic.margins.frequency_response import default_frequency_range

    rng = np.random.default_rng(7)
    loop = _modal_loop(rng, 12, -2)
    margins = loop_margins(loop)
    lo, hi = default_frequency_range(loop)
    w = np.geomspace(lo, hi, 200_000)
    poles, V = np.linalg.eig(loop.A)
    residues = -loop.gain * (loop.C @ V) * np.linalg.solve(V, loop.B)
    L = (residues[None, :] / (1j * w[:, None] - poles[None, :])).sum(axis=1)
    log_mag = np.log(np.abs(L))
    gain_crossings = int(np.sum(np.sign(log_mag[:-1]) * np.sign(log_mag[1:]) < 0))
    i = np.flatnonzero(np.sign(L.imag[:-1]) * np.sign(L.imag[1:]) < 0)
    phase_crossings = int(np.sum((L.real[i] < 0) & (L.real[i + 1] < 0)))
    assert len(margins.phase_margins) == gain_crossings > 0
    assert len(margins.gain_margins) == phase_crossings > 0
