"""shipsym: a 6-DOF ship simulator with the forcing method of Babarit & Charlou (2023).

Commands: run, plot, manoeuvre, trim, equilibrium, stability, polar, sweep, captive, identify, vessel (estimate,
check), schema, codegen, fmu, sensitivity, ocp, rudder-design, hydrodb (build, convert), reproduce, bench.
Values with units are accepted where a quantity is asked for ('15 kn', '10 min').
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import stopping
from .errors import ScenarioError, ShipsymError
from .stopping import Terminated


def _seconds(text: str) -> float:
    """A time on the command line: seconds, or a value with a unit ('10 min'); argparse reports a bad one."""
    from .scenario.units import parse_quantity

    try:
        return float(text)
    except ValueError:
        pass
    try:
        return parse_quantity(text, "time", "command line")
    except ShipsymError as exc:
        raise argparse.ArgumentTypeError(f"expected a time (seconds, or a value with a unit such as '10 min'): "
                                         f"{getattr(exc, 'message', exc)}") from None
_seconds.__name__ = "time"  # argparse names the type in its message: "invalid time value"


def positive_seconds(text: str) -> float:
    """A positive, finite time on the command line."""
    value = _seconds(text)
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive, finite time; got {text!r}")
    return value


positive_seconds.__name__ = "time"


def _run_outputs(args: argparse.Namespace, name: str) -> dict[str, Path]:
    """The run's output files, checked before the run: none a folder, none in the way of another."""
    from .io.files import OutputError, checked_output

    outputs = {"nc": checked_output(args.output or Path("out") / f"{name}.nc", "-o/--output", ".nc")}
    if args.csv:
        outputs["csv"] = checked_output(args.csv, "--csv", ".csv")
    if not args.no_plot:
        outputs["png"] = checked_output(outputs["nc"].with_suffix(".png"), "-o/--output (its figure)", ".png")
    paths = [p.resolve() for p in outputs.values()]
    if len(set(paths)) < len(paths):
        raise OutputError("--csv: the CSV file would overwrite another output of the run")
    return outputs


def _run(args: argparse.Namespace) -> int:
    from .core.model import ShipModel
    from .io.files import write_all
    from .io.results import csv_writer, simulation_netcdf_writer
    from .loading.scenario_file import load_scenario
    from .solvers.simulate import simulate

    scenario = load_scenario(args.scenario)
    if args.three_dof:
        from .loading.transforms import horizontal_only

        scenario = horizontal_only(scenario)
    outputs = _run_outputs(args, scenario.name)
    model = ShipModel(scenario)
    result = simulate(model, t_end=args.t_end, dt=args.dt, solver=args.solver, compiled=not args.interpreted)
    items = [(outputs["nc"], simulation_netcdf_writer(result))]  # without xarray: a short run starts faster
    if "csv" in outputs or "png" in outputs:
        from .io.results import RunTable

        ds = RunTable(result)  # the figure and the CSV without xarray
        if "csv" in outputs:
            items.append((outputs["csv"], csv_writer(ds)))
        if "png" in outputs:
            from .io.plotting import figure_writer, run_figure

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


def announce(line: str) -> None:
    print(f"shipsym: {line}", file=sys.stderr, flush=True)


def _results(path_text: str):
    """A shipsym results file, loaded (a one-line error if it is missing or not one)."""
    from .io.results import read_results

    return Path(path_text), read_results(path_text, "RESULTS")


def _plot(args: argparse.Namespace) -> int:
    from .io.files import checked_output
    from .io.plotting import plot_run

    path, ds = _results(args.results)
    fig = checked_output(args.output if args.output else path.with_suffix(".png"), "-o/--output", ".png")
    plot_run(ds, fig)
    print(f"wrote {fig}")
    return 0


def _codegen(args: argparse.Namespace) -> int:
    from .solvers.codegen import write_standalone
    from .core.model import ShipModel
    from .loading.scenario_file import load_scenario

    from .io.files import OutputError

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise OutputError(f"-o/--output: {out} is a file; codegen writes a folder of files")
    model = ShipModel(load_scenario(args.scenario))
    for path in write_standalone(model, out):
        print(f"wrote {path}")
    return 0


