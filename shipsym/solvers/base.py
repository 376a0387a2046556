"""What every solver shares: the result of a run, the checks on its chunks, and the interface.

A solver object (`RK4`, `Dopri5`, `Cvodes`) owns its compiled loops (cached per model, never on the
model), its checks and the assembly of its result; `shipsym.solvers.simulate` dispatches to it.
"""
from __future__ import annotations

import time
import warnings
import weakref
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, ClassVar

import casadi as ca
import numpy as np

from ..core.forcing import SINGULAR_RATIO, hadamard_ratio
from ..core.model import ShipModel
from ..errors import DivergenceError, ForcingError, ShipsymError, SolverError, VariableError
from ..scenario.spec import nearest_grid_ends
from .compiled import LoopBuild

if TYPE_CHECKING:
    import xarray as xr

#: right-hand sides larger than this (instructions) are called, not inlined, by the integrator steps:
#: four (RK4) or seven (DOPRI5) inlined copies of a large one overflow the instruction cache
INLINE_LIMIT = 3000
#: output steps per call of a compiled loop (Python checks and reports progress between calls)
MAX_CHUNK = 500
#: a loop also comes in parts of 1/CHUNK_PARTS of its chunk: the interpreter runs parts (a build that lands is
#: taken within a part: an eighth of a wave case's chunk is 0.7 s interpreted), and so does a run's tail
CHUNK_PARTS = 8
#: the largest results a run may keep in memory (states and outputs, 8 bytes each); SHIPSYM_MEMORY_BUDGET in GB
DEFAULT_MEMORY_BUDGET = 4e9  # bytes


def memory_budget() -> float:
    """The memory a command may use for its results and loops, bytes (SHIPSYM_MEMORY_BUDGET, GB)."""
    import os

    try:
        return float(os.environ.get("SHIPSYM_MEMORY_BUDGET", DEFAULT_MEMORY_BUDGET / 1e9)) * 1e9
    except ValueError:
        raise SolverError(f"SHIPSYM_MEMORY_BUDGET: expected a number of GB; got "
                          f"{os.environ['SHIPSYM_MEMORY_BUDGET']!r}") from None


def step_symbols(model: ShipModel):
    """SX (inline the right-hand side: small models) or MX (call it: large ones) for building steps."""
    return ca.SX if model.rhs_core.n_instructions() <= INLINE_LIMIT else ca.MX


class LoopCache:
    """Compiled loops of one solver kind, per model (dropped with the model) and loop shape."""

    def __init__(self) -> None:
        self._by_model: weakref.WeakKeyDictionary[ShipModel, dict] = weakref.WeakKeyDictionary()

    def count(self, model: ShipModel) -> int:
        return len(self._by_model.get(model, {}))

    def get(self, model: ShipModel, key: tuple, build: Callable[[], Any]) -> Any:
        entries = self._by_model.setdefault(model, {})
        if key not in entries:
            entries[key] = build()
        return entries[key]

    def compiled(self, model: ShipModel, key: tuple, function: Callable[[], ca.Function | list[ca.Function]],
                 compiled: bool,
                 announce: Callable[[str], None] | None,
                 interpreted: Callable[[], float] | None = None) -> LoopBuild:
        """The loop `function()` makes, as a LoopBuild kept per model and key; a warm start whose model has a
        structure digest loads its library without building or generating the loop (`loop_build`)."""
        ref = None if model.digest is None else (model.digest, *key)
        return self.get(model, (*key, compiled), lambda: loop_build(function, compiled, announce, ref, interpreted))


def loop_build(function: Callable[[], ca.Function | list[ca.Function]], compiled: bool,
               announce: Callable[[str], None] | None,
               ref: tuple | None = None, interpreted: Callable[[], float] | None = None) -> LoopBuild:
    """The function as generated C (from the cache, or built: see `LoopBuild`), or for CasADi's interpreter.
    `ref`: what determines the function's source (the model's structure digest and the loop's shape): a library
    recorded under it is loaded at once, without building the function or generating its C. `interpreted`:
    the run's estimated time in the interpreter (a cold cache runs it there if a build would take longer)."""
    if compiled and ref is not None:
        known = LoopBuild.recorded(ref)
        if known is not None:
            return known
    made = function()
    functions = list(made) if isinstance(made, (list, tuple)) else [made]
    return LoopBuild(functions, functions[0].name(), compiled, announce, ref=ref, interpreted=interpreted)


