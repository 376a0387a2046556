"""Errors raised for bad input: each names the YAML path of the offending field."""
from __future__ import annotations


class ScenarioError(ValueError):
    """A scenario field is missing, misspelt, of the wrong unit or otherwise unusable."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}" if path else message)


class ForcingError(RuntimeError):
    """The forcing configuration cannot achieve the prescribed motion (Eq. 31 singular)."""
