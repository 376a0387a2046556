"""A stop that a signal requested (SIGTERM, Ctrl-C), remembered for the code that native calls return to.

CasADi checks Python's signals inside its long native calls (IPOPT, compiled loops) and turns the exception a
handler raises into its own error: the solver then returns "failed" as if nothing had happened. The command
line's handlers record the stop here first, so that whoever gets control back (the OCP after IPOPT, the
command's error handler) ends the command as stopped, never as a failed solve.
"""
from __future__ import annotations


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that temporary files are removed on the way out."""


_requested: str | None = None  #: "terminated" or "interrupted" once a signal asked to stop


def request(kind: str) -> None:
    """Record that a signal asked the command to stop ("terminated" or "interrupted")."""
    global _requested
    _requested = kind


def clear() -> None:
    """Forget a stop (a new command begins)."""
    global _requested
    _requested = None


def requested() -> str | None:
    """What stop was asked for, if any."""
    return _requested


def check() -> None:
    """Raise the stop that was asked for (after a native call that may have swallowed it)."""
    if _requested == "terminated":
        raise Terminated()
    if _requested == "interrupted":
        raise KeyboardInterrupt()
