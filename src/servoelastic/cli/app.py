"""The ``servoelastic`` command: a table of subcommands, each in its own module."""

from __future__ import annotations

import typer

from servoelastic._version import __version__

app = typer.Typer(
    name="servoelastic",
    help="Aeroservoelastic stability of slender flight vehicles.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"servoelastic {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Aeroservoelastic stability of slender flight vehicles."""


#: The subcommands in the order ``--help`` lists them, each with its module in
#: ``servoelastic.cli`` (which defines ``command``; its docstring is the command's help).
COMMANDS: dict[str, str] = {
    "run": "run",
    "modes": "modes",
    "aero": "aero",
    "model": "model",
    "margins": "margins",
    "stability": "stability",
    "atmosphere": "atmosphere",
    "import-ork": "import_ork",
    "study": "study",
    "fins": "fins",
    "loads": "loads",
    "response": "response",
}


def _register(only: str | None = None) -> None:
    """Add the subcommands to :data:`app`: all of them, or with ``only`` (a name in
    :data:`COMMANDS`) that one alone, so a run imports no other command's module.

    Each subcommand module is imported here (not at package import), which keeps ``import
    servoelastic`` free of CLI and plotting imports. A command is added once only: each
    call would add it again (and each invocation would then search a longer command
    table; the tests call this once per module). A later call adds the missing ones, in
    the order of :data:`COMMANDS`.
    """
    import importlib

    names = [only] if only in COMMANDS else list(COMMANDS)
    present = {info.name for info in app.registered_commands}
    for name in names:
        if name not in present:
            module = importlib.import_module(f"servoelastic.cli.{COMMANDS[name]}")
            app.command(name, help=module.__doc__)(module.command)
    order = list(COMMANDS)
    app.registered_commands.sort(key=lambda info: order.index(str(info.name)))


def run_app() -> None:
    """Register the subcommands and run the command table (no signal handling): only the
    one named on the command line, when it names one (``servoelastic run ...``: the other
    commands' modules are not imported); every one otherwise (``--help``, ``--version``,
    no or an unknown command)."""
    import sys

    first = sys.argv[1] if len(sys.argv) > 1 else None
    _register(first)
    app()
