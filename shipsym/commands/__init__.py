"""The commands of `shipsym`, a module each (`register(sub)` adds its arguments; its handler calls the public
API), in the order `shipsym --help` lists them; the parser is assembled from them in `cli.build_parser`."""
from __future__ import annotations

#: the modules of the built-in commands, in the order of the help
COMMANDS: tuple[str, ...] = ("run", "plot", "codegen", "fmu", "trim", "equilibrium", "stability", "polar", "sweep",
                              "sensitivity", "captive", "identify", "manoeuvre", "reproduce", "hydrodb", "vessel",
                              "schema", "bench")
