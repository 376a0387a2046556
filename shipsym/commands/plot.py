"""`shipsym plot`: plot a results file."""
from __future__ import annotations

import argparse

from .common import results_file


def main(args: argparse.Namespace) -> int:
    from ..io.files import checked_output
    from ..io.plotting import plot_run

    path, ds = results_file(args.results)
    fig = checked_output(args.output if args.output else path.with_suffix(".png"), "-o/--output", ".png")
    plot_run(ds, fig)
    print(f"wrote {fig}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    plot = sub.add_parser("plot", help="plot motions and extra force of a results file")
    plot.add_argument("results", help="a results file written by shipsym run (.nc)")
    plot.add_argument("-o", "--output", help="figure file (.png)")
    plot.set_defaults(func=main)