def _fmu(args: argparse.Namespace) -> int:
    from .fmi.export import FmuOptions, export_fmu
    from .io.files import checked_folder, checked_output
    from .loading.scenario_file import load_scenario

    out = checked_output(args.output, "-o/--output", ".fmu")
    if args.cross_check:  # before the build: a file or a read-only folder there is one line, not a traceback after
        checked_folder(args.cross_check, "--cross-check")
    options = FmuOptions(int(args.fmi), args.interface in ("cs", "both"), args.interface in ("me", "both"))
    scenario = load_scenario(args.scenario)
    path = export_fmu(scenario, out, options, announce=announce)
    print(f"wrote {path} (FMI {args.fmi}.0, {FMU_INTERFACES[args.interface]})")
    if args.cross_check:
        from .fmi.crosscheck import write_cross_check

        written = write_cross_check(scenario, path, args.cross_check, options)
        print(f"wrote the FMI cross-check files in {sorted({str(p.parent) for p in written})}")
    return 0


#: the interfaces `shipsym fmu --interface` offers
FMU_INTERFACES = {"cs": "Co-Simulation", "me": "Model Exchange", "both": "Co-Simulation and Model Exchange"}


def _trim(args: argparse.Namespace) -> int:
    import numpy as np

    from .core.model import ShipModel
    from .loading.scenario_file import load_scenario
    from .analysis.equilibrium import self_propulsion_point

    model = ShipModel(load_scenario(args.scenario))
    if args.speed:
        speed = _target_speed(args.speed)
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


def _target_speed(text: str) -> float:
    """A --speed: a positive speed with a unit (m/s)."""
    from .scenario.units import check_range, parse_quantity

    return check_range(parse_quantity(text, "speed", "--speed"), "--speed", positive=True, unit="m/s")


def _solve_option(text: str | None, allowed: tuple[str, ...]) -> tuple[str, ...]:
    """--solve: comma-separated names among `allowed`, each once (empty: nothing solved)."""
    if text is None:
        return ()
    names = tuple(t.strip() for t in text.split(","))
    if any(not n for n in names):
        raise ScenarioError("--solve", f"expected comma-separated names among {', '.join(allowed)}; got {text!r}")
    unknown = [n for n in names if n not in allowed]
    if unknown:
        raise ScenarioError("--solve", f"cannot solve for {unknown[0]!r}; expected among {', '.join(allowed)}")
    if len(set(names)) < len(names):
        raise ScenarioError("--solve", f"{text!r} names a control twice")
    return names


def _equilibrium(args: argparse.Namespace) -> int:
    from .analysis.equilibrium import solve_equilibrium, with_heading_forced
    from .core.model import ShipModel
    from .loading.scenario_file import load_scenario

    solve = _solve_option(args.solve, ("rudder", "rpm", "speed"))
    speed = _target_speed(args.speed) if args.speed else None
    scenario = load_scenario(args.scenario)
    if args.heading_forced:
        scenario = with_heading_forced(scenario)
    eq = solve_equilibrium(ShipModel(scenario), solve=solve, speed=speed)
    print(eq.report())
    for line in eq.warnings:
        announce(f"warning: {line}")
    return 0


def _stability(args: argparse.Namespace) -> int:
    import numpy as np

    from .analysis.stability import analyse_stability
    from .io.files import checked_output
    from .io.plotting import save_figure, spiral_figure
    from .loading.scenario_file import load_scenario
    from .scenario.units import parse_quantity

    solve = tuple(s for s in _solve_option(args.solve or "rudder", ("rudder", "rpm", "none")) if s != "none")
    speed = _target_speed(args.speed) if args.speed else None
    scenario = load_scenario(args.scenario)
    figure = None
    if args.spiral:
        figure = checked_output(args.output or f"out/{scenario.name}_spiral.png", "-o/--output", ".png")
    spiral_range = parse_quantity(args.spiral_range, "angle", "--spiral-range")
    hold = parse_quantity(args.hold, "time", "--hold") if args.hold else None
    rudder = scenario.find_force("rudder")
    largest = rudder.inputs.max_angle if rudder is not None else np.pi
    if not 0 < spiral_range <= largest:
        raise ScenarioError("--spiral-range", f"expected an angle in (0, {np.degrees(largest):.3g}] deg (the rudder's "
                                              f"limit); got {np.degrees(spiral_range):.3g} deg")
    if hold is not None and not hold > 0:
        raise ScenarioError("--hold", f"expected a positive time; got {hold:g} s")
    analysis = analyse_stability(scenario, solve=solve, speed=speed, spiral=args.spiral, spiral_range=spiral_range,
                                 hold=hold)
    print(analysis.report())
    if figure is not None:
        save_figure(spiral_figure(analysis.reverse, analysis.dieudonne, f"{scenario.name}: spiral tests"), figure)
        print(f"wrote {figure}")
    return 0