#: how long the interpreter's speed is measured for before a cold run chooses between it and a build
INTERPRETER_SAMPLE_SECONDS = 0.01  # s
#: right-hand sides evaluated together in that measurement (one call of a map: Python's overhead left out)
INTERPRETER_SAMPLE_WIDTH = 8


def interpreted_seconds(model: ShipModel, evaluations: int) -> float:
    """About how long `evaluations` right-hand sides take in CasADi's interpreter [s], from the model's
    right-hand side timed at its initial state for INTERPRETER_SAMPLE_SECONDS."""
    p = model.parameter_values()
    s = np.tile(model.initial_state(p)[:, None], (1, INTERPRETER_SAMPLE_WIDTH))
    d = model.derived(p)
    rhs = model.rhs_core.map(INTERPRETER_SAMPLE_WIDTH)
    rhs(model.simulation.t_start, s, p, d)
    start, calls = time.perf_counter(), 0
    while time.perf_counter() - start < INTERPRETER_SAMPLE_SECONDS:
        rhs(model.simulation.t_start, s, p, d)
        calls += 1
    return (time.perf_counter() - start) / (calls * INTERPRETER_SAMPLE_WIDTH) * evaluations


#: the most output steps a time grid may have (its results would not fit any memory long before)
MAX_OUTPUTS = 1e12


@dataclass(frozen=True)
class TimeGrid:
    """Output times t0 + k h, k = 0 … n (h = the output step, a whole number of steps dt for RK4)."""

    t0: float
    output_step: float
    n: int  #: output steps after t0

    @classmethod
    def between(cls, t0: float, t_end: float, output_step: float) -> "TimeGrid":
        """The grid from t0 to exactly t_end; an end that is not on the output grid is refused (never moved)."""
        if not np.isfinite(t_end):
            raise SolverError(f"t_end must be finite; got {t_end!r}")
        span = t_end - t0
        count = span / output_step
        if not np.isfinite(count) or abs(count) > MAX_OUTPUTS:
            raise SolverError(f"t_end = {t_end:g} s is {count:.3g} output steps of {output_step:g} s: more than "
                              f"{MAX_OUTPUTS:.0e}; give a shorter t_end or a larger output step")
        n = int(round(count))
        if n < 1:
            raise SolverError(f"t_end - t_start = {span:g} s is shorter than one output step ({output_step:g} s)")
        ends = nearest_grid_ends(t0, t_end, output_step)
        if ends is not None:
            lo, hi = ends
            raise SolverError(f"t_end = {t_end:g} s is not on the output grid (t_start {t0:g} s, output step "
                              f"{output_step:g} s): give t_end = {lo:g} s or {hi:g} s")
        return cls(t0, output_step, n)

    @property
    def times(self) -> np.ndarray:
        return self.t0 + self.output_step * np.arange(self.n + 1)


