"""The errors shipsym raises for what a user can fix; the command line prints them in one line (exit 2).

Every one derives from `ShipsymError`; the second base keeps the built-in kind it is (a bad value is a
`ValueError`, a divergence a `FloatingPointError`), so callers may catch either.
"""
from __future__ import annotations


class ShipsymError(Exception):
    """Base of every error about the user's input or run (never a bug in shipsym)."""


class ScenarioError(ShipsymError, ValueError):
    """A scenario field is missing, misspelt, of the wrong unit or otherwise unusable; names its YAML path."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}" if path else message)


class ForcingError(ShipsymError, RuntimeError):
    """The forcing configuration cannot achieve the prescribed motion (Eq. 31 singular)."""


class SolverError(ShipsymError, ValueError):
    """A solver or its options cannot run this model (an unknown name, switching logic with an adaptive
    solver, a time grid shorter than one output step)."""


class DivergenceError(ShipsymError, FloatingPointError):
    """The integration produced a non-finite state, or its step size collapsed."""


class AnalysisError(ShipsymError, ValueError):
    """An analysis that the given run or model cannot give (an incomplete turning circle, no self-propulsion
    point, a hull form that no parameters reach)."""


class ParameterError(ShipsymError, KeyError):
    """A parameter name that the model does not have."""

    def __str__(self) -> str:  # KeyError would print the message in quotes
        return str(self.args[0])


class VariableError(ShipsymError, KeyError):
    """A state or output variable (or output time) that a result does not have."""

    def __str__(self) -> str:
        return str(self.args[0])


class ExportError(ShipsymError, ValueError):
    """A scenario that cannot be exported as an FMU (switching logic Model Exchange cannot express, C code too
    large), or an FMU that cannot be built here (no compiler, no FMI headers)."""
