"""Time integration of a `ShipModel`: solver objects behind one dispatcher (`simulate`), the compiled-code
cache and standalone code generation.

    shipsym.simulate(model, solver=shipsym.solvers.Dopri5(rtol=1e-8, atol=1e-8))
"""
from ..lazy import lazy_exports

_NAMES = {
    "SimulationResult": ("shipsym.solvers.base", "SimulationResult"),
    "Solver": ("shipsym.solvers.base", "Solver"),
    "Cvodes": ("shipsym.solvers.cvodes", "Cvodes"),
    "Dopri5": ("shipsym.solvers.dopri5", "Dopri5"),
    "RK4": ("shipsym.solvers.rk4", "RK4"),
}
__getattr__ = lazy_exports("shipsym.solvers", globals(), _NAMES)

__all__ = ["Cvodes", "Dopri5", "RK4", "SimulationResult", "Solver"]
