"""`shipsym sensitivity`: exact sensitivities."""
from __future__ import annotations

import argparse

from ..errors import ScenarioError


def main(args: argparse.Namespace) -> int:
    from ..analysis.sensitivity import sensitivities
    from ..io.files import checked_output, write_all
    from ..io.results import netcdf_writer, result_attributes, table_csv_writer
    from ..loading.scenario_file import load_scenario

    out = checked_output(args.output, "-o/--output", ".nc") if args.output else None
    csv = checked_output(args.csv, "--csv", ".csv") if args.csv else None
    sc = load_scenario(args.scenario)
    of = [q.strip() for q in args.of.split(",") if q.strip()]
    wrt = [w.strip() for w in args.wrt.split(",") if w.strip()]
    if not of:
        raise ScenarioError("--of", "name at least one quantity")
    result = sensitivities(sc, of, wrt)
    print(f"{sc.name}: exact sensitivities by {result.method}")
    print(result.table())
    for q in result.of:
        ranked = ", ".join(f"{n} {v:+.3f}" for n, v in result.ranking(q)[:5])
        print(f"  {q}: {ranked}")
    for note in result.notes:
        print(f"  note: {note}")
    ds = result.to_dataset(result_attributes("sensitivity", sc.name, sc.text, scenario_name=sc.name,
                                             solver=result.solver, method=result.method,
                                             notes="\n".join(result.notes), dt=sc.simulation.dt,
                                             output_step=sc.simulation.output_step))
    writers = []
    if out is not None:
        writers.append((out, netcdf_writer(ds)))
    if csv is not None:
        writers.append((csv, table_csv_writer(ds[["value", "derivative", "normalised", "parameter_value"]])))
    for path in write_all(writers):
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add the command to the subparsers `sub`."""
    sen = sub.add_parser("sensitivity", help="exact derivatives of turning indices and outputs at times with respect "
                         "to parameters (forward AD through the run), normalised and ranked")
    sen.add_argument("scenario", help="a scenario file (YAML): a turning circle for the indices")
    sen.add_argument("--of", required=True, help="quantities, comma-separated: advance, transfer, tactical_diameter, "
                     "time_to_90, time_to_180, speed_ratio, or VARIABLE@TIME (psi@600)")
    sen.add_argument("--wrt", required=True, help="parameters, comma-separated, by model name (mmg_hull.Y_v, "
                     "rudder.area); patterns such as 'mmg_hull.[YN]_*' stand for all they match")
    sen.add_argument("-o", "--output", help="also write the Dataset (.nc)")
    sen.add_argument("--csv", help="also write CSV (one row per quantity and parameter)")
    sen.set_defaults(func=main)
