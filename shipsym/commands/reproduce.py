"""`shipsym reproduce`: the paper's cases."""
from __future__ import annotations

import argparse



def main(args: argparse.Namespace) -> int:
    from ..studies.reproduce import reproduce

    report = reproduce(args.output)
    print(f"wrote {report} and the figures beside it")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    rep = sub.add_parser("reproduce", help="the paper's cases: figures and paper_reproduction.md")
    rep.add_argument("-o", "--output", default="out/reproduce",
                     help="output folder (default out/reproduce; the committed report: -o reports)")
    rep.set_defaults(func=main)
