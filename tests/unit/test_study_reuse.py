"""A chunk's reuse gives every sample the quantities it would get computed afresh.

Independent computation: :func:`servoelastic.study.evaluate.channel_quantities` with a new
``Reuse`` per sample (nothing carried over), on the bundled example (pitch, yaw, roll) at a
sequence of samples of the pitch gain and the bending stiffness (a factor on the table, as
``applies = "factor"`` gives it), a tapered stiffness and a mass change. The onsets and
margins must agree to 1e-9 relative: a scaled stiffness reuses the solved shapes, which two
solves reproduce to their own convergence of about 1e-10 (tests/unit/test_structure_reuse.py);
all else is the same arithmetic.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.case.load import bundled_case_path, load_case, load_case_document, read_toml
from servoelastic.model.build import channel_models
from servoelastic.study.evaluate import channel_quantities
from servoelastic.study.reuse import Reuse, channel_names, nominal_reuse, yaw_mirrors_pitch

FAST = ["analysis.dynamic_pressure.points=41"]


def _samples():
    document = read_toml(bundled_case_path())
    nominal = document["structure"]["bending_stiffness"]
    out = []
    for gain, factor in ((0.02, 1.0), (0.03, 0.95), (0.03, 1.1), (0.01, 1.1), (0.04, 0.9)):
        table = [float(v) * factor for v in nominal]
        sets = [*FAST, f"control.pitch.gain={gain!r}", f"structure.bending_stiffness={table!r}"]
        out.append(load_case_document(document, "example", sets))
    tapered = [float(v) * (0.9 + 0.05 * k) for k, v in enumerate(nominal)]
    out.append(
        load_case_document(document, "example", [*FAST, f"structure.bending_stiffness={tapered!r}"])
    )
    heavier = [float(v) * 1.1 for v in document["structure"]["mass_per_length"]]
    out.append(
        load_case_document(document, "example", [*FAST, f"structure.mass_per_length={heavier!r}"])
    )
    return out


def _close(a, b) -> None:
    assert a.keys() == b.keys()
    for channel in a:
        for name, value in a[channel].items():
            other = b[channel][name]
            assert (value is None) == (other is None), (channel, name)
            if value is not None:
                assert value == pytest.approx(other, rel=1e-9), (channel, name)


def test_reused_quantities_equal_fresh_ones() -> None:
    samples = _samples()
    shared = nominal_reuse(load_case(None, FAST))
    for vehicle in samples:
        _close(channel_quantities(vehicle, shared), channel_quantities(vehicle, Reuse()))
    # what was reused: the nominal frequencies scaled for four factor samples (1.0 too), the
    # modes whole for the fifth (the stiffness of the one before), the roll channel for
    # every sample that changed neither torsion nor the CG, the aerodynamics too
    assert shared.hits["scaled_modes"] == 4 and shared.hits["modes"] == 1
    assert shared.hits["channels"] >= 5
    assert shared.hits["aero"] >= 5


def test_a_changed_gain_is_not_reused() -> None:
    first, second = _samples()[:2]
    shared = Reuse()
    a = channel_quantities(first, shared)
    b = channel_quantities(replace(second, structure=first.structure), shared)
    assert a["pitch"] != b["pitch"]  # a gain of 0.03 against 0.02
    assert a["roll"] == b["roll"]


def test_yaw_is_pitch_without_being_built() -> None:
    vehicle = load_case(None, FAST)
    from servoelastic.aero.model import aerodynamics
    from servoelastic.model.channel import same_model
    from servoelastic.structure.modes import free_free_modes

    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    models = channel_models(vehicle, modes, aero)
    assert yaw_mirrors_pitch(vehicle, aero)
    assert same_model(models["pitch"], models["yaw"])  # what the shortcut stands for
    # a yaw loop of its own gain: built, and its quantities are its own
    yaw = replace(vehicle.control["pitch"], channel="yaw", gain=2 * vehicle.control["pitch"].gain)
    other = replace(vehicle, control={**vehicle.control, "yaw": yaw})
    assert not yaw_mirrors_pitch(other, aero)
    got = channel_quantities(other)
    assert got["yaw"] != got["pitch"]
    spinning = load_case(None, [*FAST, "flight.roll_rate=20"])
    assert not yaw_mirrors_pitch(spinning, aero)


@pytest.mark.parametrize(
    "sets",
    [[], ["flight.roll_rate=20"], ["analysis.torsion_modes=0", "control.roll.enabled=false"]],
)
def test_channel_names_are_those_channel_models_builds(sets) -> None:
    from servoelastic.aero.model import aerodynamics
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, [*FAST, *sets])
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    assert channel_names(vehicle, modes) == tuple(channel_models(vehicle, modes, aero))
    assert np.all([isinstance(n, str) for n in channel_names(vehicle, modes)])


def test_a_chunk_gives_the_same_rows_whatever_ran_before(tmp_path) -> None:
    """The scaled modes start from the nominal case's, never from an earlier sample's: a
    chunk's rows are bit for bit the same first in a process or after other chunks (so a
    study's rows do not depend on how its chunks fall on workers)."""
    from servoelastic.study import reuse as reuse_module
    from servoelastic.study.evaluate import evaluate_chunk
    from servoelastic.study.run import prepare_study

    case = tmp_path / "study.toml"
    case.write_text(bundled_case_path().read_text() + STUDY)
    spec = prepare_study(case, [*FAST, "analysis.bending_modes=2"])
    reuse_module.clear_reuse()
    first = evaluate_chunk(spec, 1)
    evaluate_chunk(spec, 0)
    again = evaluate_chunk(spec, 1)
    assert again == first
    reuse_module.clear_reuse()
    assert evaluate_chunk(spec, 1) == first
    (hits,) = [r.hits for r in reuse_module._stores().values()]
    assert hits["scaled_modes"] >= 2


