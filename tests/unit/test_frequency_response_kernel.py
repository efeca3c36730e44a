"""The margins do not depend on how ``L(j omega)`` is evaluated.

Independent implementation: a dense LU solve of ``(j omega I - A) x = B`` per frequency on
the original state matrix (``np.linalg.solve``: no Schur reduction, no triangular
substitution). Both are backward stable, so their responses differ by rounding times the
condition number; the crossings, found by Brent's method to 1e-13 in ``log omega``, then
agree to 1e-9 relative (the tolerance issue 16 asks for). Each comparison checks that the
dense evaluator really ran, so it cannot pass by comparing the kernel with itself.
"""

import importlib

import numpy as np
import pytest

from servoelastic.margins.frequency_response import OpenLoop, SchurLoop, open_loop
from servoelastic.margins.margins import loop_margins

# the package re-exports a function of the module's name: import the module itself
fr = importlib.import_module("servoelastic.margins.frequency_response")

RTOL = 1e-9


class _Dense:
    """``L(s) = -gain C (sI - A)^-1 B`` by one dense LU solve per frequency."""

    calls = 0

    def __init__(self, loop: OpenLoop) -> None:
        self.loop = loop

    def __call__(self, s):
        _Dense.calls += 1
        s_arr = np.asarray(s, dtype=complex)
        n = self.loop.n_states
        M = s_arr.reshape(-1)[:, None, None] * np.eye(n) - self.loop.A
        rhs = np.broadcast_to(self.loop.B.astype(complex), (M.shape[0], n))[..., None]
        with np.errstate(all="ignore"):
            x = np.linalg.solve(M, rhs)[..., 0]
        return (-self.loop.gain * (x @ self.loop.C)).reshape(s_arr.shape)


def _rows(margins):
    gains = [(g.db, g.frequency) for g in margins.gain_margins]
    phases = [(p.deg, p.frequency) for p in margins.phase_margins]
    return np.array(gains).reshape(-1, 2), np.array(phases).reshape(-1, 2)


def _compare(loop, monkeypatch):
    new = _rows(loop_margins(loop))
    with monkeypatch.context() as m:
        m.setattr(SchurLoop, "from_loop", classmethod(lambda cls, lp: _Dense(lp)))
        _Dense.calls = 0
        old = _rows(loop_margins(loop))
        assert _Dense.calls > 0, "the reference run must use the dense evaluator"
    for a, b in zip(new, old, strict=True):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=1e-12)
    return sum(a.shape[0] for a in new)


@pytest.fixture(scope="module")
def example_models():
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    models = build_loop_models(load_case(None))
    return {name: models[name] for name in ("pitch", "roll")}


@pytest.mark.parametrize("channel", ["pitch", "roll"])
@pytest.mark.parametrize("qbar", [2e4, 6e4, 1e5])
def test_example_margins_same_with_a_dense_solve(example_models, channel, qbar, monkeypatch):
    rows = _compare(open_loop(example_models[channel], qbar), monkeypatch)
    assert rows > 0


@pytest.mark.parametrize("seed", range(6))
def test_random_loop_margins_same_with_a_dense_solve(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 30))
    # a stable random matrix with lightly damped pairs, so the loop has crossings
    A = rng.standard_normal((n, n)) / np.sqrt(n) - 1.2 * np.eye(n)
    A = A * rng.uniform(1.0, 50.0)
    loop = OpenLoop(A=A, B=rng.standard_normal(n), C=rng.standard_normal(n), gain=30.0)
    assert _compare(loop, monkeypatch) > 0


