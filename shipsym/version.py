"""The shipsym version (recorded in every result file; the package's metadata takes it from here)."""
from __future__ import annotations

# one literal, read by setuptools at build time (pyproject.toml, tool.setuptools.dynamic): no
# importlib.metadata at start-up, which costs a user 40 ms on every command
__version__ = "0.3.0"
