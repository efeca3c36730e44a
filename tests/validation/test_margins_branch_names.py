"""Margin rows of the bundled example are named by the closed-loop root that goes unstable.

Independent model: the eigenvalues of the example's own closed loop changed by each row's
margin. A gain margin ``GM`` at ``omega_c`` means the loop closed at ``10^(GM/20)`` times the
gain has a root at ``j omega_c``; a phase margin ``PM`` means the loop closed with its transfer
times ``e^(-j PM)`` has one. Each test asserts that the root carrying the row's branch name
is that root.

Tolerance on "on the axis": ``1e-6 * omega_c``. The crossings are solved by Brent's method
to 1e-13 in ``log omega``, so the changed closed loop has its root on the axis to rounding
times the root's condition number (observed below 1e-10 relative on these loops); 1e-6
leaves four decades for that, and every test also checks that the next root is at least
1e-3 * omega_c away, so a root of the wrong name cannot pass.
"""

import numpy as np
import pytest

AXIS_RTOL = 1e-6
GAP_RTOL = 1e-3
DYNAMIC_PRESSURES = (2e4, 6e4, 1e5)  # Pa: below, at and above the operating point


@pytest.fixture(scope="module")
def example():
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models
    from servoelastic.margins.study import analyse_loop

    vehicle = load_case(None)
    models = build_loop_models(vehicle)
    grid = vehicle.analysis.dynamic_pressure.values()
    # yaw is the pitch plane mirrored with the same matrices: pitch stands for both
    channels = {name: models[name] for name in ("pitch", "roll")}
    analyses = {
        (name, q): analyse_loop(model, q, naming_grid=grid)
        for name, model in channels.items()
        for q in DYNAMIC_PRESSURES
    }
    return vehicle, channels, grid, analyses


def _path(grid, q):
    return np.append(grid[grid < q], q)


def _named_roots(sweep, name, index):
    """Both members of the named branch (a pair and its conjugate, or one real root)."""
    labels = [name, name + " (conj)"]
    return [
        sweep.roots[index, sweep.branch_labels.index(lab)]
        for lab in labels
        if lab in sweep.branch_labels
    ]


def _check_on_axis(candidates, all_roots, omega):
    miss = min(abs(r - 1j * omega) for r in candidates)
    assert miss <= AXIS_RTOL * omega, miss
    others = sorted(abs(np.asarray(all_roots) - 1j * omega))[1]
    assert others >= GAP_RTOL * omega


@pytest.mark.parametrize("channel", ["pitch", "roll"])
@pytest.mark.parametrize("q", DYNAMIC_PRESSURES)
def test_gain_rows_name_the_root_on_the_axis_at_the_scaled_gain(example, channel, q):
    """For every gain-margin row: the eigenvalue sweep of the loop closed at
    ``gain * 10^(GM/20)`` (the sweep ``servoelastic run --set control.<ch>.gain=...`` makes,
    on the case's grid up to the row's qbar) has, in the branch of the row's name, the root
    ``j omega_c``."""
    from servoelastic.stability.sweep import sweep_roots

    _, models, grid, analyses = example
    model = models[channel]
    rows = analyses[(channel, q)].margins.gain_margins
    assert rows
    for row in rows:
        scaled = model.with_gain(model.loop.gain * 10 ** (row.db / 20))
        path = _path(grid, q)
        sweep = sweep_roots(scaled, path)
        index = path.size - 1
        _check_on_axis(_named_roots(sweep, row.branch, index), sweep.roots[index], row.frequency)


def _continued(matrix_at, phases, start):
    """Nearest-neighbour continuation of one root through ``matrix_at(phases)`` (a finer,
    simpler path-follower than the code's tracker: the independent check)."""
    values = np.linalg.eigvals(matrix_at(phases))
    root = start
    for row in values:
        root = row[int(np.argmin(np.abs(row - root)))]
    return root, values[-1]


@pytest.mark.parametrize("channel", ["pitch", "roll"])
@pytest.mark.parametrize("q", DYNAMIC_PRESSURES)
def test_phase_rows_name_the_root_the_phase_rotation_puts_on_the_axis(example, channel, q):
    """For every phase-margin row: the roots of the row's name in the nominal sweep at qbar,
    continued in the phase lag from 0 to PM in 0.1 deg steps (20 times finer than the
    code's continuation, nearest-neighbour), reach ``j omega_c`` in the closed loop
    ``A + e^(-j PM) gain B C``."""
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.stability.sweep import sweep_roots

    _, models, grid, analyses = example
    model = models[channel]
    loop = open_loop(model, q)
    product = loop.gain * np.outer(loop.B, loop.C)
    path = _path(grid, q)
    nominal = sweep_roots(model, path)
    rows = analyses[(channel, q)].margins.phase_margins
    assert rows
    for row in rows:
        phases = np.radians(np.linspace(0.0, row.deg, int(abs(row.deg) / 0.1) + 2))

        def matrix_at(phi, product=product):
            return loop.A[None] + np.exp(-1j * phi)[:, None, None] * product[None]

        ends = []
        for start in _named_roots(nominal, row.branch, path.size - 1):
            end, final = _continued(matrix_at, phases, start)
            ends.append(end)
        _check_on_axis(ends, final, row.frequency)