def test_single_frequencies_and_blocks_agree():
    """The per-frequency LAPACK path (``ztrtrs``) and the vectorised substitution solve the
    same triangular systems: they agree to rounding (1e-12 relative on a well-conditioned
    random 25-state loop), and each residual of ``(sI - T) x = b`` is at rounding level."""
    rng = np.random.default_rng(7)
    n = 25
    A = rng.standard_normal((n, n)) - 3.0 * np.eye(n)
    evaluate = SchurLoop.from_loop(OpenLoop(A, rng.standard_normal(n), rng.standard_normal(n), 2.0))
    s = 1j * np.logspace(-1, 2, 3 * fr._LOOP_MAX + 1)
    block = evaluate(s)
    single = np.array([evaluate(np.array([sk]))[0] for sk in s])
    np.testing.assert_allclose(single, block, rtol=1e-12)
    x = fr._back_substitution(evaluate.T, evaluate.b, s)
    residual = (s[:, None, None] * np.eye(n) - evaluate.T) @ x[..., None]
    np.testing.assert_allclose(residual[..., 0], np.broadcast_to(evaluate.b, x.shape), atol=1e-12)
    one = fr._one_frequency(evaluate.T, evaluate.b, s[3])
    np.testing.assert_allclose(one, x[3], rtol=1e-12)


def test_a_frequency_on_a_pole_gives_inf_not_an_error():
    """``s`` exactly on an open-loop pole: ``(sI - T)`` is singular; both paths return a
    non-finite value (the callers skip it) instead of raising."""
    A = np.array([[0.0, 1.0], [0.0, -2.0]])  # poles 0 and -2
    evaluate = SchurLoop.from_loop(OpenLoop(A, np.array([0.0, 1.0]), np.array([1.0, 0.0]), 1.0))
    assert not np.isfinite(evaluate(np.array([0.0j]))[0])
    values = evaluate(np.array([0.0j, 1.0j, 2.0j, 3.0j, 4.0j, 5.0j]))
    assert not np.isfinite(values[0]) and np.all(np.isfinite(values[1:]))
    # L(s) = -1/(s (s + 2)) away from the poles: exact
    s = 1j * np.arange(1.0, 6.0)
    np.testing.assert_allclose(values[1:], -1.0 / (s * (s + 2.0)), rtol=1e-14)


def _exact_response(loop: OpenLoop, omega: float) -> complex:
    """``-gain C (j omega I - A)^-1 B`` in exact rational arithmetic: every float of the
    loop and ``omega`` converted exactly (``Fraction``), complex numbers as (re, im) pairs,
    Gaussian elimination without rounding; only the final value is rounded."""
    from fractions import Fraction

    def mul(a, b):
        return (a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0])

    def sub(a, b):
        return (a[0] - b[0], a[1] - b[1])

    def div(a, b):
        d = b[0] * b[0] + b[1] * b[1]
        return ((a[0] * b[0] + a[1] * b[1]) / d, (a[1] * b[0] - a[0] * b[1]) / d)

    zero = (Fraction(0), Fraction(0))
    n = loop.n_states
    w = Fraction(float(omega))
    M = [
        [(Fraction(-float(loop.A[i, j])), w if i == j else Fraction(0)) for j in range(n)]
        for i in range(n)
    ]
    r = [(Fraction(float(v)), Fraction(0)) for v in loop.B]
    for k in range(n):
        p = next(i for i in range(k, n) if M[i][k] != zero)
        M[k], M[p], r[k], r[p] = M[p], M[k], r[p], r[k]
        for i in range(k + 1, n):
            if M[i][k] != zero:
                f = div(M[i][k], M[k][k])
                M[i] = [sub(M[i][j], mul(f, M[k][j])) for j in range(n)]
                r[i] = sub(r[i], mul(f, r[k]))
    x = [zero] * n
    for k in range(n - 1, -1, -1):
        acc = r[k]
        for j in range(k + 1, n):
            acc = sub(acc, mul(M[k][j], x[j]))
        x[k] = div(acc, M[k][k])
    re = sum((Fraction(float(c)) * xi[0] for c, xi in zip(loop.C, x, strict=True)), Fraction(0))
    im = sum((Fraction(float(c)) * xi[1] for c, xi in zip(loop.C, x, strict=True)), Fraction(0))
    g = Fraction(float(loop.gain))
    return complex(float(-g * re), float(-g * im))


