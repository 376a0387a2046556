"""`shipsym codegen`: standalone C code."""
from __future__ import annotations

import argparse
from pathlib import Path



def main(args: argparse.Namespace) -> int:
    from ..solvers.codegen import write_standalone
    from ..core.model import ShipModel
    from ..loading.scenario_file import load_scenario

    from ..io.files import OutputError

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise OutputError(f"-o/--output: {out} is a file; codegen writes a folder of files")
    model = ShipModel(load_scenario(args.scenario))
    for path in write_standalone(model, out):
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    cg = sub.add_parser("codegen", help="write standalone C code of the right-hand side and its Jacobian")
    cg.add_argument("scenario", help="a scenario file (YAML)")
    cg.add_argument("-o", "--output", required=True, help="output directory")
    cg.set_defaults(func=main)
