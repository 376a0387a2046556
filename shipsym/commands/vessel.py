"""`shipsym vessel`: a vessel file from particulars (estimate, check)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import ScenarioError


def estimate(args: argparse.Namespace) -> int:
    import warnings

    from ..estimate.particulars import read_particulars
    from ..estimate.vessel import estimate_vessel, vessel_file_text
    from ..io.files import atomic_write, checked_output

    out = checked_output(args.output, "--output")
    if out.suffix.lower() not in (".yaml", ".yml"):
        raise ScenarioError("--output", f"expected a .yaml file; got {args.output!r}")
    if out.exists() and out.resolve() == Path(args.particulars).resolve():
        raise ScenarioError("--output", f"{args.output} is the particulars file itself: it would be overwritten; "
                                        "give another file")
    particulars = read_particulars(args.particulars)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # written into the file and printed below, once each
        vessel = estimate_vessel(particulars, args.method, allow_low_gm=args.allow_low_gm)
    text = vessel_file_text(vessel)
    atomic_write(out, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    for w in vessel.warnings:
        print(f"shipsym: warning: {w}", file=sys.stderr)
    print(f"wrote {out}")
    return 0


def check(args: argparse.Namespace) -> int:
    from ..scenario.units import parse_quantity
    from ..studies.vessel_check import check_vessel

    print(check_vessel(args.vessel, parse_quantity(args.speed, "speed", "--speed")).report())
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    ves = sub.add_parser("vessel", help="a vessel file from main particulars (estimate)")
    vsub = ves.add_subparsers(dest="vessel_command", required=True, help="estimate or check")
    est = vsub.add_parser("estimate", help="MMG coefficients from main particulars by published regressions")
    est.add_argument("particulars", help="a particulars file (YAML; `shipsym schema particulars` lists its keys)")
    est.add_argument("-o", "--output", required=True, help="the vessel file to write (.yaml)")
    est.add_argument("--allow-low-gm", action="store_true",
                     help="write a GM_T below 0.15 m (the IMO intact-stability minimum), or negative, with a warning "
                     "instead of refusing it")
    est.add_argument("--method", default="kijima", choices=("kijima", "yoshimura", "clarke"),
                     help="hull derivatives: kijima (default; Kijima et al. 1990, full hulls, with trim), yoshimura "
                     "(Yoshimura & Masumoto 2011, fine hulls, cubic terms) or clarke (Kijima's with the linear "
                     "ones by Clarke et al. 1983)")
    est.set_defaults(func=estimate)
    chk = vsub.add_parser("check", help="displacement, GM, radii of gyration, C', self-propulsion, a 35 deg turn")
    chk.add_argument("vessel", help="a vessel file (YAML), e.g. scenarios/vessels/kvlcc2.yaml")
    chk.add_argument("--speed", required=True, help="approach speed with a unit, e.g. '15.5 kn'")
    chk.set_defaults(func=check)