@pytest.mark.parametrize("omega", [5.0, 31.203259830094545, 80.0, 196.05586370055704, 500.0])
def test_kernel_against_exact_arithmetic_on_the_bundled_loop(example_models, omega):
    """Validation against exact rational arithmetic (:func:`_exact_response`) on the bundled
    pitch loop at 100 kPa, whose entries span eleven decades (3e-6 to 2e5) and whose
    ``(j omega I - A)`` has condition numbers up to 2e9 (at the gain crossover,
    31.2 rad/s). Tolerance 1e-12 relative: the balanced Schur kernel is observed within
    3e-13 (2e-13 at the crossover); without the balancing the same reduction is 1.2e-10
    off at 31.2 rad/s, so the test fails if the balancing is dropped."""
    loop = open_loop(example_models["pitch"], 1e5)
    value = SchurLoop.from_loop(loop)(np.array([1j * omega]))[0]
    exact = _exact_response(loop, omega)
    assert abs(value - exact) <= 1e-12 * abs(exact)


def test_an_entry_of_1e_minus_233_does_not_unbalance_the_response():
    """Regression (found by the Nyquist property test): ``A = [[0, 3.75e-233], [1, 0]]``,
    ``L(s) = -2 / (s^2 - 3.75e-233)`` exactly. Balancing ``A`` alone scaled a state by
    2^-386 and the response came out as a difference of terms 1e107 times larger than
    itself (a 142-encirclement Nyquist count); the whole system's balancing keeps it exact
    to rounding (1e-12 relative here, where ``|s|`` is far above the poles' 6e-117)."""
    from servoelastic.margins.nyquist import nyquist

    A = np.array([[0.0, 3.752276743867771e-233], [1.0, 0.0]])
    loop = OpenLoop(A, np.array([1.0, 0.0]), np.array([0.0, 2.0]), 1.0)
    s = 1j * np.array([1e-50, 1e-9, 1e-3, 1.0, 1e3])
    np.testing.assert_allclose(SchurLoop.from_loop(loop)(s), -2.0 / (s * s - A[0, 1]), rtol=1e-12)
    result = nyquist(loop)
    assert not result.marginal and result.closed_loop_unstable_poles == 1  # +-sqrt(2)


def test_a_balancing_scale_that_underflows_leaves_the_loop_unbalanced():
    """A state coupled to the rest only through a denormal entry: LAPACK's balancing of the
    system scales it by a factor that underflows to zero relative to the input's. The loop
    is then left unbalanced (scale 1) and ``L(s) = -1e-300 / (s - 1)`` stays exact; scaled
    by 0 it would be nan."""
    A = np.array([[1.0, -1.0], [0.0, 5e-324]])
    loop = OpenLoop(A, np.array([1e-300, 0.0]), np.array([1.0, 5e-324]), 1.0)
    np.testing.assert_array_equal(fr._balancing(loop), np.ones(2))
    s = 1j * np.array([0.1, 1.0, 10.0])
    np.testing.assert_allclose(SchurLoop.from_loop(loop)(s), -1e-300 / (s - 1.0), rtol=1e-12)


def test_schur_loop_at_one_frequency_is_the_resolvent_and_a_pole_is_unwarned_nan() -> None:
    """``L(s) = -gain c (sI - T)^-1 b`` on a hand-made 2-state triangular ``T`` against
    ``numpy.linalg.solve`` (1e-14); at the open-loop pole ``s = -2`` exactly, the array
    path's non-finite value without a RuntimeWarning (warnings are errors here)."""
    import warnings

    T = np.array([[-1.0, 0.5], [0.0, -2.0]], dtype=complex)
    b, c = np.array([1.0, 1.0], dtype=complex), np.array([1.0, 2.0], dtype=complex)
    loop = SchurLoop(T=T, b=b, c=c, gain=0.5)
    s = 0.3 + 1.0j
    by_hand = -0.5 * (c @ np.linalg.solve(s * np.eye(2) - T, b))
    assert loop.at(s) == pytest.approx(by_hand, rel=1e-14)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        value = loop.at(-2.0 + 0.0j)
    assert not np.isfinite(value)
