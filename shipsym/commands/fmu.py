"""`shipsym fmu`: an FMU of a scenario."""
from __future__ import annotations

import argparse

from .common import announce


#: the interfaces `shipsym fmu --interface` offers
FMU_INTERFACES = {"cs": "Co-Simulation", "me": "Model Exchange", "both": "Co-Simulation and Model Exchange"}


def main(args: argparse.Namespace) -> int:
    from ..fmi.export import FmuOptions, export_fmu
    from ..io.files import checked_folder, checked_output
    from ..loading.scenario_file import load_scenario

    out = checked_output(args.output, "-o/--output", ".fmu")
    if args.cross_check:  # before the build: a file or a read-only folder there is one line, not a traceback after
        checked_folder(args.cross_check, "--cross-check")
    options = FmuOptions(int(args.fmi), args.interface in ("cs", "both"), args.interface in ("me", "both"))
    scenario = load_scenario(args.scenario)
    path = export_fmu(scenario, out, options, announce=announce)
    print(f"wrote {path} (FMI {args.fmi}.0, {FMU_INTERFACES[args.interface]})")
    if args.cross_check:
        from ..fmi.crosscheck import write_cross_check

        written = write_cross_check(scenario, path, args.cross_check, options)
        print(f"wrote the FMI cross-check files in {sorted({str(p.parent) for p in written})}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    fmu = sub.add_parser("fmu", help="an FMU of the scenario (FMI 2.0 or 3.0, Co-Simulation and Model Exchange), "
                         "compiled here, no Python inside")
    fmu.add_argument("scenario", help="a scenario file (YAML)")
    fmu.add_argument("-o", "--output", required=True, help="the FMU file (.fmu)")
    fmu.add_argument("--fmi", choices=("2", "3"), default="2", help="FMI version (default 2: what OSP's libcosim "
                     "runs)")
    fmu.add_argument("--interface", choices=tuple(FMU_INTERFACES), default="both",
                     help="cs: Co-Simulation (RK4 in doStep), me: Model Exchange (the importer integrates), both "
                     "(default)")
    fmu.add_argument("--cross-check", metavar="DIR", help="also write the FMI cross-check folders under DIR (the "
                     "FMU, _ref.csv from shipsym run with the FMU's step, _in.csv, _ref.opt, ReadMe.txt)")
    fmu.set_defaults(func=main)