def _polar(args: argparse.Namespace) -> int:
    from .analysis.polar import POLAR_SECONDS_PER_POINT, compute_polar, load_polar_spec, summary
    from .io.files import write_all
    from .io.plotting import figure_writer, polar_figure
    from .io.results import netcdf_writer

    spec = load_polar_spec(args.polar)
    outputs = _run_outputs(args, spec.name)
    items = [(outputs[k], None) for k in ("nc", "csv", "png") if k in outputs]
    points = len(spec.tws) * len(spec.twa) * len(spec.conditions)
    print(f"{spec.name}: {len(spec.tws)} TWS x {len(spec.twa)} TWA x {len(spec.conditions)} conditions "
          f"({points} steady states, about {points * POLAR_SECONDS_PER_POINT:.2g} s on one core)", file=sys.stderr,
          flush=True)
    ds = compute_polar(spec, dask_address=args.dask, progress=_progress_lines(f"{spec.name}: rows"))
    writers = [netcdf_writer(ds)]
    if args.csv:
        writers.append(lambda tmp: ds.to_dataframe().to_csv(tmp))
    if not args.no_plot:
        writers.append(figure_writer(polar_figure(ds)))
    for path in write_all([(path, w) for (path, _), w in zip(items, writers)]):
        print(f"wrote {path}")
    print(summary(ds))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from .analysis.sweep import load_sweep_spec, sweep
    from .io.files import write_all
    from .io.results import netcdf_writer, table_csv_writer

    if args.workers < 1:
        raise ScenarioError("--workers", f"expected at least 1; got {args.workers}")
    spec = load_sweep_spec(args.sweep)
    outputs = _run_outputs(args, spec.name)
    ds = sweep(spec, workers=args.workers, dask_address=args.dask,
               progress=_progress_lines(f"{spec.name}: runs"), announce=lambda line: print(line, file=sys.stderr))
    writers = [netcdf_writer(ds)]
    if args.csv:
        writers.append(table_csv_writer(ds.drop_vars([v for v in ds.data_vars if "time" in ds[v].dims]
                                                     + (["time"] if "time" in ds.coords else []))))
    for path in write_all([(outputs[k], w) for k, w in zip(("nc", "csv"), writers)]):
        print(f"wrote {path}")
    return 0


def _sensitivity(args: argparse.Namespace) -> int:
    from .analysis.sensitivity import sensitivities
    from .io.files import checked_output, write_all
    from .io.results import netcdf_writer, result_attributes, table_csv_writer
    from .loading.scenario_file import load_scenario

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


def _progress_lines(what: str):
    """A progress callback printing 'what k/n' to stderr about every tenth of the way (and at the end)."""
    shown = [-1]

    def progress(done: int, total: int) -> None:
        tenth = 10 * done // max(total, 1)
        if tenth > shown[0]:
            shown[0] = tenth
            print(f"{what} {done}/{total}", file=sys.stderr, flush=True)

    return progress


