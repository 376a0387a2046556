"""`shipsym run`: simulate a scenario."""
from __future__ import annotations

import argparse

from ..solvers.names import SOLVER_NAMES
from .common import positive_seconds, run_outputs


def main(args: argparse.Namespace) -> int:
    from ..core.model import ShipModel
    from ..io.files import write_all
    from ..io.results import csv_writer, simulation_netcdf_writer
    from ..loading.scenario_file import load_scenario
    from ..solvers.simulate import simulate

    scenario = load_scenario(args.scenario)
    if args.three_dof:
        from ..loading.transforms import horizontal_only

        scenario = horizontal_only(scenario)
    outputs = run_outputs(args, scenario.name)
    model = ShipModel(scenario)
    result = simulate(model, t_end=args.t_end, dt=args.dt, solver=args.solver, compiled=not args.interpreted)
    items = [(outputs["nc"], simulation_netcdf_writer(result))]  # without xarray: a short run starts faster
    if "csv" in outputs or "png" in outputs:
        from ..io.results import RunTable

        ds = RunTable(result)  # the figure and the CSV without xarray
        if "csv" in outputs:
            items.append((outputs["csv"], csv_writer(ds)))
        if "png" in outputs:
            from ..io.plotting import figure_writer, run_figure

            items.append((outputs["png"], figure_writer(run_figure(ds))))
    written = write_all(items)  # all or none
    rate = ""
    if result.wall_time > 0:
        rate = f", {(result.t[-1] - result.t[0]) / result.wall_time:,.0f}x real time"
        if result.solver == "rk4":
            rate += f", {result.steps / result.wall_time:,.0f} RK4 steps/s"
        elif result.solver == "dopri5":
            rate += f", {result.steps} steps"
    print(f"{scenario.name}: {len(result.t)} output steps to t = {result.t[-1]:g} s ({result.solver}, "
          f"{result.wall_time:.3g} s integrating and evaluating outputs{rate}; {result.code}, loop ready in "
          f"{result.prepare_time:.2g} s)")
    for path in written:
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    run = sub.add_parser("run", help="simulate a scenario; write NetCDF (and CSV, figure)")
    run.add_argument("scenario", help="a scenario file (YAML), e.g. scenarios/towed_box.yaml")
    run.add_argument("-o", "--output", help="results file (.nc); default out/<name>.nc")
    run.add_argument(
        "--t-end", type=positive_seconds, help="end time (s, or with a unit: '10 min'), on the output grid"
    )
    run.add_argument("--dt", type=positive_seconds,
                     help="RK4 time step (s, or with a unit); must divide the scenario's output step")
    run.add_argument("--solver", choices=SOLVER_NAMES, help="time integrator (default: the scenario's)")
    run.add_argument("--csv", help="also write the time series as CSV")
    run.add_argument("--no-plot", action="store_true", help="do not write the figure next to the results")
    run.add_argument("--interpreted", action="store_true", help="use CasADi's interpreter instead of compiled C")
    run.add_argument("--three-dof", action="store_true",
                     help="force heave, roll and pitch to their initial values (3-DOF MMG via the forcing method)")
    run.set_defaults(func=main)
