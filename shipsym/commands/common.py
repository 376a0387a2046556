"""What the commands share: times and speeds on the command line, checked outputs, progress lines, the
messages of a command (an extension's commands use them too, through `shipsym.extend`)."""
from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from ..errors import ScenarioError, ShipsymError


def seconds(text: str) -> float:
    """A time on the command line: seconds, or a value with a unit ('10 min'); argparse reports a bad one."""
    from ..scenario.units import parse_quantity

    try:
        return float(text)
    except ValueError:
        pass
    try:
        return parse_quantity(text, "time", "command line")
    except ShipsymError as exc:
        raise argparse.ArgumentTypeError(f"expected a time (seconds, or a value with a unit such as '10 min'): "
                                         f"{getattr(exc, 'message', exc)}") from None
seconds.__name__ = "time"  # argparse names the type in its message: "invalid time value"


def positive_seconds(text: str) -> float:
    """A positive, finite time on the command line."""
    value = seconds(text)
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive, finite time; got {text!r}")
    return value


positive_seconds.__name__ = "time"


def run_outputs(args: argparse.Namespace, name: str) -> dict[str, Path]:
    """The run's output files, checked before the run: none a folder, none in the way of another."""
    from ..io.files import OutputError, checked_output

    outputs = {"nc": checked_output(args.output or Path("out") / f"{name}.nc", "-o/--output", ".nc")}
    if args.csv:
        outputs["csv"] = checked_output(args.csv, "--csv", ".csv")
    if not args.no_plot:
        outputs["png"] = checked_output(outputs["nc"].with_suffix(".png"), "-o/--output (its figure)", ".png")
    paths = [p.resolve() for p in outputs.values()]
    if len(set(paths)) < len(paths):
        raise OutputError("--csv: the CSV file would overwrite another output of the run")
    return outputs


def announce(line: str) -> None:
    print(f"shipsym: {line}", file=sys.stderr, flush=True)


def results_file(path_text: str):
    """A shipsym results file, loaded (a one-line error if it is missing or not one)."""
    from ..io.results import read_results

    return Path(path_text), read_results(path_text, "RESULTS")


def target_speed(text: str) -> float:
    """A --speed: a positive speed with a unit (m/s)."""
    from ..scenario.units import check_range, parse_quantity

    return check_range(parse_quantity(text, "speed", "--speed"), "--speed", positive=True, unit="m/s")


def solve_option(text: str | None, allowed: tuple[str, ...]) -> tuple[str, ...]:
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


def progress_lines(what: str):
    """A progress callback printing 'what k/n' to stderr about every tenth of the way (and at the end)."""
    shown = [-1]

    def progress(done: int, total: int) -> None:
        tenth = 10 * done // max(total, 1)
        if tenth > shown[0]:
            shown[0] = tenth
            print(f"{what} {done}/{total}", file=sys.stderr, flush=True)

    return progress


def sweep_arguments(parser: argparse.ArgumentParser, what: str, csv_rows: str) -> None:
    """The outputs and the cluster of a command that sweeps in parallel (polar, captive)."""
    parser.add_argument("-o", "--output", help=f"{what} (.nc); default out/<name>.nc (figure next to it, .png)")
    parser.add_argument("--csv", help=f"also write CSV ({csv_rows})")
    parser.add_argument("--no-plot", action="store_true", help="do not write the figure")
    parser.add_argument("--dask", help="address of a Dask scheduler (default: a local process pool)")


@contextmanager
def options_named(options: Mapping[str, str]) -> Iterator[None]:
    """The API names a bad argument by its parameter ('spiral_range: …'); on the command line the same message
    names the option that gave it ('--spiral-range: …'). The checks stay in the API, one place for both."""
    try:
        yield
    except ScenarioError as exc:
        if exc.path in options:
            raise ScenarioError(options[exc.path], exc.message) from None
        raise