@dataclass(frozen=True)
class SimulationResult:
    """A run: output times, states and output channels, with the model and parameter values that made it.

    Attributes
    ----------
    model : ShipModel
        The model that ran.
    p : numpy.ndarray
        Parameter values (SI), in the order of ``model.parameters``.
    t : numpy.ndarray
        Output times, s.
    states, outputs : numpy.ndarray
        One row per output time; SI units of ``model.state_units`` and of the channels.
    solver : str
        The solver's name; ``steps`` its steps, ``wall_time`` the integration time (s), ``code`` what ran.

    Notes
    -----
    ``result["psi"]`` gives any state or output channel by name (an array over time, SI); ``result.at("u",
    600.0)`` a value at an output time; ``to_dataset()`` the xarray Dataset that ``shipsym run`` writes.
    """

    model: ShipModel
    p: np.ndarray  #: parameter values (SI), in the order of model.parameters
    t: np.ndarray  #: output times
    states: np.ndarray  #: n_out x n_states
    outputs: np.ndarray  #: n_out x n_outputs
    solver: str
    dt: float  #: RK4 step (the output step for the adaptive solvers)
    steps: int  #: RK4 or DOPRI5 steps taken (0 for CVODES, whose steps are internal)
    wall_time: float  #: integration and output evaluation, s (compilation and loading excluded)
    prepare_time: float = 0.0  #: building, compiling or loading the solver's loop, s
    code: str = (
        "interpreted"  #: what ran: "C -O2 (cached)", "C -O0 (optimised build in the background)", "interpreted", …
    )
    options: dict[str, Any] = field(default_factory=dict)  #: the solver's settings (rtol, atol, …)
    #: the states alone, s (DOPRI5, CVODES: outputs are evaluated after; RK4 evaluates them in its loop)
    integration_time: float | None = None

    def __post_init__(self) -> None:
        # the continuous angles (heading, heel) without their 2 pi jumps: one place for every solver
        object.__setattr__(self, "outputs", continuous_angles(self.model, self.outputs))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.model.state_names) + tuple(ch.name for ch in self.model.channels)

    def __getitem__(self, name: str) -> np.ndarray:
        is_state, k = variable_index(self.model, name)
        return self.states[:, k] if is_state else self.outputs[:, k]

    def at(self, name: str, time: float) -> float:
        """The value of a variable at an output time (the nearest output, which must be within 1e-9 s)."""
        if (
            isinstance(time, bool)
            or not isinstance(time, (int, float, np.integer, np.floating))
            or not np.isfinite(float(time))  # float(): an integer beyond int64 is still a (finite) time
        ):
            raise SolverError(f"at(): expected a finite time in s; got {time!r}")
        time = float(time)
        k = int(np.argmin(np.abs(self.t - time)))
        if abs(self.t[k] - time) > 1e-9 * max(1.0, abs(time)):
            raise VariableError(f"t = {time:g} s is not an output time (outputs every {self.t[1] - self.t[0]:g} s)")
        return float(self[name][k])

    def to_dataset(self) -> "xr.Dataset":
        from ..io.results import simulation_dataset

        return simulation_dataset(self)


def variable_index(model: ShipModel, name: str) -> tuple[bool, int]:
    """Whether the variable `name` is a state of the model (else an output channel), and its index there; an
    unknown name is a VariableError naming the nearest ones."""
    if not isinstance(name, str):
        raise VariableError(f"variables are named by text (res['psi']); got {name!r}")
    if name in model.state_names:
        return True, model.state_names.index(name)
    try:
        return False, model.channel_index(name)
    except KeyError:
        import difflib

        names = (*model.state_names, *(ch.name for ch in model.channels))
        near = difflib.get_close_matches(name, names, n=3)
        raise VariableError(f"no state or output named {name!r}" + (f"; did you mean {', '.join(near)}?" if near
                                                                     else "")) from None


def continuous_angles(model: ShipModel, outputs: np.ndarray) -> np.ndarray:
    """The outputs (a row per output time) with each continuous angle channel (`Channel.continuous`: the heading, the
    heel) unwrapped in time from its first value: a turning ship's heading goes on past 180 deg instead of
    jumping by 2 pi. Its wrapped value stays in the channel NAME_wrapped. Exact as long as the angle changes by
    less than pi between two outputs (a ship would have to turn 18 deg/s at a 10 s output step)."""
    rows = [k for k, ch in enumerate(model.channels) if ch.continuous]
    if not rows or outputs.size == 0:
        return outputs
    out = np.array(outputs, dtype=float, copy=True)
    out[:, rows] = np.unwrap(out[:, rows], axis=0)
    return out


def first_non_finite(model: ShipModel, t: float, s: np.ndarray, p: np.ndarray) -> str | None:
    """What makes the right-hand side non-finite at (t, s, p), named (a force model's component or output, else
    a state's rate), or None if it is finite."""
    s_dot = model.rhs(t, s, p).full().ravel()
    if np.all(np.isfinite(s_dot)):
        return None
    if not np.all(np.isfinite(s)):
        bad = [n for n, v in zip(model.state_names, s) if not np.isfinite(v)]
        return f"the state {', '.join(bad[:3])} is not finite"
    y = model.outputs(t, s, p).full().ravel()
    for ch, value in zip(model.channels, y):
        if not np.isfinite(value):
            return f"{ch.name} ({ch.long_name}) is {value}"
    bad = [n for n, v in zip(model.state_names, s_dot) if not np.isfinite(v)]
    return f"the rate of {', '.join(bad[:3])} is not finite"


def check_finite_start(model: ShipModel, t: float, s: np.ndarray, p: np.ndarray) -> None:
    """Refuse, before the run, a right-hand side that is not finite at the initial state."""
    cause = first_non_finite(model, t, s, p)
    if cause is not None:
        raise DivergenceError(f"the right-hand side is not finite at the initial state (t = {t:g} s): {cause}")


