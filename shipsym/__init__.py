"""shipsym: a 6-DOF ship simulator on CasADi with the forcing method of Babarit & Charlou (2023)."""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("shipsym")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0.dev0"

__all__ = ["__version__"]
