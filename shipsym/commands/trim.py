"""`shipsym trim`: the self-propulsion point."""
from __future__ import annotations

import argparse

from ..errors import ScenarioError
from .common import announce, target_speed


def main(args: argparse.Namespace) -> int:
    import numpy as np

    from ..core.model import ShipModel
    from ..loading.scenario_file import load_scenario
    from ..analysis.equilibrium import self_propulsion_point

    model = ShipModel(load_scenario(args.scenario))
    if args.speed:
        speed = target_speed(args.speed)
    else:
        speed = model.initial.approach_speed
        if not speed:
            raise ScenarioError("initial.u", "give the approach speed (initial.u) or --speed")
    point = self_propulsion_point(model, speed, args.propeller)
    (omega,) = point.solved.values()
    print(f"{model.name}: self-propulsion at {speed:.4f} m/s ({speed * 3600 / 1852:.2f} kn): "
          f"{omega * 30 / np.pi:.3f} rpm ({omega / (2 * np.pi):.4f} rps)")
    for line in point.warnings:
        announce(f"warning: {line}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    trim = sub.add_parser("trim", help="self-propulsion propeller speed for a straight run")
    trim.add_argument("scenario", help="a scenario file (YAML) with a propeller")
    trim.add_argument("--speed", help="ship speed with unit (default: initial.u of the scenario)")
    trim.add_argument("--propeller", help="name of the propeller force model (default: the first propeller)")
    trim.set_defaults(func=main)
