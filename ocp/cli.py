"""The `shipsym ocp` and `shipsym rudder-design` commands, registered through the `shipsym.commands` entry point
(shipsym does not import this package): the parser is assembled from `ocp/commands/`, whose handlers import the
numerics on first use."""
from __future__ import annotations

import importlib

from .commands import COMMANDS


def register(sub) -> None:
    """Add the optimal-control commands to shipsym's subcommand parsers."""
    for name in COMMANDS:
        importlib.import_module(f"{__package__}.commands.{name}").register(sub)