def test_each_thread_has_its_own_reuse() -> None:
    """A Dask worker may run two chunks at once on two threads: they must not share the
    mutable store (one thread's modes under the other's key)."""
    import threading

    from servoelastic.study import reuse as reuse_module

    made: list[object] = []

    def worker() -> None:
        made.append(reuse_module.process_reuse(b"case", lambda: None))
        made.append(reuse_module.process_reuse(b"case", lambda: None))

    threads = [threading.Thread(target=worker) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert made[0] is made[1] and made[2] is made[3]  # one store per thread, kept
    assert made[0] is not made[2]


STUDY = """
[study]
seed = 3
samples = 6
chunk_size = 3
[[study.parameter]]
key = "control.pitch.gain"
distribution = "uniform"
low = 0.01
high = 0.04
[[study.parameter]]
key = "structure.bending_stiffness"
distribution = "normal"
mean = 1.0
std = 0.05
applies = "factor"
"""


def test_a_built_yaw_equal_to_pitch_reuses_pitch(monkeypatch) -> None:
    """With thrust yaw is built (its thrust terms are per plane), and when its model equals
    pitch's its quantities are pitch's, computed once."""
    from servoelastic.study import evaluate

    vehicle = load_case(None, [*FAST, "propulsion.thrust=20000"])
    assert vehicle.propulsion is not None and not yaw_mirrors_pitch(vehicle, None)
    computed: list[str] = []
    real = evaluate._quantities

    def counted(model, grid, q_operating):
        computed.append(model.channel)
        return real(model, grid, q_operating)

    monkeypatch.setattr(evaluate, "_quantities", counted)
    got = channel_quantities(vehicle)
    assert got["yaw"] == got["pitch"]
    assert "yaw" not in computed and "pitch" in computed


def test_a_change_each_stage_reads_is_computed_again() -> None:
    """One sample after another, each changing one more input a reuse key must hold (the
    Mach number and the CG for the aerodynamics, the grid and the operating dynamic pressure for the
    quantities, the torsion mode count for the modes): every one gets the quantities a
    fresh ``Reuse`` computes (1e-9, as above)."""
    document = read_toml(bundled_case_path())
    masses = [
        float(v) * (1.0 + 0.02 * k) for k, v in enumerate(document["structure"]["mass_per_length"])
    ]
    changes = [[]]
    for change in (
        "flight.mach=4.5",  # the aerodynamics only (A1; the CG and the shapes unchanged)
        f"structure.mass_per_length={masses!r}",  # the CG moves
        "requirements.operating_dynamic_pressure=3.0e4",
        "analysis.dynamic_pressure.stop=3.5e5",  # the grid (below the pitch divergence)
        "analysis.torsion_modes=1",
    ):
        changes.append([*changes[-1], change])  # each on top of the ones before
    shared = nominal_reuse(load_case(None, FAST))
    before = None
    for sets in changes:
        vehicle = load_case_document(document, "example", [*FAST, *sets])
        got = channel_quantities(vehicle, shared)
        _close(got, channel_quantities(vehicle, Reuse()))
        assert got != before, sets  # each change changes some quantity
        before = got


def test_a_new_study_replaces_the_worker_s_reuse() -> None:
    from servoelastic.study import reuse as reuse_module

    reuse_module.clear_reuse()
    first = reuse_module.process_reuse(b"study 1", lambda: None)
    assert reuse_module.process_reuse(b"study 1", lambda: None) is first
    second = reuse_module.process_reuse(b"study 2", lambda: None)
    assert second is not first and list(reuse_module._stores()) == [b"study 2"]
    reuse_module.clear_reuse()


def test_the_model_key_holds_the_matrices_the_loop_gain_and_the_extras() -> None:
    """``model_key``'s contract: a change of ``A1`` alone, of the loop's gain alone (its
    matrices kept) or of an extra (the grid, the operating dynamic pressure) is another key."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.study.reuse import model_key

    vehicle = load_case(None, FAST)
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch"]
    assert model.loop is not None
    key = model_key(model, b"grid", 6.0e4)
    assert model_key(model, b"grid", 6.0e4) == key
    assert model_key(replace(model, A1=2.0 * model.A1), b"grid", 6.0e4) != key
    other_gain = replace(model, loop=replace(model.loop, gain=model.loop.gain * 1.5))
    assert model_key(other_gain, b"grid", 6.0e4) != key
    assert model_key(model, b"grid", 3.0e4) != key
    assert model_key(model, b"other grid", 6.0e4) != key
