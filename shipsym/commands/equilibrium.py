"""`shipsym equilibrium`: a steady state."""
from __future__ import annotations

import argparse

from .common import announce, solve_option, target_speed


def main(args: argparse.Namespace) -> int:
    from ..analysis.equilibrium import solve_equilibrium, with_heading_forced
    from ..core.model import ShipModel
    from ..loading.scenario_file import load_scenario

    solve = solve_option(args.solve, ("rudder", "rpm", "speed"))
    speed = target_speed(args.speed) if args.speed else None
    scenario = load_scenario(args.scenario)
    if args.heading_forced:
        scenario = with_heading_forced(scenario)
    eq = solve_equilibrium(ShipModel(scenario), solve=solve, speed=speed)
    print(eq.report())
    for line in eq.warnings:
        announce(f"warning: {line}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    eqp = sub.add_parser("equilibrium", help="the steady state by Newton on the exact Jacobian (straight or turning)")
    eqp.add_argument("scenario", help="a scenario file (YAML); a forced heading makes a straight course")
    eqp.add_argument("--solve", help="what to solve for: rudder (a straight course), rpm (needs --speed), speed (at "
                                     "the scenario's rpm; the default), e.g. rudder,rpm")
    eqp.add_argument("--speed", help="target speed with a unit, e.g. '15 kn' (with --solve rpm)")
    eqp.add_argument("--heading-forced", action="store_true",
                     help="hold the heading by a yaw moment (mu: the steady moment the course needs)")
    eqp.set_defaults(func=main)
