"""`simulate`: one entry point for every solver — parameters by name, an initial state like the YAML
`initial:`, the checks before the run, one definition of wall time, the result."""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import casadi as ca
import numpy as np

from ..core.model import ShipModel, quaternion_gain
from ..errors import SolverError
from ..names import QUATERNION_GAIN
from ..scenario.initial import parse_initial
from ..scenario.spec import InitialSpec
from .base import (
    SimulationResult,
    Solver,
    TimeGrid,
    check_finite_start,
    memory_budget,
    solver_option,
    variable_index,
    warn_on_envelopes,
)
from .registry import SOLVER_NAMES, SOLVERS


def check_memory(model: ShipModel, grid) -> None:
    """Refuse, before it starts, a run whose results would not fit the memory budget."""
    budget = memory_budget()
    size = 8.0 * (grid.n + 1) * (model.n_states + len(model.channels)) * 2  # results and the chunks they come from
    if size > budget:
        raise SolverError(f"the run would keep {grid.n + 1:,} outputs of {model.n_states + len(model.channels)} "
                          f"variables, about {size / 1e9:.3g} GB, over the memory budget of {budget / 1e9:g} GB "
                          "(SHIPSYM_MEMORY_BUDGET): give a larger simulation.output_step or a shorter t_end")


def _parameter_vector(model: ShipModel, p: Any) -> np.ndarray:
    """A whole parameter vector given by the caller: numbers, one per model parameter, finite."""
    try:
        vector = np.array(p, dtype=float)
    except (TypeError, ValueError):
        raise SolverError(
            f"p: expected {model.parameters.size} numbers (model.parameter_values()); got {p!r}"
        ) from None
    if vector.shape != (model.parameters.size,):
        raise SolverError(f"p: expected a vector of {model.parameters.size} parameters; got shape {vector.shape}")
    if not np.all(np.isfinite(vector)):
        k = int(np.argmax(~np.isfinite(vector)))
        raise SolverError(f"p: {model.parameters.names[k]} is not finite")
    return vector


def solver_for(solver: str | Solver | None, model: ShipModel, dt: float | None = None, rtol: float | None = None,
               atol: float | None = None) -> Solver:
    """A solver object: given, by name, or the scenario's, with unset options from the scenario."""
    sim = model.simulation
    if solver is None or isinstance(solver, str):
        name = sim.solver if solver is None else solver
        if name not in SOLVERS:
            raise SolverError(f"unknown solver {name!r}; expected one of {', '.join(SOLVER_NAMES)}")
        cls = SOLVERS[name]
        solver = cls(dt=dt) if cls.fixed_step else cls(rtol=rtol, atol=atol)
    elif dt is not None or rtol is not None or atol is not None:
        raise SolverError("give dt, rtol and atol to the solver object, not beside it")
    return solver.with_defaults(sim)


