"""`shipsym captive`: virtual captive tests."""
from __future__ import annotations

import argparse
import sys

from .common import progress_lines, run_outputs, sweep_arguments


def main(args: argparse.Namespace) -> int:
    from ..captive.programme import load_captive_spec
    from ..captive.run import run_programme, steady_table
    from ..io.files import write_all
    from ..io.plotting import captive_figure, figure_writer
    from ..io.results import netcdf_writer

    spec = load_captive_spec(args.programme)
    outputs = run_outputs(args, spec.name)
    out, csv_path = outputs["nc"], outputs.get("csv")
    print(f"{spec.name}: {len(spec.tests)} captive tests on {spec.ship.name} (free: {', '.join(spec.free) or 'none'})",
          file=sys.stderr, flush=True)
    ds = run_programme(spec, dask_address=args.dask, progress=progress_lines(f"{spec.name}: tests"),
                       announce=lambda line: print(f"{spec.name}: {line}", file=sys.stderr, flush=True))
    items = [(out, netcdf_writer(ds))]
    if csv_path is not None:
        items.append((csv_path, lambda tmp: steady_table(ds).to_csv(tmp, index=False)))
    if not args.no_plot:
        items.append((out.with_suffix(".png"), figure_writer(captive_figure(ds))))
    for path in write_all(items):
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    cap = sub.add_parser("captive", help="virtual towing tank: captive tests by the forcing method (rig forces, "
                                         "steady values, PMM harmonics)")
    cap.add_argument("programme", help="a captive-test file (YAML), e.g. scenarios/kvlcc2_captive.yaml")
    sweep_arguments(cap, "the results", "the steady values, one row per test")
    cap.set_defaults(func=main)
