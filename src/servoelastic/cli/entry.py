"""The console-script entry point: signal handlers first, then the command table.

Kept apart from :mod:`servoelastic.cli.app` so nothing heavy (typer, rich, numpy) is
imported before the handlers are installed.
"""

from __future__ import annotations

import sys

from servoelastic.cli import signals


def main() -> None:
    """Run the ``servoelastic`` command; a SIGINT/SIGTERM at any moment exits 130/143."""
    signals.install()
    try:
        from servoelastic.cli.app import run_app

        run_app()
    except SystemExit:
        signals.ignore()  # the command has finished: a late signal changes nothing
        raise
    except (signals.Interrupted, KeyboardInterrupt) as exc:
        status = signals.exit_interrupted(exc)
        sys.exit(status)


__all__ = ["main"]
