"""Reading a case file: TOML parsing, ``--set`` overrides, schema validation, cross-checks.

Every failure becomes a :class:`~servoelastic.errors.CaseError` whose message names
the field path and the bad value, so the CLI can print it and exit without a traceback.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from servoelastic.case.schema import CaseFile
from servoelastic.errors import CaseError, format_value
from servoelastic.vehicle import Vehicle
from servoelastic.vehicle.phases import Phase

#: The bundled example case, used by ``servoelastic run`` without an argument.
DEFAULT_CASE = "example.toml"

#: A cross-section check, run after the schema validates; it raises CaseError
#: (``servoelastic.case.checks.CROSS_CHECKS`` lists them).
CrossCheck = Callable[[CaseFile], None]


def bundled_case_path(name: str = DEFAULT_CASE) -> Path:
    """Path of a case shipped in ``servoelastic/cases``."""
    return Path(str(resources.files("servoelastic") / "cases" / name))


def read_toml(path: Path) -> dict[str, Any]:
    """Parse a TOML file, turning missing files and syntax errors into CaseError."""
    try:
        text = path.read_bytes()
    except FileNotFoundError:
        raise CaseError(f"case file {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise CaseError(f"case file {str(path)!r} is a directory, not a TOML file") from None
    except OSError as exc:
        raise CaseError(f"case file {str(path)!r} cannot be read: {exc.strerror}") from None
    try:
        # "utf-8-sig": a byte-order mark some Windows editors write at the start is not TOML
        return tomllib.loads(text.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise CaseError(f"case file {str(path)!r} is not a text (UTF-8) file") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"case file {str(path)!r} is not valid TOML: {exc}") from None
    except RecursionError:
        # tomllib recurses once per level of nested arrays or inline tables
        raise CaseError(
            f"case file {str(path)!r} is not a usable TOML file: arrays or inline tables "
            "nested too deeply (a case needs at most a few levels)"
        ) from None


def override_path(key: str) -> list[str | int]:
    """The parts of a dotted override key, integer parts as ``int`` (indices into arrays
    of tables: ``aerodynamics.fin_set.0.span``)."""
    return [int(p) if p.isdigit() else p for p in key.split(".")]


def parse_override(text: str) -> tuple[list[str | int], Any]:
    """Parse ``dotted.key=value`` (value in TOML syntax, else a bare string).

    Integer path parts index into arrays of tables: ``aerodynamics.fin_set.0.span=0.2``.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise CaseError(f"--set {text!r}: expected dotted.key=value")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    except RecursionError:
        raise CaseError(f"--set {key!r}: the value is nested too deeply") from None
    parts = override_path(key)
    if any(p == "" for p in parts):
        raise CaseError(f"--set {text!r}: empty part in the key {key!r}")
    return parts, value


#: An override: ``dotted.key=value`` text (``--set``), or a key's parts
#: (:func:`override_path`) with its value already parsed, as a study's sample gives them.
Override = str | tuple[Sequence[str | int], Any]


def apply_overrides(document: dict[str, Any], overrides: Iterable[Override]) -> dict[str, Any]:
    """A copy of ``document`` with each override applied (``dotted.key=value`` text, or
    parsed: see :data:`Override`).

    ``document`` itself is never changed: the tables and arrays on an override's path are
    copied (one shallow copy each), the rest is shared with ``document`` (the schema only
    reads it). A study applies its sample's overrides to the same document once per
    sample, and a deep copy of the whole case was most of that cost.
    """
    doc = dict(document)
    copied = {id(doc)}  # the containers this call made: written in place
    for item in overrides:
        parts, value = parse_override(item) if isinstance(item, str) else (list(item[0]), item[1])
        node: Any = doc
        for depth, part in enumerate(parts[:-1]):
            where = ".".join(str(p) for p in parts[: depth + 1])
            if isinstance(part, int):
                if not isinstance(node, list) or part >= len(node):
                    raise CaseError(f"--set {_text(item)!r}: {where} does not exist in the case")
            elif not isinstance(node, dict):
                raise CaseError(f"--set {_text(item)!r}: {where} is not a table")
            elif part not in node:
                node[part] = {}
                copied.add(id(node[part]))  # a new table: this call's own
            child = node[part]
            if isinstance(child, dict | list) and id(child) not in copied:
                child = dict(child) if isinstance(child, dict) else list(child)
                copied.add(id(child))
                node[part] = child
            node = child
        last = parts[-1]
        if isinstance(last, int):
            if not isinstance(node, list) or last >= len(node):
                raise CaseError(f"--set {_text(item)!r}: index {last} does not exist in the case")
            node[last] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise CaseError(f"--set {_text(item)!r}: the parent of {last!r} is not a table")
    return doc


def _text(item: Override) -> str:
    """An override as its error messages name it: its ``--set`` text, or a parsed override
    written as ``key=value`` (formatted only for a message: a study applies its sample's
    parsed overrides on the hot path)."""
    if isinstance(item, str):
        return item
    parts, value = item
    return f"{'.'.join(str(p) for p in parts)}={value!r}"


def _location(loc: Sequence[int | str]) -> str:
    path = ""
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        else:
            path += ("." if path else "") + str(part)
    return path or "(case file)"


def field_location(loc: Sequence[int | str]) -> list[int | str]:
    """A pydantic error location as the case's own key path (validator and union-member
    tags dropped): ``["control", "pitch", "gian"]``."""
    parts = [p for p in loc if not (isinstance(p, str) and p.startswith("function-"))]
    # pydantic adds the tag of union members ('list[...]', 'int', ...) to the location
    return [p for p in parts if not (isinstance(p, str) and ("[" in p or p in _UNION_TAGS))]


