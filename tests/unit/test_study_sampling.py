"""Study sampling: sample i is a pure function of (seed, i); each distribution's draws."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from servoelastic.case.study import StudySection
from servoelastic.errors import CaseError
from servoelastic.study.parameters import (
    design_from_section,
    nominal_value,
    sample_assignments,
    sample_overrides,
)
from servoelastic.study.sampling import Design, GridAxis, Parameter, sample_values


def _design(samples: int = 50, seed: int = 7) -> Design:
    return Design(
        samples=samples,
        seed=seed,
        parameters=(
            Parameter("a", "uniform", (("low", 2.0), ("high", 3.0))),
            Parameter("b", "normal", (("mean", 1.0), ("std", 0.1)), "factor"),
            Parameter("c", "lognormal", (("median", 4.0), ("sigma", 0.2))),
            Parameter(
                "d", "truncnormal", (("mean", 0.0), ("std", 1.0), ("low", -0.5), ("high", 2.0))
            ),
        ),
    )


def test_sample_is_the_spawned_child_of_the_seed() -> None:
    """Sample i's uniforms are those of SeedSequence(seed).spawn(n)[i], mapped by the ppf."""
    design = _design()
    children = np.random.SeedSequence(7).spawn(design.samples)
    for i in (0, 13, 49):
        u = np.random.default_rng(children[i]).random(4)
        expected = (
            2.0 + u[0],
            stats.norm.ppf(u[1], 1.0, 0.1),
            4.0 * np.exp(0.2 * stats.norm.ppf(u[2])),
            stats.truncnorm.ppf(u[3], -0.5, 2.0),
        )
        assert sample_values(design, i) == pytest.approx(expected, rel=1e-12)


def test_sample_does_not_depend_on_order_or_count() -> None:
    forward = [sample_values(_design(), i) for i in range(50)]
    backward = [sample_values(_design(), i) for i in reversed(range(50))][::-1]
    assert forward == backward
    # more samples in the study do not change the first ones; another seed does
    assert [sample_values(_design(samples=500), i) for i in range(50)] == forward
    assert sample_values(_design(seed=8), 0) != forward[0]


def test_distributions_respect_their_support_and_centre() -> None:
    values = np.array([sample_values(_design(samples=2000), i) for i in range(2000)])
    assert values[:, 0].min() >= 2.0 and values[:, 0].max() <= 3.0
    assert values[:, 3].min() >= -0.5 and values[:, 3].max() <= 2.0
    # sampling error of the mean of 2000 normal draws: 0.1 / sqrt(2000) = 0.0022
    assert values[:, 1].mean() == pytest.approx(1.0, abs=0.01)
    assert np.median(values[:, 2]) == pytest.approx(4.0, rel=0.03)
    # the uniforms of different parameters are not the same stream
    assert abs(np.corrcoef(values[:, 0], values[:, 1])[0, 1]) < 0.1


def test_grid_is_c_order_last_key_fastest() -> None:
    design = Design(
        4 * 3, 0, grid=(GridAxis("x", (1.0, 2.0, 3.0, 4.0)), GridAxis("y", (5.0, 6.0, 7.0)))
    )
    assert sample_values(design, 0) == (1.0, 5.0)
    assert sample_values(design, 1) == (1.0, 6.0)
    assert sample_values(design, 3) == (2.0, 5.0)
    with pytest.raises(IndexError):
        sample_values(design, 12)


def test_factor_scales_a_whole_table_and_values_are_exact() -> None:
    document = {
        "structure": {"bending_stiffness": [1.0, 2.0, 4.0]},
        "control": {"pitch": {"gain": 0.1}},
    }
    design = Design(
        1,
        0,
        parameters=(
            Parameter(
                "structure.bending_stiffness", "normal", (("mean", 1.0), ("std", 0.1)), "factor"
            ),
            Parameter("control.pitch.gain", "uniform", (("low", 0.0), ("high", 1.0))),
        ),
    )
    strings = sample_overrides(design, document, (1.5, 0.1234567890123))
    assert strings == (
        "structure.bending_stiffness=[1.5, 3.0, 6.0]",
        "control.pitch.gain=0.1234567890123",
    )
    with pytest.raises(CaseError, match="does not exist"):
        nominal_value(document, "structure.torsional_stiffness")