class DelayedBar:
    """A progress bar that appears once a run has taken `delay` seconds, as tqdm's `delay` does, and imports tqdm
    only then: importing it costs a short run 40 ms (its version lookup), for a bar it never shows."""

    def __init__(self, total: int, desc: str, enabled: bool = True, delay: float = 2.0) -> None:
        self.total, self.desc, self.enabled, self.delay = total, desc, enabled, delay
        self.done = 0
        self.start = time.perf_counter()
        self.bar = None

    def update(self, n: int) -> None:
        self.done += n
        if self.bar is not None:
            self.bar.update(n)
        elif self.enabled and time.perf_counter() - self.start >= self.delay:
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, initial=self.done, unit="out", desc=self.desc, leave=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def simulate(
    model: ShipModel,
    *,
    t_end: float | None = None,
    solver: str | Solver | None = None,
    dt: float | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    parameters: Mapping[str, float] | None = None,
    p: np.ndarray | None = None,
    initial: Mapping[str, Any] | InitialSpec | None = None,
    compiled: bool = True,
    progress: bool = True,
) -> SimulationResult:
    """Integrate the model from its initial state to `t_end`: ``prepare(...).run(...)`` in one call.

    Parameters
    ----------
    model : ShipModel
        The built model.
    t_end : float, optional
        End time, s (default: the scenario's ``simulation.t_end``); on the output grid.
    solver : str or Solver, optional
        ``"rk4"``, ``"dopri5"``, ``"cvodes"`` or a solver object (``shipsym.solvers.RK4(dt=0.05)``,
        ``Dopri5(rtol=1e-8)``); default the scenario's.
    dt : float, optional
        RK4 step, s.
    rtol, atol : float, optional
        Tolerances of the adaptive solvers (relative; absolute in the states' SI units).
    parameters : mapping of str to float, optional
        Parameter values by name, SI (``{"rudder.area": 120.0}`` in m^2), over the defaults.
    p : numpy.ndarray, optional
        The whole parameter vector instead (SI, in the order of ``model.parameters``).
    initial : mapping, optional
        Like the YAML ``initial:`` section, values with units (``{"u": "15 kn", "psi": "10 deg"}``); replaces
        the scenario's.
    compiled : bool
        Run the generated C loop (default) rather than CasADi's interpreter.
    progress : bool
        Show a progress bar.

    Returns
    -------
    SimulationResult
        Output times (s), states and output channels (SI), by name: ``res["psi"]``.
    """
    run = prepare(model, t_end=t_end, solver=solver, dt=dt, rtol=rtol, atol=atol, compiled=compiled,
                  progress=progress)
    return run.run(parameters=parameters, p=p, initial=initial)


def prepare(model: ShipModel, *, t_end: float | None = None, solver: str | Solver | None = None,
            dt: float | None = None, rtol: float | None = None, atol: float | None = None,
            grid: TimeGrid | None = None, compiled: bool = True, progress: bool = False) -> "PreparedRun":
    """Build (compile or load) the model's loop once for one solver and time grid.

    Parameters
    ----------
    model : ShipModel
        The built model.
    t_end, solver, dt, rtol, atol, compiled, progress
        As for `simulate` (t_end and dt in s).
    grid : TimeGrid, optional
        A time grid replacing the scenario's (t_end and output step, s).

    Returns
    -------
    PreparedRun
        Its ``run(parameters=..., p=..., initial=...)`` runs the loop as many times as a study needs.
    """
    if not isinstance(model, ShipModel):
        raise SolverError(f"simulate: expected a ShipModel; got {type(model).__name__}")
    sim = model.simulation
    if solver is not None and not isinstance(solver, (str, Solver)):
        raise SolverError(f"solver: expected a name ({', '.join(SOLVER_NAMES)}) or a solver object; got {solver!r}")
    solver = solver_for(solver, model, solver_option(dt, "dt", "time"), solver_option(rtol, "rtol"),
                        solver_option(atol, "atol"))
    if model.has_discrete and not solver.handles_discrete:
        raise SolverError(f"this scenario has switching logic (e.g. a zig-zag rudder): solver {solver.name} "
                          "cannot run it; use rk4")
    if grid is None:
        grid = solver.grid(sim, sim.t_end if t_end is None else solver_option(t_end, "t_end", "time"))
    check_memory(model, grid)
    tic = time.perf_counter()
    announce = (lambda line: print(f"{model.name}: {line}", file=sys.stderr, flush=True)) if progress else None
    loop = solver.prepare(model, grid, compiled, announce)
    return PreparedRun(model, solver, grid, loop, time.perf_counter() - tic, progress)


