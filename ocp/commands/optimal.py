"""`shipsym ocp`: the optimal rudder of an OCP file (IPOPT), compared with its forcing scenarios."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(args: argparse.Namespace) -> int:
    """`shipsym ocp`: the optimal rudder of an OCP file, compared with its forcing scenarios."""
    from shipsym import load_scenario
    from shipsym.extend import announce, checked_output, write_netcdf

    from ..heading import HeadingOCP, heading_error, load_ocp_spec

    spec = load_ocp_spec(args.scenario)
    out = checked_output(args.output or Path("out") / f"{spec.name}.nc", "-o/--output", ".nc")
    if args.horizon is not None:
        from dataclasses import replace

        spec = replace(spec, horizon=args.horizon)
        spec.check()
    comparison = None
    if spec.compare:
        from ..compare import compare_with_forcing

        comparison = compare_with_forcing(spec, announce=announce)
        res = comparison.ocp
    else:
        problem = HeadingOCP(load_scenario(spec.ship), spec, announce)
        res = problem.solve()
    code = comparison.code if comparison is not None else problem.code
    print(f"{spec.name}: IPOPT {res.status} after {res.iterations} iterations in {res.solve_time:.2f} s ({code}) "
          f"({res.solve_time / max(res.iterations, 1):.3f} s/iteration), objective {res.objective:.4g}")
    if not res.success:
        print(f"shipsym: error: the OCP failed: {res.message}", file=sys.stderr)
        return 1
    import numpy as np

    psi_err = np.abs(heading_error(res.psi(), spec.heading)).max()

    print(f"max |psi - psi_ref| = {np.degrees(psi_err):.4f} deg; rudder angle "
          f"{np.degrees(res.rudder_angle().min()):.2f} … {np.degrees(res.rudder_angle().max()):.2f} deg")
    if comparison is not None:
        print(f"\n{'comparison with the forcing scenarios':<78}{'optimal':>10}{'forcing':>10}{'RMS diff':>10}")
        for name, a, b, rms in comparison.table:
            cell = lambda v: f"{v:>10.3g}" if v == v else f"{'':>10}"  # noqa: E731
            print(f"{name:<78}{cell(a)}{cell(b)}{cell(rms)}")
    write_netcdf(res.to_dataset(), out)
    print(f"wrote {out}")
    return 0


def register(sub) -> None:
    """Add the command to shipsym's subcommand parsers."""
    from shipsym.extend import positive_seconds

    o = sub.add_parser("ocp", help="optimal rudder for heading keeping (IPOPT); write NetCDF")
    o.add_argument("scenario", help="an OCP file (YAML), e.g. scenarios/ocp_heading_wind.yaml")
    o.add_argument("-o", "--output", help="the optimal trajectory (.nc); default out/<name>.nc")
    o.add_argument("--horizon", type=positive_seconds,
                   help="override the OCP horizon (seconds, or with a unit: '10 min'); a multiple of the interval")
    o.set_defaults(func=main)
