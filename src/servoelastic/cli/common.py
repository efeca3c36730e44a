"""What every subcommand shares: loading a case with clean errors, consoles, JSON output."""

from __future__ import annotations

import json
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np
from rich.console import Console
from rich.markup import escape

from servoelastic.case import CaseError, load_case
from servoelastic.vehicle import Vehicle

if TYPE_CHECKING:
    from servoelastic.model.channel import ChannelModel

#: Human output goes to stdout; errors and progress to stderr, so ``--json`` stays clean.
console = Console(highlight=False)
err_console = Console(stderr=True, highlight=False)

#: Exit status for bad input (case file, options).
EXIT_BAD_INPUT = 2


def fail(message: str, status: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print ``error: message`` on stderr and exit with ``status`` (no traceback)."""
    # the message is user text (may hold "[flight]"), never rich markup
    err_console.print(f"[bold red]error:[/] {escape(message)}", markup=True, soft_wrap=True)
    raise SystemExit(status)


@contextmanager
def user_errors() -> Iterator[None]:
    """Turn :class:`CaseError` raised inside the block into a clean exit."""
    try:
        yield
    except CaseError as exc:
        fail(str(exc))


def load_vehicle(case: Path | None, overrides: Sequence[str] = ()) -> Vehicle:
    """Load ``case`` (or the bundled example), exiting cleanly on bad input."""
    with user_errors():
        if case is not None and case.suffix.lower() == ".ork":  # import in memory
            from servoelastic.case.load import load_case_document
            from servoelastic.io.ork_case import import_ork
            from servoelastic.io.ork_toml import case_document

            imported = import_ork(case)
            for note in imported.notes:
                err_console.print(note, markup=False, soft_wrap=True)
            return load_case_document(case_document(imported), case.stem, overrides)
        return load_case(case, overrides)


def _default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.floating | np.integer):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def to_json(data: Any) -> str:
    """JSON text with numpy values converted and non-finite floats as null."""
    return json.dumps(_finite(data), indent=2, default=_default, allow_nan=False)


def _finite(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_finite(v) for v in data]
    if isinstance(data, float | np.floating) and not np.isfinite(data):
        return None
    return data


def print_json(data: Any) -> None:
    """Write ``data`` as JSON on stdout."""
    sys.stdout.write(to_json(data) + "\n")


#: Figure formats matplotlib writes without extra packages.
PLOT_FORMATS = (".png", ".pdf", ".svg")


def check_plot_target(plot: Path) -> None:
    """Exit cleanly (before any work) if ``--plot FILE`` cannot be written."""
    if plot.suffix.lower() not in PLOT_FORMATS:
        fail(f"--plot = {str(plot)!r}: the file name must end in {', '.join(PLOT_FORMATS)}")
    parent = plot.parent if str(plot.parent) else Path(".")
    if not parent.is_dir():
        fail(f"--plot = {str(plot)!r}: the directory {str(parent)!r} does not exist")


def save_figure_atomically(fig: Any, target: Path) -> None:
    """Write to a temporary file beside ``target`` and rename: never a half-written plot."""
    parent = target.parent if str(target.parent) else Path(".")
    handle, temporary = tempfile.mkstemp(dir=parent, suffix=target.suffix, prefix=".plot-")
    os.close(handle)
    try:
        fig.savefig(temporary, dpi=120)
        os.replace(temporary, target)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def build_channel_models(vehicle: Vehicle, purpose: str) -> dict[str, ChannelModel]:
    """Modes, aerodynamics and every channel model of ``vehicle`` (ValueError on bad data).

    ``purpose`` names the command in the error for a case without ``[flight]``.
    """
    from servoelastic.case.guards import check_result, stage
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    if vehicle.flight is None:
        raise ValueError(f"flight: {purpose} needs a [flight] section (mach, speed)")
    analysis = vehicle.analysis
    with stage("modes"):
        modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
        check_result("modes", "a mass property, modal frequency or shape", modes)
    aero = None
    if vehicle.aerodynamics is not None:
        from servoelastic.aero.model import aerodynamics

        with stage("aerodynamics"):
            aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
            check_result("aerodynamics", "an aerodynamic coefficient", aero)
    with stage("model"):
        models = channel_models(vehicle, modes, aero)
        for model in models.values():
            check_result("model", f"the {model.channel} model matrix", model)
    return models
