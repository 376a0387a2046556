"""`shipsym rudder-design`: the required rudder angle against the rudder area, by forcing and by OCPs."""
from __future__ import annotations

import argparse


def main(args: argparse.Namespace) -> int:
    """`shipsym rudder-design`: the required rudder angle against the rudder area, by forcing and by OCPs."""
    from shipsym import ScenarioError, load_scenario
    from shipsym.extend import checked_output, options_named

    from ..design import check_areas, plot_design, rudder_design, smallest_area
    from ..heading import load_ocp_spec

    try:
        areas = [float(a) for a in args.areas.split(",")]
    except ValueError:
        raise ScenarioError("--areas", f"expected comma-separated areas in m^2; got {args.areas!r}") from None
    with options_named({"areas": "--areas"}):
        check_areas(areas)  # the API's check, before the output folder is made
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


def register(sub) -> None:
    """Add the command to shipsym's subcommand parsers."""
    rd = sub.add_parser("rudder-design", help="required rudder angle versus rudder area, from forcing and from OCPs")
    rd.add_argument("scenario", help="an OCP scenario (e.g. scenarios/ocp_heading_wind.yaml)")
    rd.add_argument("--areas", required=True, help="comma-separated rudder areas in m^2")
    rd.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")
    rd.add_argument("-o", "--output", default="out/rudder_design.png",
                    help="figure of the required angle against area (default out/rudder_design.png)")
    rd.set_defaults(func=main)