def _captive(args: argparse.Namespace) -> int:
    from .captive.programme import load_captive_spec
    from .captive.run import run_programme, steady_table
    from .io.files import write_all
    from .io.plotting import captive_figure, figure_writer
    from .io.results import netcdf_writer

    spec = load_captive_spec(args.programme)
    outputs = _run_outputs(args, spec.name)
    out, csv_path = outputs["nc"], outputs.get("csv")
    print(f"{spec.name}: {len(spec.tests)} captive tests on {spec.ship.name} (free: {', '.join(spec.free) or 'none'})",
          file=sys.stderr, flush=True)
    ds = run_programme(spec, dask_address=args.dask, progress=_progress_lines(f"{spec.name}: tests"),
                       announce=lambda line: print(f"{spec.name}: {line}", file=sys.stderr, flush=True))
    items = [(out, netcdf_writer(ds))]
    if csv_path is not None:
        items.append((csv_path, lambda tmp: steady_table(ds).to_csv(tmp, index=False)))
    if not args.no_plot:
        items.append((out.with_suffix(".png"), figure_writer(captive_figure(ds))))
    for path in write_all(items):
        print(f"wrote {path}")
    return 0


def _identify(args: argparse.Namespace) -> int:
    import xarray as xr

    from .captive.identify import identify
    from .captive.measured import read_measured
    from .io.files import atomic_write, checked_output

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
        from .scenario.yamlfile import read_text, read_yaml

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


def _manoeuvre(args: argparse.Namespace) -> int:
    from .analysis.manoeuvres import indices

    path, ds = _results(args.results)
    if "vessel_lpp" not in ds.attrs or "rudder_command" not in ds.attrs:
        raise ScenarioError("", f"{path} is not a manoeuvre run (needs a vessel with lpp and a rudder)")
    print(indices(ds).report())
    return 0


def _vessel_estimate(args: argparse.Namespace) -> int:
    import warnings

    from .estimate.particulars import read_particulars
    from .estimate.vessel import estimate_vessel, vessel_file_text
    from .io.files import atomic_write, checked_output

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


def _vessel_check(args: argparse.Namespace) -> int:
    from .scenario.units import parse_quantity
    from .studies.vessel_check import check_vessel

    print(check_vessel(args.vessel, parse_quantity(args.speed, "speed", "--speed")).report())
    return 0


def _schema(args: argparse.Namespace) -> int:
    from .loading.reference import reference

    print(reference(args.name, markdown=args.markdown))
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from .studies.reproduce import reproduce

    report = reproduce(args.output)
    print(f"wrote {report} and the figures beside it")
    return 0


def _hydrodb_convert(args: argparse.Namespace) -> int:
    import numpy as np

    from .hydro.hydrodb import read_database, write_plain
    from .scenario.units import parse_quantity
    from .hydro.wamit import read_wamit

    from .io.files import checked_output
    from .scenario.units import check_range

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


#: the most frequencies one `hydrodb build` computes
MAX_BEM_FREQUENCIES = 500


