"""`shipsym hydrodb`: hydrodynamic databases (build, convert)."""
from __future__ import annotations

import argparse

from ..errors import ScenarioError
from .common import announce, options_named


def build(args: argparse.Namespace) -> int:
    import numpy as np

    from ..hydro.hydrodb import write_database
    from ..io.files import checked_output
    from ..loading.bem import vessel_database

    checked_output(args.output, "-o/--output", ".nc")
    try:
        headings = np.radians([float(h) for h in args.headings.split(",")])
    except ValueError:
        raise ScenarioError(
            "--headings", f"expected comma-separated angles in degrees; got {args.headings!r}"
        ) from None
    options = {"omega_min/omega_max": "--omega-min/--omega-max", "n_omega": "--n-omega", "stations": "--stations",
               "levels": "--levels", "headings": "--headings", "stations/levels": "--stations/--levels"}
    with options_named(options):
        ds = vessel_database(args.vessel, omega_min=args.omega_min, omega_max=args.omega_max, n_omega=args.n_omega,
                             headings=headings, stations=args.stations, levels=args.levels,
                             water_depth=args.water_depth, lid=not args.no_lid, announce=announce)
    write_database(ds, args.output)
    print(f"wrote {args.output}: {args.n_omega} frequencies {args.omega_min:g}–{args.omega_max:g} rad/s, "
          f"{len(headings)} headings, {ds.attrs['shipsym_mesh']}, rotation centre at the body origin")
    return 0


def convert(args: argparse.Namespace) -> int:
    import numpy as np

    from ..hydro.hydrodb import read_database, write_plain
    from ..scenario.units import parse_quantity
    from ..hydro.wamit import read_wamit

    from ..io.files import checked_output
    from ..scenario.units import check_range

    def q(text: str, dim: str, name: str) -> float:
        if name == "--water-depth" and text.strip() == "inf":
            return float("inf")  # deep water
        return check_range(parse_quantity(text, dim, name), name, positive=True)

    checked_output(args.output, "-o/--output", ".nc")
    ds = read_wamit(args.stem, rho=q(args.rho, "density", "--rho"), g=q(args.g, "acceleration", "--g"),
                    length=q(args.ulen, "length", "--ulen"), water_depth=q(args.water_depth, "length", "--water-depth"))
    write_plain(ds, args.output)
    db = read_database(args.output)  # what the force models will see
    print(
        f"wrote {args.output}: {len(db.omega)} frequencies {db.omega.min():.3g}–{db.omega.max():.3g} rad/s, "
        f"{len(db.heading)} headings, A(inf) "
        f"{'from the file' if np.any(np.isinf(ds.omega.values)) else 'taken as A at the highest frequency'}"
    )
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    hdb = sub.add_parser("hydrodb", help="hydrodynamic database (Capytaine)")
    hsub = hdb.add_subparsers(dest="hydrodb_command", required=True)
    hb = hsub.add_parser("build", help="run Capytaine on the vessel's parametric hull mesh")
    hb.add_argument("vessel", help="a vessel file, e.g. scenarios/vessels/kvlcc2.yaml")
    hb.add_argument("-o", "--output", required=True, help="the database file to write (.nc)")
    hb.add_argument("--omega-min", type=float, default=0.1, help="rad/s")
    hb.add_argument("--omega-max", type=float, default=1.6, help="rad/s")
    hb.add_argument("--n-omega", type=int, default=31)
    hb.add_argument("--headings", default="0,30,60,90,120,150,180", help="degrees, relative to the bow")
    hb.add_argument("--stations", type=int, default=40)
    hb.add_argument("--levels", type=int, default=10)
    hb.add_argument("--water-depth", type=float, default=float("inf"), help="m (default deep water)")
    hb.add_argument("--no-lid", action="store_true", help="no interior lid against irregular frequencies")
    hb.set_defaults(func=build)
    hc = hsub.add_parser("convert", help="WAMIT output (STEM.1, STEM.3fk, STEM.3sc) to a database file")
    hc.add_argument("stem", help="the WAMIT output files' common name, e.g. run/kvlcc2 for kvlcc2.1 …")
    hc.add_argument("-o", "--output", required=True, help="the database file to write (.nc)")
    hc.add_argument("--ulen", default="1 m", help="WAMIT's length scale ULEN (default 1 m)")
    hc.add_argument("--rho", default="1025 kg/m^3", help="water density used to dimensionalise")
    hc.add_argument("--g", default="9.81 m/s^2", help="gravity used to dimensionalise")
    hc.add_argument("--water-depth", default="inf", help="water depth (default deep water)")
    hc.set_defaults(func=convert)
