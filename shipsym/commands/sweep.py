"""`shipsym sweep`: a parameter sweep."""
from __future__ import annotations

import argparse
import sys

from .common import options_named, progress_lines, run_outputs


def main(args: argparse.Namespace) -> int:
    from ..analysis.sweep import check_workers, load_sweep_spec, sweep
    from ..io.files import write_all
    from ..io.results import netcdf_writer, table_csv_writer

    with options_named({"workers": "--workers"}):
        check_workers(args.workers)  # the API's check, before the output folder is made
    spec = load_sweep_spec(args.sweep)
    outputs = run_outputs(args, spec.name)
    ds = sweep(spec, workers=args.workers, dask_address=args.dask,
               progress=progress_lines(f"{spec.name}: runs"), announce=lambda line: print(line, file=sys.stderr))
    writers = [netcdf_writer(ds)]
    if args.csv:
        writers.append(table_csv_writer(ds.drop_vars([v for v in ds.data_vars if "time" in ds[v].dims]
                                                     + (["time"] if "time" in ds.coords else []))))
    for path in write_all([(outputs[k], w) for k, w in zip(("nc", "csv"), writers)]):
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    swp = sub.add_parser("sweep", help="one scenario over a grid, a list of cases or random samples of its "
                                       "parameters: indices, values at times, extremes per run")
    swp.add_argument("sweep", help="a sweep file (YAML), e.g. scenarios/kvlcc2_rudder_sweep.yaml")
    swp.add_argument("-o", "--output", help="results (.nc); default out/<name>.nc")
    swp.add_argument("--csv", help="also write CSV (one row per run)")
    swp.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")
    swp.add_argument("--workers", type=int, default=2, help="processes of the local pool (1: this process)")
    swp.set_defaults(func=main, no_plot=True)
