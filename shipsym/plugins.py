"""Extension packages plug into shipsym through entry points, which shipsym reads but never imports by name."""
from __future__ import annotations

from typing import Any


def plugin_entry_points(group: str) -> list[Any]:
    """The objects of the installed packages' entry points of a group, in the order of their names:
    `shipsym.commands` (functions adding subcommands: `ocp` adds `ocp` and `rudder-design`),
    `shipsym.report_sections` (functions returning (title, the section it comes before, section(out))),
    `shipsym.benchmarks` (functions returning {name: value})."""
    from importlib.metadata import entry_points

    return [ep.load() for ep in sorted(entry_points(group=group), key=lambda ep: ep.name)]
