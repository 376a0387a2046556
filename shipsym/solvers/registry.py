"""The solvers `simulation.solver` and `simulate(solver=…)` choose by name — one line per solver (and its name
in `names.py`)."""
from __future__ import annotations

from .base import Solver
from .cvodes import Cvodes
from .dopri5 import Dopri5
from .names import SOLVER_NAMES
from .rk4 import RK4

#: solver name -> class
SOLVERS: dict[str, type[Solver]] = {cls.name: cls for cls in (RK4, Dopri5, Cvodes)}

__all__ = ["SOLVERS", "SOLVER_NAMES"]