def test_roll_loop_crossing_is_its_sensor_root_not_torsion_1(example):
    """The bundled example's roll gain margin near 8.9 Hz (about 20 dB at 60 kPa) was named
    torsion-1 (nearest airframe pole in frequency; torsion-1 is at about 145 Hz). The root
    that reaches the axis at the raised gain is the roll loop's sensor root: the row says
    so, and it is held to the rigid (loop) row of the clearance, not the aeroelastic one."""
    from servoelastic.margins.clearance import requirement_class

    vehicle, _, _, analyses = example
    (row,) = [g for g in analyses[("roll", 6e4)].margins.gain_margins if g.frequency_hz < 20]
    assert 8.5 < row.frequency_hz < 9.5 and row.db > 10.0
    assert row.branch == "sensor"
    low = vehicle.requirements.low_frequency_hz
    assert requirement_class(row.branch, row.frequency_hz, low) == "rigid"


def test_margin_row_at_a_flutter_onset_has_the_instability_name(example):
    """Where the nominal sweep finds a flutter onset (the instabilities table), the margin
    row there has a gain margin of 0 dB at the flutter frequency: it carries the same
    branch name as the instability."""
    from servoelastic.margins.study import analyse_loop
    from servoelastic.stability.crossings import find_instabilities
    from servoelastic.stability.sweep import sweep_roots

    _, models, grid, _ = example
    model = models["pitch"]
    onsets = [i for i in find_instabilities(model, sweep_roots(model, grid)) if i.kind == "flutter"]
    assert onsets
    first = onsets[0]
    rows = analyse_loop(model, first.dynamic_pressure, naming_grid=grid).margins.gain_margins
    (row,) = [g for g in rows if abs(g.frequency_hz - first.frequency_hz) < 1e-3]
    assert abs(row.db) < 1e-3
    assert row.branch == first.branch


@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_scaled_gain_sweep_finds_each_row_with_its_name(example, channel):
    """At 60 kPa, for every gain row: the eigenvalue sweep at ``gain * 10^(GM/20)`` on a grid
    of its own (0-121 kPa, 100 points, 60 kPa not a grid point) finds a crossing of the axis
    at 60 kPa and the row's frequency, under the row's branch name: the margins and the
    instabilities tables agree."""
    from servoelastic.stability.crossings import find_instabilities
    from servoelastic.stability.sweep import sweep_roots

    _, models, _, analyses = example
    model = models[channel]
    grid = np.linspace(0.0, 1.21e5, 100)
    for row in analyses[(channel, 6e4)].margins.gain_margins:
        scaled = model.with_gain(model.loop.gain * 10 ** (row.db / 20))
        found = [
            i
            for i in find_instabilities(scaled, sweep_roots(scaled, grid))
            if i.kind == "flutter"
            and i.dynamic_pressure == pytest.approx(6e4, rel=1e-6)
            and i.frequency_hz == pytest.approx(row.frequency_hz, rel=1e-6)
        ]
        assert [i.branch for i in found] == [row.branch]


@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_gain_study_names_each_row_root_alike(example, channel):
    """At 60 kPa: a gain study over the rows' scaled gains (its cheap eigenvalue-only
    tracking, keep_roots) has, at each row's gain, the root j omega_c in the branch of the
    row's name."""
    from servoelastic.stability.gain_study import gain_study

    _, models, grid, analyses = example
    model = models[channel]
    rows = analyses[(channel, 6e4)].margins.gain_margins
    gains = [model.loop.gain * 10 ** (row.db / 20) for row in rows]
    path = _path(grid, 6e4)
    study = gain_study(model, gains, path, keep_roots=True)
    for k, row in enumerate(rows):
        labels = study.branch_labels[k]
        named = [
            study.roots[k, -1, labels.index(lab)]
            for lab in (row.branch, row.branch + " (conj)")
            if lab in labels
        ]
        _check_on_axis(named, study.roots[k, -1], row.frequency)