#: a forcing whose Eq. 31 matrix was this close to singular just before the state diverged made it diverge
NEARLY_SINGULAR_RATIO = 1e-2


def check_chunk(model: ShipModel, t: np.ndarray, S: np.ndarray, W: np.ndarray | None) -> None:
    """Refuse a chunk of states (n_states x K) that diverged or made the forcing singular, naming the time.

    A non-finite state is a divergence, diagnosed first at its own time — unless the forcing matrix was
    (nearly) singular on the way there, which is then the cause named.
    """
    bad = ~np.all(np.isfinite(S), axis=0)
    k_bad = int(np.argmax(bad)) if np.any(bad) else len(t)
    if W is not None:
        Wk = W.reshape(6, -1, 6).transpose(1, 0, 2)  # K x 6 x 6
        Wk = np.where(np.isfinite(Wk), Wk, 0.0)  # a non-finite entry (cos(theta) = 0) counts as singular
        ratio = hadamard_ratio(Wk)
        singular = ratio < SINGULAR_RATIO
        singular[k_bad:] = False  # after a divergence W says nothing
        if k_bad < len(t) and k_bad > 0 and ratio[k_bad - 1] < NEARLY_SINGULAR_RATIO:
            singular[k_bad - 1] = True
        if np.any(singular):
            k = int(np.argmax(singular))
            raise ForcingError(f"forcing became singular at t = {t[k]:g} s: " + model.diagnose_forcing(Wk[k]))
    if k_bad < len(t):
        first = int(np.argmax(~np.isfinite(S[:, k_bad])))
        raise DivergenceError(f"the simulation diverged at t = {t[k_bad]:g} s: {model.state_names[first]} is not "
                              "finite (the first state that is not); try a smaller dt or check the inputs")


def outputs_function(model: ShipModel, K: int) -> ca.Function:
    """(T, S, p) -> (Y[, W]) over K output points."""
    T, S, p = ca.MX.sym("T", 1, K), ca.MX.sym("S", model.n_states, K), ca.MX.sym("p", model.parameters.size)
    outs = [model.outputs.map(K)(T, S, p)]
    if model.W is not None:
        outs.append(model.W.map(K)(T, S, p))
    return ca.Function("outputs_map", [T, S, p], outs)


class BufferedCall:
    """A compiled function called through CasADi's FunctionBuffer: arguments and results are numpy arrays
    shared with the C code (converting DM results costs more than the integration itself)."""

    def __init__(self, fn: ca.Function) -> None:
        self.args = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        self.res = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        self._buf, self._eval = fn.buffer()
        for i, a in enumerate(self.args):
            self._buf.set_arg(i, memoryview(a))
        for i, r in enumerate(self.res):
            self._buf.set_res(i, memoryview(r))

    def __call__(self, *args) -> list[np.ndarray]:
        for dst, src in zip(self.args, args):
            dst[:] = src
        self._eval()
        return self.res


def checked_outputs(model: ShipModel, out_fn: BufferedCall, K: int, T: np.ndarray, S: np.ndarray,
                    p: np.ndarray) -> np.ndarray:
    """Outputs (n x n_outputs) at up to K states S (n_states x n) through the K-wide compiled map (a shorter
    last chunk is padded), after the forcing and divergence checks."""
    n = S.shape[1]
    if n < K:
        S, T = np.pad(S, ((0, 0), (0, K - n)), mode="edge"), np.pad(T, (0, K - n), mode="edge")
    res = out_fn(T, S.ravel(order="F"), p)  # CasADi's column-major layout
    W = res[1].reshape(6, 6 * K, order="F")[:, :6 * n] if len(res) > 1 else None
    check_chunk(model, T[:n], S[:, :n], W)
    return res[0].reshape(-1, K, order="F")[:, :n].T.copy()


def warn_on_envelopes(model: ShipModel, t: np.ndarray, Y: np.ndarray) -> None:
    """Warn when a force model's modelling envelope was left (outputs named *_envelope_violation > 0, e.g.
    an `always_wet_below` triangle out of the water), at the output times."""
    for k, ch in enumerate(model.channels):
        if ch.name.endswith("_envelope_violation") and np.nanmax(Y[:, k]) > 0:
            i = int(np.argmax(Y[:, k] > 0))
            warnings.warn(f"{ch.name.removesuffix('_envelope_violation')}: from t = {t[i]:g} s a vertex is on the "
                          f"wrong side of the surface by up to {np.nanmax(Y[:, k]):.3g} m for its always-wet / "
                          "always-dry zone: widen always_wet_below / always_dry_above", RuntimeWarning, stacklevel=4)


