"""The installed shipsym version (recorded in every result file)."""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("shipsym")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.3.0.dev0"