@dataclass(frozen=True)
class PreparedRun:
    """A model's compiled loop for one solver and time grid, made by `prepare`.

    Attributes
    ----------
    model : ShipModel
        The model it runs.
    prepare_time : float
        Time taken to build or load the loop, s.
    """

    model: ShipModel
    solver: Solver
    grid: TimeGrid
    loop: Callable
    prepare_time: float  #: building, compiling or loading the loop, s
    progress: bool = False

    def parameters(self, parameters: Mapping[str, float] | None = None, p: np.ndarray | None = None) -> np.ndarray:
        """The parameter vector of a run: by name over the defaults, or whole; the quaternion gain the solver
        needs where the scenario gives none (the one place it is set)."""
        model = self.model
        if p is not None and parameters is not None:
            raise SolverError("give parameters by name or the vector p, not both")
        p = model.parameter_values(parameters) if p is None else _parameter_vector(model, p)
        if model.simulation.quaternion_gain is None:
            p[model.parameters.index(QUATERNION_GAIN)] = quaternion_gain(None, self.solver.fixed_step)
        return p

    def tangents(self, wrt: Sequence[str], names: Sequence[str], *, parameters: Mapping[str, float] | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """States and outputs `names` at every output time, and their exact derivatives with respect to the
        parameters `wrt`: forward AD through the whole run of this loop (fixed-step RK4, interpreted: `prepare(...,
        solver="rk4", compiled=False)`), from the scenario's initial state. Returns (values [names x T],
        derivatives [names x T x wrt]); the continuous angles as in results (their 2 pi are constants)."""
        model, grid = self.model, self.grid
        trajectory = getattr(self.loop, "trajectory", None)
        if trajectory is None:
            raise SolverError(f"derivatives through the run need the fixed-step RK4; this loop is {self.solver.name}")
        p0 = self.parameters(parameters)
        index = [model.parameters.index(n) for n in wrt]
        s0 = model.initial_state(p0, None, grid.t0)
        model.check_forcing(grid.t0, s0, p0)
        check_finite_start(model, grid.t0, s0, p0)
        theta = ca.MX.sym("theta", len(index))
        p = ca.MX(ca.DM(p0))
        for j, k in enumerate(index):
            p[k] = theta[j]
        rows = [variable_index(model, n) for n in names]  # before the run's graph: a misspelt name at once
        S, Y = trajectory(s0, p)
        Z = ca.vertcat(*[S[k, :] if is_state else Y[k, :] for is_state, k in rows])
        m, T = Z.shape
        flat = ca.vec(Z.T)  # time fastest within each row
        values, derivatives = ca.Function("tangents", [theta], [flat, ca.jtimes(flat, theta, ca.DM.eye(len(index)))])(
            p0[index])
        Z, dZ = np.array(values).reshape(m, T), np.array(derivatives).reshape(m, T, len(index))
        for row, (is_state, k) in enumerate(rows):
            if not is_state and model.channels[k].continuous:  # as `continuous_angles` gives them in results
                Z[row] = np.unwrap(Z[row])
        return Z, dZ

    def run(self, *, parameters: Mapping[str, float] | None = None, p: np.ndarray | None = None,
            initial: Mapping[str, Any] | InitialSpec | None = None, s0: np.ndarray | None = None) -> SimulationResult:
        """One run: parameters by name or the vector p; `initial` like the YAML `initial:` section, or `s0` the
        whole initial state (a study that sets it itself)."""
        model, grid = self.model, self.grid
        p = self.parameters(parameters, p)
        if initial is not None and s0 is not None:
            raise SolverError("give the initial state as `initial` or as the vector s0, not both")
        if s0 is None:
            if initial is not None and not isinstance(initial, InitialSpec):
                if not isinstance(initial, Mapping):
                    raise SolverError(f"initial: expected a mapping like the YAML initial: section ({{'u': '15 kn'}}); "
                                      f"got {initial!r}")
                initial = parse_initial(dict(initial), model.layout.forced if model.layout else ())
            s0 = model.initial_state(p, initial, grid.t0)
        else:
            s0 = np.array(s0, dtype=float)
        model.check_forcing(grid.t0, s0, p)
        check_finite_start(model, grid.t0, s0, p)
        bar = DelayedBar(grid.n, model.name, enabled=self.progress)
        tic = time.perf_counter()
        y0 = model.outputs(grid.t0, s0, p).full().ravel()
        out = self.loop(s0, p, bar.update)
        wall = time.perf_counter() - tic
        bar.close()
        states = np.vstack([s0[None, :], out.states])
        outputs = np.vstack([y0[None, :], out.outputs])
        warn_on_envelopes(model, grid.times, outputs)
        solver = self.solver
        return SimulationResult(model, p, grid.times, states, outputs, solver.name, getattr(solver, "dt", None) or
                                grid.output_step, out.steps, wall, self.prepare_time, out.code, solver.options(),
                                out.integration_time)
