"""`shipsym stability`: linearisation, course stability and spirals."""
from __future__ import annotations

import argparse

from .common import options_named, solve_option, target_speed


def main(args: argparse.Namespace) -> int:
    from ..analysis.stability import analyse_stability
    from ..io.files import checked_output
    from ..io.plotting import save_figure, spiral_figure
    from ..loading.scenario_file import load_scenario
    from ..scenario.units import parse_quantity

    solve = tuple(s for s in solve_option(args.solve or "rudder", ("rudder", "rpm", "none")) if s != "none")
    speed = target_speed(args.speed) if args.speed else None
    scenario = load_scenario(args.scenario)
    figure = None
    if args.spiral:
        figure = checked_output(args.output or f"out/{scenario.name}_spiral.png", "-o/--output", ".png")
    spiral_range = parse_quantity(args.spiral_range, "angle", "--spiral-range")
    hold = parse_quantity(args.hold, "time", "--hold") if args.hold else None
    with options_named({"spiral_range": "--spiral-range", "hold": "--hold"}):  # checked before the steady state
        analysis = analyse_stability(scenario, solve=solve, speed=speed, spiral=args.spiral,
                                     spiral_range=spiral_range, hold=hold)
    print(analysis.report())
    if figure is not None:
        save_figure(spiral_figure(analysis.reverse, analysis.dieudonne, f"{scenario.name}: spiral tests"), figure)
        print(f"wrote {figure}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    st = sub.add_parser("stability", help="exact linearisation about a steady state: modes, course stability (C', "
                        "Nomoto), spiral tests")
    st.add_argument("scenario", help="a scenario file (YAML) of the free ship; its rudder is held at a constant angle")
    st.add_argument("--solve", help="controls of the steady state: rudder (default: a straight course), rudder,rpm "
                                    "(with --speed), or none (a steady turn at the scenario's rudder angle)")
    st.add_argument("--speed", help="target speed with a unit (with --solve rudder,rpm)")
    st.add_argument(
        "--spiral", action="store_true", help="also run the reverse and Dieudonné spiral tests, and plot them"
    )
    st.add_argument("--spiral-range", default="10 deg", help="largest rudder angle of the spirals (default 10 deg)")
    st.add_argument("--hold", help="how long each Dieudonné rudder angle is held (default 90 L/U)")
    st.add_argument("-o", "--output", help="the spiral figure (.png); default out/<name>_spiral.png")
    st.set_defaults(func=main)
