"""The `shipsym ocp` and `shipsym rudder-design` commands, registered through the `shipsym.commands` entry point
(shipsym does not import this package): the functions run with the numerics imported on first use."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def register(sub) -> None:
    """Add the optimal-control commands to shipsym's subcommand parsers."""
    from shipsym.extend import positive_seconds

    o = sub.add_parser("ocp", help="optimal rudder for heading keeping (IPOPT); write NetCDF")
    o.add_argument("scenario", help="an OCP file (YAML), e.g. scenarios/ocp_heading_wind.yaml")
    o.add_argument("-o", "--output", help="the optimal trajectory (.nc); default out/<name>.nc")
    o.add_argument("--horizon", type=positive_seconds,
                   help="override the OCP horizon (seconds, or with a unit: '10 min'); a multiple of the interval")
    o.set_defaults(func=run_ocp)
    rd = sub.add_parser("rudder-design", help="required rudder angle versus rudder area, from forcing and from OCPs")
    rd.add_argument("scenario", help="an OCP scenario (e.g. scenarios/ocp_heading_wind.yaml)")
    rd.add_argument("--areas", required=True, help="comma-separated rudder areas in m^2")
    rd.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")
    rd.add_argument("-o", "--output", default="out/rudder_design.png",
                    help="figure of the required angle against area (default out/rudder_design.png)")
    rd.set_defaults(func=run_rudder_design)


def run_ocp(args: argparse.Namespace) -> int:
    """`shipsym ocp`: the optimal rudder of an OCP file, compared with its forcing scenarios."""
    from shipsym import load_scenario
    from shipsym.extend import announce, checked_output, write_netcdf

    from .heading import HeadingOCP, heading_error, load_ocp_spec

    spec = load_ocp_spec(args.scenario)
    out = checked_output(args.output or Path("out") / f"{spec.name}.nc", "-o/--output", ".nc")
    if args.horizon is not None:
        from dataclasses import replace

        spec = replace(spec, horizon=args.horizon)
        spec.check()
    comparison = None
    if spec.compare:
        from .compare import compare_with_forcing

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


def run_rudder_design(args: argparse.Namespace) -> int:
    """`shipsym rudder-design`: the required rudder angle against the rudder area, by forcing and by OCPs."""
    from shipsym import ScenarioError, load_scenario
    from shipsym.extend import checked_output

    from .design import plot_design, rudder_design, smallest_area
    from .heading import load_ocp_spec

    try:
        areas = [float(a) for a in args.areas.split(",")]
    except ValueError:
        raise ScenarioError("--areas", f"expected comma-separated areas in m^2; got {args.areas!r}") from None
    if not areas or any(not (0 < a < float("inf")) for a in areas):
        raise ScenarioError("--areas", f"areas must be positive and finite (m^2); got {args.areas!r}")
    fig = checked_output(args.output, "-o/--output", ".png")
    rudder = load_scenario(load_ocp_spec(args.scenario).ship).first_force("rudder")
    results = rudder_design(args.scenario, areas, dask_address=args.dask)
    import numpy as np

    print(f"{'area [m^2]':>11}{'(a) forcing max|δ| [deg]':>26}{'(b) OCP max|δ| [deg]':>22}{'OCP max|ψ| [deg]':>18}")
    for r in results:
        need = f"{np.degrees(r.forcing_max_delta):.2f}" if np.isfinite(r.forcing_max_delta) else "> limit"
        print(f"{r.area:>11.1f}{need:>26}{np.degrees(r.ocp_max_delta):>22.2f}"
              f"{np.degrees(r.ocp_max_heading_error):>18.3f}")
    best = smallest_area(results)
    print("smallest area holding |psi| <= 1 deg: " + (f"{best:g} m^2" if best else "none of those given"))
    plot_design(results, fig, rudder.inputs.max_angle)
    print(f"wrote {fig}")
    return 0
