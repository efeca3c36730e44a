"""Ctrl-C and SIGTERM: one line on stderr, exit 130 or 143, nothing half-written.

The handlers raise :class:`Interrupted`, a :class:`BaseException` that is not a
:class:`KeyboardInterrupt`, so click does not turn it into its own ``Aborted!`` (exit 1)
and every ``except BaseException`` clean-up on the way out runs (staging files and
directories are removed, see :mod:`servoelastic.report.writer`). A second signal during
that clean-up is ignored, so the clean-up finishes. Standard library only: this is the
first thing the command imports.
"""

from __future__ import annotations

import signal
import sys
from types import FrameType

#: Exit status of a command stopped by a signal: 128 + the signal number (the shell's).
EXIT_SIGINT = 128 + signal.SIGINT
EXIT_SIGTERM = 128 + signal.SIGTERM

_NAMES: dict[int, str] = {int(signal.SIGINT): "interrupted", int(signal.SIGTERM): "terminated"}


class Interrupted(BaseException):
    """Raised in the main thread by SIGINT or SIGTERM."""

    def __init__(self, signum: int) -> None:
        super().__init__(_NAMES.get(signum, f"signal {signum}"))
        self.signum = signum

    @property
    def exit_status(self) -> int:
        """``128 + signal number``."""
        return 128 + self.signum


def _raise(signum: int, frame: FrameType | None) -> None:
    ignore()
    raise Interrupted(signum)


def install() -> None:
    """Make SIGINT and SIGTERM raise :class:`Interrupted` in the main thread."""
    signal.signal(signal.SIGINT, _raise)
    signal.signal(signal.SIGTERM, _raise)


def ignore() -> None:
    """Ignore further SIGINT and SIGTERM (the process is already on its way out)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)


def exit_interrupted(exc: BaseException) -> int:
    """Print the one line for an interruption and return the exit status."""
    ignore()
    signum = exc.signum if isinstance(exc, Interrupted) else signal.SIGINT
    try:
        sys.stderr.write(f"{_NAMES.get(signum, 'stopped')}\n")
        sys.stderr.flush()
    except (OSError, ValueError):
        pass  # stderr closed: the status still says it
    return 128 + signum


__all__ = ["EXIT_SIGINT", "EXIT_SIGTERM", "Interrupted", "exit_interrupted", "ignore", "install"]
