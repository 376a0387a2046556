"""`shipsym identify`: coefficients from captive tests."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import ScenarioError


def main(args: argparse.Namespace) -> int:
    import xarray as xr

    from ..captive.identify import identify
    from ..captive.measured import read_measured
    from ..io.files import atomic_write, checked_output

    source = Path(args.data)
    out = checked_output(args.output or Path("out") / f"{source.stem}_coefficients.yaml", "-o/--output", ".yaml")
    if not source.is_file():
        raise ScenarioError("", f"no such file: {source}")
    if source.suffix == ".csv":
        ds = read_measured(source)
    else:
        try:
            ds = xr.load_dataset(source)
        except (OSError, ValueError) as exc:
            raise ScenarioError(
                source.name, f"not a NetCDF file of shipsym captive ({exc.__class__.__name__})"
            ) from None
    chosen = args.hull or args.rudder or args.added_mass
    ident = identify(ds, hull=args.hull or not chosen, rudder=args.rudder or not chosen,
                     added_mass=args.added_mass or not chosen, source=source.name, explicit=bool(chosen))
    if args.vessel:
        vessel = Path(args.vessel)
        if not vessel.is_file():
            raise ScenarioError("--vessel", f"no such vessel file: {vessel}")
        from ..scenario.yamlfile import read_text, read_yaml

        vessel_text = read_text(vessel, "--vessel")
        if not isinstance(read_yaml(vessel_text, f"--vessel: {vessel.name}"), dict):
            raise ScenarioError(f"--vessel: {vessel.name}", "not a vessel file (expected a mapping of keys)")
        text = ident.vessel_file(vessel_text, vessel.name)
    else:
        text = ident.to_yaml()
    atomic_write(out, lambda tmp: Path(tmp).write_text(text))
    print(ident.report())
    print(f"wrote {out}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    idf = sub.add_parser(
        "identify", help="MMG hull, rudder and added-mass coefficients from captive tests (least squares)"
    )
    idf.add_argument(
        "data", help="a shipsym captive result (.nc) or measured captive data (.csv, columns in the README)"
    )
    idf.add_argument("--hull", action="store_true", help="the hull coefficients (and what they need)")
    idf.add_argument("--rudder", action="store_true", help="the rudder's t_R, a_H, x'_H, gamma_R, l'_R")
    idf.add_argument("--added-mass", action="store_true", help="m_x, m_y, J_z from the PMM tests")
    idf.add_argument(
        "-o",
        "--output",
        help="the coefficients (.yaml; default out/<data>_coefficients.yaml): a models: block, or with --vessel "
        "a whole vessel file",
    )
    idf.add_argument(
        "--vessel", help="a vessel file to write again with the identified coefficients (-o: the new file)"
    )
    idf.set_defaults(func=main)
