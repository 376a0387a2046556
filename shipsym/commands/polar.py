"""`shipsym polar`: a sailing polar."""
from __future__ import annotations

import argparse
import sys

from .common import progress_lines, run_outputs, sweep_arguments


def main(args: argparse.Namespace) -> int:
    from ..analysis.polar import POLAR_SECONDS_PER_POINT, compute_polar, load_polar_spec, summary
    from ..io.files import write_all
    from ..io.plotting import figure_writer, polar_figure
    from ..io.results import netcdf_writer

    spec = load_polar_spec(args.polar)
    outputs = run_outputs(args, spec.name)
    items = [(outputs[k], None) for k in ("nc", "csv", "png") if k in outputs]
    points = len(spec.tws) * len(spec.twa) * len(spec.conditions)
    print(f"{spec.name}: {len(spec.tws)} TWS x {len(spec.twa)} TWA x {len(spec.conditions)} conditions "
          f"({points} steady states, about {points * POLAR_SECONDS_PER_POINT:.2g} s on one core)", file=sys.stderr,
          flush=True)
    ds = compute_polar(spec, dask_address=args.dask, progress=progress_lines(f"{spec.name}: rows"))
    writers = [netcdf_writer(ds)]
    if args.csv:
        writers.append(lambda tmp: ds.to_dataframe().to_csv(tmp))
    if not args.no_plot:
        writers.append(figure_writer(polar_figure(ds)))
    for path in write_all([(path, w) for (path, _), w in zip(items, writers)]):
        print(f"wrote {path}")
    print(summary(ds))
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    po = sub.add_parser("polar", help="sailing polar: balanced steady states over true wind speed and angle")
    po.add_argument("polar", help="a polar file (YAML), e.g. scenarios/kvlcc2_sails_polar.yaml")
    sweep_arguments(po, "the polar", "one row per condition, TWS, TWA")
    po.set_defaults(func=main)
