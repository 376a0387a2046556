"""The solvers' names, as scenario files and the command line spell them (without loading CasADi: the command
line's help lists them); `registry.py` maps each to its class, and a test keeps the two in step."""
from __future__ import annotations

SOLVER_NAMES: tuple[str, ...] = ("rk4", "dopri5", "cvodes")
