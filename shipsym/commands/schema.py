"""`shipsym schema`: the key reference."""
from __future__ import annotations

import argparse



def main(args: argparse.Namespace) -> int:
    from ..loading.reference import reference

    print(reference(args.name, markdown=args.markdown))
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    sch = sub.add_parser("schema", help="the vessel-file reference: every key's meaning, unit, default, range")
    sch.add_argument("name", nargs="?", help="a force model (e.g. mmg_hull), 'vessel', 'scenario' or 'particulars'; "
                                            "default: the vessel file and every force model")
    sch.add_argument("--markdown", action="store_true", help="Markdown tables instead of text")
    sch.set_defaults(func=main)