def format_validation_error(error: ValidationError) -> str:
    """One line per problem: ``path = value: reason``."""
    lines = []
    for item in error.errors(include_url=False):
        loc = field_location(item["loc"])
        path = _location(loc)
        kind = item["type"]
        msg = str(item["msg"])
        if msg.startswith("Value error, "):
            msg = msg.removeprefix("Value error, ")
            value = item.get("input")
            # a field's own validator (a scalar's bound) says why, not where: add the path
            # and the value; a section's validator names its fields itself
            msg = _indexed(msg, loc, path)
            if loc and not isinstance(value, dict | list) and not msg.startswith(path):
                msg = f"{path} = {format_value(value)}: {msg}"
            lines.append(msg)
            continue
        if kind == "missing":
            lines.append(f"{path}: required key is missing")
        elif kind == "extra_forbidden":
            lines.append(f"{path}: unknown key (check the spelling; see docs/case-file.md)")
        else:
            lines.append(f"{path} = {format_value(item.get('input'))}: {msg.lower()}")
    # a value failing several union members repeats the same line
    return "\n".join(dict.fromkeys(lines))


_UNION_TAGS = {"int", "float", "str", "bool", "none", "literal", "list", "dict"}


def _indexed(msg: str, loc: Sequence[int | str], path: str) -> str:
    """A section validator's message that names its section without the list index (a
    plate knows ``aerodynamics.fin_set.plate``, not which fin set) with the index put in:
    ``aerodynamics.fin_set[1].plate.thickness = ...``."""
    bare = _location([p for p in loc if not isinstance(p, int)])
    if bare != path and (msg.startswith(bare + ".") or msg.startswith(bare + " ")):
        return path + msg[len(bare) :]
    return msg


def load_case_document(
    document: dict[str, Any],
    name: str = "case",
    overrides: Iterable[Override] = (),
    base_dir: Path | None = None,
) -> Vehicle:
    """Validate an already parsed case document and convert it to a :class:`Vehicle`.

    ``base_dir`` is where a ``[trajectory] file`` is looked for (default: the current
    directory)."""
    from servoelastic.case.checks import CROSS_CHECKS

    doc = apply_overrides(document, overrides)
    try:
        case = CaseFile.model_validate(doc)
    except ValidationError as exc:
        raise CaseError(format_validation_error(exc)) from None
    for check in CROSS_CHECKS:
        check(case)
    return to_vehicle(case, name, base_dir)


def load_case(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Vehicle:
    """Read, override, validate and convert a case file.

    Parameters
    ----------
    path : str, Path or None
        The TOML case file; ``None`` for the bundled example.
    overrides : iterable of str
        ``dotted.key=value`` strings applied before validation.

    Raises
    ------
    CaseError
        With a message naming the field path and the bad value.
    """
    file = bundled_case_path() if path is None else Path(path)
    document = read_toml(file)
    return load_case_document(document, name=file.stem, overrides=overrides, base_dir=file.parent)


def to_vehicle(case: CaseFile, default_name: str, base_dir: Path | None = None) -> Vehicle:
    """Convert a validated schema object to the core's :class:`Vehicle`.

    The structure carries the ``[flight] propellant_fraction`` (1 = loaded without
    ``[flight]``); a ``[trajectory] file`` is read relative to ``base_dir``. With
    ``[[phase]]`` the vehicle is the stack of ``[flight] phase`` (default: the first phase,
    the full stack), the whole vehicle kept as its ``whole``.
    """
    offset = 0.0 if case.atmosphere is None else case.atmosphere.temperature_offset
    flight = None if case.flight is None else case.flight.to_flight(offset)
    default_operating = None if flight is None else flight.dynamic_pressure
    structure = case.structure.to_structure()
    if case.flight is not None:
        structure = replace(structure, propellant_fraction=case.flight.propellant_fraction)
    phases: tuple[Phase, ...] = ()
    if case.phase:
        from servoelastic.case.phase_checks import to_phases

        phases = to_phases(case)
    trajectory = None
    if case.trajectory is not None:
        from servoelastic.case.checks import check_spinning_trajectory
        from servoelastic.case.trajectory import to_trajectory

        trajectory = to_trajectory(case.trajectory, structure, base_dir or Path.cwd(), phases)
        check_spinning_trajectory(case, trajectory)
    vehicle = Vehicle(
        name=case.name or default_name,
        structure=structure,
        aerodynamics=None if case.aerodynamics is None else case.aerodynamics.to_aerodynamics(),
        flight=flight,
        control={} if case.control is None else case.control.to_loops(),
        disabled_loops=frozenset() if case.control is None else case.control.disabled_channels(),
        analysis=case.analysis.to_analysis(),
        requirements=None
        if case.requirements is None
        else case.requirements.to_requirements(default_operating),
        description=case.description or "",
        temperature_offset=offset,
        trajectory=trajectory,
        propulsion=None
        if case.propulsion is None
        else case.propulsion.to_propulsion(case.structure.station[-1]),
        bending_capacity=case.structure.to_bending_capacity(),
        response=None if case.response is None else case.response.to_response(base_dir),
        phases=phases,
    )
    if not phases:
        return vehicle
    # the fixed condition flies [flight] phase's stack (the first phase's: the full stack)
    from servoelastic.vehicle.stack import find_phase, phase_vehicle

    name = None if case.flight is None else case.flight.phase
    return phase_vehicle(vehicle, phases[0] if name is None else find_phase(vehicle, name))