def _hydrodb_build(args: argparse.Namespace) -> int:
    import numpy as np

    try:
        import capytaine  # noqa: F401
    except ImportError:
        raise ScenarioError("", "Capytaine is needed: pip install -e '.[bem]'") from None
    from .hydro.hull import HullForm, hull_mesh
    from .hydro.hydrodb import build_database, write_database
    from .loading.scenario_file import EnvironmentSpec, read_vessel_file
    from .scenario.schema import Node

    from .io.files import checked_output

    from .solvers.base import memory_budget

    checked_output(args.output, "-o/--output", ".nc")
    path = Path(args.vessel)
    if not path.is_file():
        raise ScenarioError("", f"no such vessel file: {path}")
    if not (0 < args.omega_min < args.omega_max < np.inf):
        raise ScenarioError("--omega-min/--omega-max", f"expected 0 < min < max, finite (rad/s); got "
                                                       f"{args.omega_min:g}, {args.omega_max:g}")
    if not 1 <= args.n_omega <= MAX_BEM_FREQUENCIES:
        raise ScenarioError("--n-omega", f"expected 1 to {MAX_BEM_FREQUENCIES} frequencies; got {args.n_omega}")
    for option, value in (("--stations", args.stations), ("--levels", args.levels)):
        if not 2 <= value <= 1000:
            raise ScenarioError(option, f"expected 2 to 1000; got {value}")
    try:
        headings = np.radians([float(h) for h in args.headings.split(",")])
    except ValueError:
        raise ScenarioError(
            "--headings", f"expected comma-separated angles in degrees; got {args.headings!r}"
        ) from None
    if not np.all(np.isfinite(headings)):
        raise ScenarioError("--headings", f"expected finite angles; got {args.headings!r}")
    # Capytaine's dense influence matrices: two complex N x N (N panels, about 2 per station and level)
    size = 2 * 16.0 * (2 * args.stations * args.levels) ** 2
    if size > memory_budget():
        raise ScenarioError("--stations/--levels", f"about {2 * args.stations * args.levels:,} panels: the BEM "
                            f"matrices would need {size / 1e9:.3g} GB, over the memory budget of "
                            f"{memory_budget() / 1e9:g} GB (SHIPSYM_MEMORY_BUDGET)")
    vessel = read_vessel_file(Node({"file": str(path.resolve())}, "vessel", path.parent), EnvironmentSpec())
    form = HullForm.from_particulars(vessel, f"{path.name}: particulars").solved()
    mesh = hull_mesh(form, args.stations, args.levels)
    omegas = np.linspace(args.omega_min, args.omega_max, args.n_omega)
    announce(f"{len(mesh.faces)} panels x {len(omegas)} frequencies x {len(headings)} headings: Capytaine runs now")
    ds = build_database(mesh, omegas, headings, water_depth=args.water_depth, lid=not args.no_lid)
    ds.attrs["shipsym_mesh"] = f"parametric {vessel.name}: {args.stations} stations x {args.levels} levels"
    write_database(ds, args.output)
    print(f"wrote {args.output}: {len(omegas)} frequencies {args.omega_min:g}–{args.omega_max:g} rad/s, "
          f"{len(headings)} headings, {len(mesh.faces)} panels, rotation centre at the body origin")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from .studies.bench import run_benchmarks

    run_benchmarks(quick=args.quick)
    return 0


def _sweep_arguments(parser: argparse.ArgumentParser, what: str, csv_rows: str) -> None:
    """The outputs and the cluster of a command that sweeps in parallel (polar, captive)."""
    parser.add_argument("-o", "--output", help=f"{what} (.nc); default out/<name>.nc (figure next to it, .png)")
    parser.add_argument("--csv", help=f"also write CSV ({csv_rows})")
    parser.add_argument("--no-plot", action="store_true", help="do not write the figure")
    parser.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")


