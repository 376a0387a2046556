"""`shipsym bench`: the benchmarks."""
from __future__ import annotations

import argparse



def main(args: argparse.Namespace) -> int:
    from ..studies.bench import run_benchmarks

    run_benchmarks(quick=args.quick)
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    bench = sub.add_parser("bench", help="measure compiled C vs interpreter vs numpy, and RK4 steps/s")
    bench.add_argument("--quick", action="store_true", help="fewer repetitions")
    bench.set_defaults(func=main)
