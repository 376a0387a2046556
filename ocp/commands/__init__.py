"""The optimal-control layer's commands, a module each (`register(sub)` declares its arguments; its handler calls
the layer's API), in the order `shipsym --help` lists them."""
from __future__ import annotations

#: the modules of ocp's commands
COMMANDS: tuple[str, ...] = ("optimal", "rudder_design")
