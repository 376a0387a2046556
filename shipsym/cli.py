"""shipsym: a 6-DOF ship simulator with the forcing method of Babarit & Charlou (2023).

Commands: run, plot, manoeuvre, trim, equilibrium, stability, polar, sweep, captive, identify, vessel (estimate,
check), schema, codegen, fmu, sensitivity, ocp, rudder-design, hydrodb (build, convert), reproduce, bench.
Values with units are accepted where a quantity is asked for ('15 kn', '10 min').
"""
from __future__ import annotations

import argparse
import importlib
import sys

from . import stopping
from .commands import COMMANDS
from .errors import ShipsymError
from .stopping import Terminated


def build_parser(plugins: bool = True) -> argparse.ArgumentParser:
    """The command line, assembled from the command modules (`shipsym.commands`); `plugins`: also the commands
    installed packages add (read from their entry points, which costs a built-in command 60-80 ms of
    importlib.metadata at every start)."""
    from .version import __version__

    parser = argparse.ArgumentParser(prog="shipsym", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"shipsym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"{__package__}.commands.{name}").register(sub)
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