def test_a_samples_parsed_overrides_give_the_document_of_its_text() -> None:
    """``sample_assignments`` (what a sample applies) against ``sample_overrides`` (its
    ``--set`` text, parsed as ``--set`` is): the same document, value for value and type
    for type, over values whose ``repr`` is long (a float reads back exactly)."""
    from servoelastic.case.load import apply_overrides

    stiffness = (("mean", 1.0), ("std", 0.1))
    document = {
        "structure": {"bending_stiffness": [1.0, 2.0, 4.0]},
        "control": {"pitch": {"gain": 0.1}},
        "aerodynamics": {"fin_set": [{"span": 0.2}, {"span": 0.3}]},
    }
    design = Design(
        20,
        3,
        parameters=(
            Parameter("structure.bending_stiffness", "normal", stiffness, "factor"),
            Parameter("control.pitch.gain", "uniform", (("low", 0.0), ("high", 1.0))),
            Parameter("aerodynamics.fin_set.1.span", "uniform", (("low", 0.1), ("high", 0.5))),
        ),
    )
    for i in range(design.samples):
        values = sample_values(design, i)
        parsed = apply_overrides(document, sample_assignments(design, document, values))
        text = apply_overrides(document, sample_overrides(design, document, values))
        assert repr(parsed) == repr(text)
        assert parsed["aerodynamics"]["fin_set"][0] is document["aerodynamics"]["fin_set"][0]
    assert document["aerodynamics"]["fin_set"][1]["span"] == 0.3  # never changed


def test_a_parsed_override_on_a_missing_path_names_it() -> None:
    from servoelastic.case.load import apply_overrides

    with pytest.raises(CaseError, match=r"control\.pitch\.gain=0\.5.*is not a table"):
        apply_overrides({"control": 1.0}, [(["control", "pitch", "gain"], 0.5)])
    with pytest.raises(CaseError, match=r"index 3 does not exist"):
        apply_overrides({"fin_set": [{}]}, [(["fin_set", 3], 0.5)])


def test_section_checks_name_the_field() -> None:
    with pytest.raises(ValueError, match=r"study.parameter\[0\].std: required"):
        StudySection.model_validate(
            {"parameter": [{"key": "a", "distribution": "normal", "mean": 1.0}]}
        )
    with pytest.raises(ValueError, match=r"study.parameter\[0\].high"):
        StudySection.model_validate(
            {"parameter": [{"key": "a", "distribution": "uniform", "low": 1.0, "high": 1.0}]}
        )
    with pytest.raises(ValueError, match="not a parameter of distribution"):
        StudySection.model_validate(
            {
                "parameter": [
                    {"key": "a", "distribution": "uniform", "low": 0.0, "high": 1.0, "std": 1.0}
                ]
            }
        )
    grid = StudySection.model_validate(
        {
            "grid": [
                {"key": "a", "start": 0.0, "stop": 1.0, "points": 3},
                {"key": "b", "values": [1.0, 2.0]},
            ]
        }
    )
    assert design_from_section(grid).samples == 6
    with pytest.raises(CaseError, match="one sample per grid point"):
        design_from_section(grid, samples=5)


@pytest.mark.parametrize(
    ("parameter", "public"),
    [
        (
            Parameter("a", "normal", (("mean", 1.0), ("std", 0.05))),
            lambda u: stats.norm.ppf(u, loc=1.0, scale=0.05),
        ),
        (
            Parameter("a", "normal", (("mean", -3e5), ("std", 2e4))),
            lambda u: stats.norm.ppf(u, loc=-3e5, scale=2e4),
        ),
        (
            Parameter("a", "lognormal", (("median", 4.0), ("sigma", 0.2))),
            lambda u: stats.lognorm.ppf(u, s=0.2, scale=4.0),
        ),
        (
            Parameter("a", "uniform", (("low", 0.0), ("high", 0.05))),
            lambda u: stats.uniform.ppf(u, loc=0.0, scale=0.05),
        ),
        (
            Parameter("a", "uniform", (("low", -2.0), ("high", 3.5))),
            lambda u: stats.uniform.ppf(u, loc=-2.0, scale=5.5),
        ),
    ],
)
def test_the_written_out_quantiles_are_scipys_to_the_bit(parameter, public) -> None:
    u = np.random.default_rng(4).random(20000)
    u = np.concatenate([u, [1e-300, 1e-12, 0.5, 1.0 - 1e-12]])
    assert np.array_equal(parameter.quantile(u), public(u))
    assert all(parameter.quantile(u[k : k + 1])[0] == public(u[k]) for k in range(50))


def test_a_degenerate_scale_is_left_to_scipy() -> None:
    # scipy gives NaN for a zero or negative scale; the written-out form must not differ
    for parameter in (
        Parameter("a", "normal", (("mean", 1.0), ("std", 0.0))),
        Parameter("a", "uniform", (("low", 1.0), ("high", 1.0))),
        Parameter("a", "lognormal", (("median", 1.0), ("sigma", 0.0))),
    ):
        with np.errstate(invalid="ignore"):  # scipy's own inf * 0 at the support's ends
            assert np.isnan(parameter.quantile(np.array([0.3]))[0])