@dataclass(frozen=True)
class Run:
    """What a solver's integration returns: states and outputs at the grid's times, and its step count."""

    states: np.ndarray
    outputs: np.ndarray
    steps: int
    code: str = "interpreted"  #: what ran (see LoopBuild.code)
    integration_time: float | None = None  #: s, the states alone where the solver computes them apart


class Solver(ABC):
    """A time integrator of a ShipModel. Subclasses are listed in `solvers/registry.py`."""

    name: ClassVar[str]
    loops: ClassVar[LoopCache]  #: this solver kind's compiled loops, per model
    #: fixed-step solvers get the |q| stabilisation gain k_q = 1/s by default, adaptive ones 0
    fixed_step: ClassVar[bool] = False
    #: whether it can apply the discrete updates of switching logic (a zig-zag rudder) between steps
    handles_discrete: ClassVar[bool] = False

    @abstractmethod
    def with_defaults(self, sim) -> "Solver":
        """This solver with its unset options taken from a scenario's `simulation:` section."""

    @abstractmethod
    def grid(self, sim, t_end: float) -> TimeGrid:
        """The output grid of a run to t_end."""

    @abstractmethod
    def prepare(self, model: ShipModel, grid: TimeGrid, compiled: bool,
                announce: Callable[[str], None] | None = None) -> Callable[..., Run]:
        """Build (and compile or load) the loops for this model and grid; returns run(s0, p, progress).
        `announce` receives one line when a compilation takes a while."""

    def options(self) -> dict[str, Any]:
        return {}

    @classmethod
    def cached_loops(cls, model: ShipModel) -> int:
        """How many loops of this solver kind are built for the model (a sweep reuses them)."""
        return cls.loops.count(model)


def solver_option(value: Any, name: str, dimension: str | None = None) -> float | None:
    """A solver option given in Python: None (the scenario's), a number, or with a unit ('0.01 s') where it has
    a dimension; finite. The range is the caller's."""
    from ..scenario.units import parse_quantity

    if value is None:
        return None
    if isinstance(value, str) and dimension is not None:
        try:
            return parse_quantity(value, dimension, name)
        except ShipsymError as exc:
            raise SolverError(str(exc)) from None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise SolverError(f"{name}: expected a number{' or a value with a unit' if dimension else ''}; got {value!r}")
    value = float(value)
    if not np.isfinite(value):
        raise SolverError(f"{name}: expected a finite number; got {value!r}")
    return value


#: the tightest relative tolerance double precision can honour
SMALLEST_RTOL = 1e-14


@dataclass(frozen=True)
class AdaptiveSolver(Solver):
    """A solver with error control: relative and absolute tolerances (default: the scenario's), outputs
    every output step from its own dense output or restarts. Tolerances are finite and >= 0, not both 0."""

    rtol: float | None = None
    atol: float | None = None

    def __post_init__(self) -> None:
        for name in ("rtol", "atol"):
            value = solver_option(getattr(self, name), f"{type(self).__name__}({name}=)")
            if value is not None and value < 0:
                raise SolverError(f"{type(self).__name__}({name}=): expected a tolerance >= 0; got {value!r}")
            object.__setattr__(self, name, value)
        if self.rtol is not None and 0 < self.rtol < SMALLEST_RTOL:
            raise SolverError(f"{type(self).__name__}(rtol=): {self.rtol!r} is below what double precision can "
                              f"honour ({SMALLEST_RTOL:g})")
        if self.rtol == 0 and self.atol == 0:
            raise SolverError(f"{type(self).__name__}: rtol and atol are both 0: no step would ever be accepted")

    def with_defaults(self, sim) -> "AdaptiveSolver":
        return replace(self, rtol=sim.rtol if self.rtol is None else self.rtol,
                       atol=sim.atol if self.atol is None else self.atol)

    def grid(self, sim, t_end: float) -> TimeGrid:
        return TimeGrid.between(sim.t_start, t_end, sim.output_step)

    def options(self) -> dict[str, Any]:
        return {"rtol": self.rtol, "atol": self.atol}