def build_parser(plugins: bool = True) -> argparse.ArgumentParser:
    """The command line; `plugins`: also the commands installed packages add (read from their entry points,
    which costs a built-in command 60-80 ms of importlib.metadata at every start)."""
    from .solvers.names import SOLVER_NAMES

    from .version import __version__

    parser = argparse.ArgumentParser(prog="shipsym", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"shipsym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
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
    run.set_defaults(func=_run)
    plot = sub.add_parser("plot", help="plot motions and extra force of a results file")
    plot.add_argument("results", help="a results file written by shipsym run (.nc)")
    plot.add_argument("-o", "--output", help="figure file (.png)")
    plot.set_defaults(func=_plot)
    cg = sub.add_parser("codegen", help="write standalone C code of the right-hand side and its Jacobian")
    cg.add_argument("scenario", help="a scenario file (YAML)")
    cg.add_argument("-o", "--output", required=True, help="output directory")
    cg.set_defaults(func=_codegen)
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
    fmu.set_defaults(func=_fmu)
    trim = sub.add_parser("trim", help="self-propulsion propeller speed for a straight run")
    trim.add_argument("scenario", help="a scenario file (YAML) with a propeller")
    trim.add_argument("--speed", help="ship speed with unit (default: initial.u of the scenario)")
    trim.add_argument("--propeller", help="name of the propeller force model (default: the first propeller)")
    trim.set_defaults(func=_trim)
    eqp = sub.add_parser("equilibrium", help="the steady state by Newton on the exact Jacobian (straight or turning)")
    eqp.add_argument("scenario", help="a scenario file (YAML); a forced heading makes a straight course")
    eqp.add_argument("--solve", help="what to solve for: rudder (a straight course), rpm (needs --speed), speed (at "
                                     "the scenario's rpm; the default), e.g. rudder,rpm")
    eqp.add_argument("--speed", help="target speed with a unit, e.g. '15 kn' (with --solve rpm)")
    eqp.add_argument("--heading-forced", action="store_true",
                     help="hold the heading by a yaw moment (mu: the steady moment the course needs)")
    eqp.set_defaults(func=_equilibrium)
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
    st.set_defaults(func=_stability)
    po = sub.add_parser("polar", help="sailing polar: balanced steady states over true wind speed and angle")
    po.add_argument("polar", help="a polar file (YAML), e.g. scenarios/kvlcc2_sails_polar.yaml")
    _sweep_arguments(po, "the polar", "one row per condition, TWS, TWA")
    po.set_defaults(func=_polar)
    swp = sub.add_parser("sweep", help="one scenario over a grid, a list of cases or random samples of its "
                                       "parameters: indices, values at times, extremes per run")
    swp.add_argument("sweep", help="a sweep file (YAML), e.g. scenarios/kvlcc2_rudder_sweep.yaml")
    swp.add_argument("-o", "--output", help="results (.nc); default out/<name>.nc")
    swp.add_argument("--csv", help="also write CSV (one row per run)")
    swp.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")
    swp.add_argument("--workers", type=int, default=2, help="processes of the local pool (1: this process)")
    swp.set_defaults(func=_sweep, no_plot=True)
    sen = sub.add_parser("sensitivity", help="exact derivatives of turning indices and outputs at times with respect "
                         "to parameters (forward AD through the run), normalised and ranked")
    sen.add_argument("scenario", help="a scenario file (YAML): a turning circle for the indices")
    sen.add_argument("--of", required=True, help="quantities, comma-separated: advance, transfer, tactical_diameter, "
                     "time_to_90, time_to_180, speed_ratio, or VARIABLE@TIME (psi@600)")
    sen.add_argument("--wrt", required=True, help="parameters, comma-separated, by model name (mmg_hull.Y_v, "
                     "rudder.area); patterns such as 'mmg_hull.[YN]_*' stand for all they match")
    sen.add_argument("-o", "--output", help="also write the Dataset (.nc)")
    sen.add_argument("--csv", help="also write CSV (one row per quantity and parameter)")
    sen.set_defaults(func=_sensitivity)
    cap = sub.add_parser("captive", help="virtual towing tank: captive tests by the forcing method (rig forces, "
                                         "steady values, PMM harmonics)")
    cap.add_argument("programme", help="a captive-test file (YAML), e.g. scenarios/kvlcc2_captive.yaml")
    _sweep_arguments(cap, "the results", "the steady values, one row per test")
    cap.set_defaults(func=_captive)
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
    idf.set_defaults(func=_identify)
    man = sub.add_parser("manoeuvre", help="turning-circle or zig-zag indices of a results file, with IMO criteria")
    man.add_argument("results", help="a results file of a turning circle or zig-zag run (.nc)")
    man.set_defaults(func=_manoeuvre)
    rep = sub.add_parser("reproduce", help="the paper's cases: figures and paper_reproduction.md")
    rep.add_argument("-o", "--output", default="out/reproduce",
                     help="output folder (default out/reproduce; the committed report: -o reports)")
    rep.set_defaults(func=_reproduce)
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
    hb.set_defaults(func=_hydrodb_build)
    hc = hsub.add_parser("convert", help="WAMIT output (STEM.1, STEM.3fk, STEM.3sc) to a database file")
    hc.add_argument("stem", help="the WAMIT output files' common name, e.g. run/kvlcc2 for kvlcc2.1 …")
    hc.add_argument("-o", "--output", required=True, help="the database file to write (.nc)")
    hc.add_argument("--ulen", default="1 m", help="WAMIT's length scale ULEN (default 1 m)")
    hc.add_argument("--rho", default="1025 kg/m^3", help="water density used to dimensionalise")
    hc.add_argument("--g", default="9.81 m/s^2", help="gravity used to dimensionalise")
    hc.add_argument("--water-depth", default="inf", help="water depth (default deep water)")
    hc.set_defaults(func=_hydrodb_convert)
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
    est.set_defaults(func=_vessel_estimate)
    chk = vsub.add_parser("check", help="displacement, GM, radii of gyration, C', self-propulsion, a 35 deg turn")
    chk.add_argument("vessel", help="a vessel file (YAML), e.g. scenarios/vessels/kvlcc2.yaml")
    chk.add_argument("--speed", required=True, help="approach speed with a unit, e.g. '15.5 kn'")
    chk.set_defaults(func=_vessel_check)
    sch = sub.add_parser("schema", help="the vessel-file reference: every key's meaning, unit, default, range")
    sch.add_argument("name", nargs="?", help="a force model (e.g. mmg_hull), 'vessel', 'scenario' or 'particulars'; "
                                            "default: the vessel file and every force model")
    sch.add_argument("--markdown", action="store_true", help="Markdown tables instead of text")
    sch.set_defaults(func=_schema)
    bench = sub.add_parser("bench", help="measure compiled C vs interpreter vs numpy, and RK4 steps/s")
    bench.add_argument("--quick", action="store_true", help="fewer repetitions")
    bench.set_defaults(func=_bench)
    if plugins:
        add_plugin_commands(sub)
    return parser


def add_plugin_commands(sub) -> None:
    """The commands installed packages add through their `shipsym.commands` entry points."""
    from .plugins import plugin_entry_points

    for register in plugin_entry_points("shipsym.commands"):
        register(sub)


def parser_for(argv: list[str]) -> argparse.ArgumentParser:
    """The parser a command line needs: the plug-in commands added only when it names no built-in one."""
    command = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(plugins=False)
    sub = next(a for a in parser._subparsers._group_actions if a.dest == "command")
    if command not in sub.choices:
        add_plugin_commands(sub)
    return parser


def _on_sigterm(signum, frame) -> None:
    stopping.request("terminated")
    _quiet_threads()
    _stop_children()
    raise Terminated()


def _on_sigint(signum, frame) -> None:
    stopping.request("interrupted")
    raise KeyboardInterrupt()


def _quiet_threads() -> None:
    """Once the command stops, the pool's management thread sees its workers vanish and would print its own
    traceback (InvalidStateError: CANCELLED): threads are silent from then on."""
    import threading

    threading.excepthook = lambda args: None


def _plain_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings on the command line: one plain line each, no source line."""
    print(f"shipsym: warning: {message}", file=sys.stderr if file is None else file)


def main(argv: list[str] | None = None) -> int:
    import signal
    import warnings

    args = parser_for(sys.argv[1:] if argv is None else argv).parse_args(argv)
    warnings.showwarning = _plain_warning
    stopping.clear()  # a stop belongs to one command (main may run several in one process)
    previous = signal.signal(signal.SIGTERM, _on_sigterm) if _main_thread() else None
    previous_int = signal.signal(signal.SIGINT, _on_sigint) if _main_thread() else None
    try:
        return args.func(args)
    except ShipsymError as exc:  # the user's input or run, in one line; anything else is a bug: a traceback
        if stopping.requested():
            return _stopped()
        print(f"shipsym: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (`| head`): stop quietly, as other command-line tools do
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except KeyboardInterrupt:
        stopping.request(stopping.requested() or "interrupted")
        return _stopped()
    except Terminated:
        return _stopped()
    except Exception:
        if stopping.requested():  # a native call (CasADi, IPOPT) turned the signal into its own error
            return _stopped()
        raise
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if previous_int is not None:
            signal.signal(signal.SIGINT, previous_int)


def _stopped() -> int:
    """The end of a command a signal stopped, however it came back."""
    _quiet_threads()
    _stop_children()
    if stopping.requested() == "terminated":
        print("shipsym: terminated", file=sys.stderr)
        return 143
    print("\nshipsym: interrupted" if sys.stderr.isatty() else "shipsym: interrupted", file=sys.stderr)
    return 130


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _stop_children() -> None:
    """Process-pool workers and the optimised builds started in the background must not outlive a stopped
    command (a build finishing later would write into the cache after it)."""
    import multiprocessing

    from .solvers.compiled import stop_background_builds

    for child in multiprocessing.active_children():
        child.terminate()
    stop_background_builds()


if __name__ == "__main__":
    sys.exit(main())
