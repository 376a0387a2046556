"""`shipsym manoeuvre`: the indices of a results file."""
from __future__ import annotations

import argparse

from ..errors import ScenarioError
from .common import results_file


def main(args: argparse.Namespace) -> int:
    from ..analysis.manoeuvres import indices

    path, ds = results_file(args.results)
    if "vessel_lpp" not in ds.attrs or "rudder_command" not in ds.attrs:
        raise ScenarioError("", f"{path} is not a manoeuvre run (needs a vessel with lpp and a rudder)")
    print(indices(ds).report())
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    man = sub.add_parser("manoeuvre", help="turning-circle or zig-zag indices of a results file, with IMO criteria")
    man.add_argument("results", help="a results file of a turning circle or zig-zag run (.nc)")
    man.set_defaults(func=main)
