"""From a case's ``[study]`` section to a :class:`Design`, and from a sample to ``--set``.

A sample is applied to the case as ``--set dotted.key=value`` strings, through exactly the
path of the command line (:func:`servoelastic.case.load.apply_overrides`): a sample's numbers
equal a plain ``servoelastic run`` with those ``--set`` values. A factor on an array key
(``applies = "factor"``) scales the whole nominal table.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from servoelastic.case.load import override_path, parse_override
from servoelastic.case.overrides import toml_value
from servoelastic.case.study import DISTRIBUTION_FIELDS, StudySection
from servoelastic.errors import CaseError, format_value
from servoelastic.study.sampling import Design, GridAxis, Parameter


def design_from_section(
    section: StudySection, samples: int | None = None, seed: int | None = None
) -> Design:
    """The study design of ``[study]``, with ``--samples`` / ``--seed`` taking precedence.

    Raises
    ------
    CaseError
        For a section without parameters or grid, or a grid with ``--samples``.
    """
    if not section.parameter and not section.grid:
        raise CaseError(
            "study: the section has no [[study.parameter]] and no [[study.grid]]: nothing to vary"
        )
    if section.grid:
        axes = tuple(GridAxis(g.key, g.axis(), g.applies) for g in section.grid)
        count = 1
        for axis in axes:
            count *= len(axis.values)
        if samples is not None and samples != count:
            raise CaseError(
                f"--samples = {samples}: a grid study has one sample per grid point ({count})"
            )
        return Design(samples=count, seed=section.seed, grid=axes)
    parameters = tuple(
        Parameter(
            key=p.key,
            distribution=p.distribution,
            shape=tuple(
                (name, float(getattr(p, name))) for name in DISTRIBUTION_FIELDS[p.distribution]
            ),
            applies=p.applies,
        )
        for p in section.parameter
    )
    return Design(
        samples=section.samples if samples is None else samples,
        seed=section.seed if seed is None else seed,
        parameters=parameters,
    )


def nominal_value(document: Mapping[str, Any], key: str) -> Any:
    """The value at dotted ``key`` in the (unvalidated) case ``document``.

    Raises
    ------
    CaseError
        When the key does not exist.
    """
    parts = override_path(key)
    if any(p == "" for p in parts):
        raise CaseError(f"study key {key!r}: empty part in the key")
    node: Any = document
    for depth, part in enumerate(parts):
        where = ".".join(str(p) for p in parts[: depth + 1])
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                raise CaseError(f"study key {key!r}: {where} does not exist in the case")
        elif not isinstance(node, Mapping) or part not in node:
            raise CaseError(f"study key {key!r}: {where} does not exist in the case")
        node = node[part]
    return node


def check_keys_exist(design: Design, document: Mapping[str, Any]) -> None:
    """Raise :class:`CaseError` naming the study key that is not a key of the case (a
    misspelt ``control.pitch.gian``), once, before any sample is drawn.

    A key the case file holds exists (the case validated with it). A key it does not hold
    (a schema default such as ``flight.angle_of_attack``) is set to sample 0's value and
    the case validated: only an "unknown key" at the key's own path, or at a table above
    it, refuses the study; a value the schema rejects is that sample's failure, recorded
    in ``samples.parquet``.
    """
    from pydantic import ValidationError

    from servoelastic.case.load import apply_overrides, field_location
    from servoelastic.case.schema import CaseFile
    from servoelastic.study.sampling import sample_values

    table = "study.grid" if design.grid else "study.parameter"
    first = sample_values(design, 0)
    for index, (key, value) in enumerate(zip(design.keys, first, strict=True)):
        where = f"{table}[{index}].key"
        try:
            nominal_value(document, key)
            continue  # in the case file, which validated
        except CaseError:
            pass
        parts, _ = parse_override(f"{key}=0")
        try:
            trial = apply_overrides(dict(document), [f"{key}={toml_value(float(value), key)}"])
            CaseFile.model_validate(trial)
        except CaseError:  # the path runs through a value or a missing array index
            raise _no_such_key(where, key) from None
        except ValidationError as exc:
            for item in exc.errors(include_url=False):
                loc = field_location(item["loc"])
                if item["type"] == "extra_forbidden" and loc == parts[: len(loc)]:
                    raise _no_such_key(where, key, loc) from None


def _no_such_key(where: str, key: str, unknown: Sequence[str | int] = ()) -> CaseError:
    detail = f" ({'.'.join(str(p) for p in unknown)} is unknown)" if unknown else ""
    return CaseError(
        f"{where} = {key!r}: not a key of the case{detail}; check the spelling (see "
        "docs/case-file.md)"
    )


def check_factor_keys(design: Design, document: Mapping[str, Any]) -> None:
    """Raise :class:`CaseError` unless every factored key holds a number or a number table."""
    for key, applies in zip(design.keys, design.applies, strict=True):
        if applies == "factor":
            _scaled(nominal_value(document, key), 1.0, key)


def sample_assignments(
    design: Design, document: Mapping[str, Any], values: Sequence[float]
) -> tuple[tuple[list[str | int], Any], ...]:
    """One sample's overrides, parsed (:data:`servoelastic.case.load.Override`): each
    key's parts and its value (``values`` from
    :func:`~servoelastic.study.sampling.sample_values`). The same document as
    :func:`sample_overrides`' text gives (a float's ``repr`` reads back to the same
    float), without formatting and parsing it for every sample."""
    out = []
    for key, applies, value in zip(design.keys, design.applies, values, strict=True):
        if applies == "factor":
            new = _scaled(nominal_value(document, key), value, key)
        else:
            new = float(value)
        out.append((override_path(key), new))
    return tuple(out)


def sample_overrides(
    design: Design, document: Mapping[str, Any], values: Sequence[float]
) -> tuple[str, ...]:
    """The ``dotted.key=value`` strings of one sample (``values`` from
    :func:`~servoelastic.study.sampling.sample_values`): ``servoelastic run --set`` of it."""
    return tuple(
        f"{key}={toml_value(new, key)}"
        for key, (_, new) in zip(
            design.keys, sample_assignments(design, document, values), strict=True
        )
    )


def _scaled(nominal: Any, factor: float, key: str) -> Any:
    if isinstance(nominal, bool) or not isinstance(nominal, int | float | list):
        raise CaseError(
            f"study key {key!r} = {format_value(nominal)}: applies = 'factor' needs a number "
            "or a table of numbers"
        )
    if isinstance(nominal, list):
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in nominal):
            raise CaseError(
                f"study key {key!r} = {format_value(nominal)}: applies = 'factor' needs a "
                "table of numbers"
            )
        return [float(v) * factor for v in nominal]
    return float(nominal) * factor


__all__ = [
    "check_factor_keys",
    "check_keys_exist",
    "design_from_section",
    "nominal_value",
    "sample_assignments",
    "sample_overrides",
]
