"""Exact sensitivities of manoeuvre indices and of outputs at times to the model's parameters.

The run is the scenario's fixed-step RK4 (its `dt`, outputs at its output step) as one CasADi expression of
the chosen parameters theta; forward-mode automatic differentiation through the whole loop gives the
derivative of every state and output at every output time. An index defined by an event — the time the
heading has changed by 90 deg, the position there — is found on the output grid by linear interpolation, as
`manoeuvre_indices` finds it; its derivative includes the implicit-function correction for the event time,

    t* = t_i + w (t_{i+1} - t_i),   w = (L - f_i) / (f_{i+1} - f_i),
    dg(t*)/dtheta = dg_i/dtheta + dw/dtheta (g_{i+1} - g_i) + w (dg_{i+1} - dg_i)/dtheta,

so it is the exact derivative of the index that is reported (central differences of it agree to their own
truncation error). Normalised sensitivities are d ln(index) / d ln(parameter).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from ..core.model import ShipModel
from ..errors import AnalysisError, ScenarioError
from ..scenario.spec import Scenario
from ..solvers.base import TimeGrid
from .batch import refuse_initial_state_parameters, zigzag_command, zigzag_sensitivities
from .indices import TRACK, TURNING_INDICES, ZIGZAG_INDICES, Dual, turning_values


@dataclass(frozen=True)
class Sensitivities:
    """Quantities of a run and their derivatives with respect to parameters.

    Attributes
    ----------
    of : tuple of str
        The quantities: manoeuvre indices (``tactical_diameter``) or outputs at times (``psi@600``).
    wrt : tuple of str
        The parameters, by their model names.
    values : numpy.ndarray
        The quantities (indices in the units of `manoeuvre_indices`: Lpp, s, -; outputs in SI).
    derivatives : numpy.ndarray
        ``derivatives[i, j]`` = d of[i] / d wrt[j] (SI per SI).
    parameter_values : numpy.ndarray
        The parameter values the derivatives are taken at (SI), in the order of `wrt`.
    method : str
        Which integrator the values and their derivatives come from, in words.
    solver : str
        That integrator by name, as result files record it: ``rk4``, or ``dopri5 (batch)`` for a zig-zag's.
    notes : tuple of str
        What a reader must know beside them (a zig-zag's values from `shipsym run` + `manoeuvre`, which
        reverses the rudder after the RK4 step that crosses the heading, not at the located event).
    """

    of: tuple[str, ...]
    wrt: tuple[str, ...]
    values: np.ndarray
    derivatives: np.ndarray
    parameter_values: np.ndarray
    method: str = ""
    notes: tuple[str, ...] = ()
    solver: str = "rk4"
    quantity_units: tuple[str, ...] = ()  #: of each quantity (indices: Lpp, s, deg or 1; outputs: SI)
    parameter_units: tuple[str, ...] = ()  #: of each parameter (SI)

    @property
    def normalised(self) -> np.ndarray:
        """d ln(of) / d ln(wrt): the relative change of each quantity per relative change of each parameter."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.derivatives * self.parameter_values[None, :] / self.values[:, None]

    def ranking(self, quantity: str) -> list[tuple[str, float]]:
        """The parameters by the size of their normalised sensitivity for one quantity, largest first."""
        row = self.normalised[self.of.index(quantity)]
        order = np.argsort(-np.abs(np.nan_to_num(row)))
        return [(self.wrt[j], float(row[j])) for j in order]

    def to_dataset(self, attrs: Mapping[str, object] | None = None) -> "xr.Dataset":  # noqa: F821
        """The values, derivatives and normalised sensitivities as an xarray Dataset (dims quantity, parameter),
        with the quantities' and the parameters' units as coordinates `quantity_unit`, `parameter_unit` (the
        derivative of a row is in quantity_unit per parameter_unit)."""
        import xarray as xr

        unit = dict(zip(self.of, self.quantity_units)) | dict(zip(self.wrt, self.parameter_units))
        return xr.Dataset(
            {"value": ("quantity", self.values, {"long_name": "the quantity (indices: Lpp, s or -; outputs: SI)"}),
             "derivative": (("quantity", "parameter"), self.derivatives,
                            {"long_name": "d quantity / d parameter (quantity_unit per parameter_unit)"}),
             "normalised": (("quantity", "parameter"), self.normalised,
                            {"long_name": "d ln(quantity) / d ln(parameter)", "units": "1"}),
             "parameter_value": ("parameter", self.parameter_values, {"long_name": "the parameter's value (SI)"})},
            coords={"quantity": list(self.of), "parameter": list(self.wrt),
                    "quantity_unit": ("quantity", [unit.get(q, "") for q in self.of]),
                    "parameter_unit": ("parameter", [unit.get(w, "") for w in self.wrt])},
            attrs=dict(attrs or {}))

    def table(self) -> str:
        """A text table: the quantities' values, then one row per parameter with its normalised sensitivity
        d ln(quantity) / d ln(parameter) for each quantity."""
        width = max(12, *(len(q) + 2 for q in self.of))
        first = max(24, *(len(w) + 2 for w in self.wrt))
        lines = [f"{'':<{first}}{'':>14}" + "".join(f"{q:>{width}}" for q in self.of),
                 f"{'value':<{first}}{'':>14}" + "".join(f"{v:>{width}.5g}" for v in self.values),
                 f"{'parameter':<{first}}{'at (SI)':>14}  d ln(quantity) / d ln(parameter)"]
        for j, name in enumerate(self.wrt):
            lines.append(f"{name:<{first}}{self.parameter_values[j]:>14.5g}" +
                         "".join(f"{v:>{width}.4f}" for v in self.normalised[:, j]))
        return "\n".join(lines)


def expand_parameters(model: ShipModel, patterns: Sequence[str]) -> list[str]:
    """Parameter names, a pattern (``mmg_hull.Y_*``) standing for every parameter it matches, in model order."""
    from fnmatch import fnmatchcase

    names: list[str] = []
    for pattern in patterns:
        if pattern not in model.parameters.names and any(c in pattern for c in "*?["):
            found = [n for n in model.parameters.names if fnmatchcase(n, pattern) and n not in names]
            if not found:
                raise ScenarioError("--wrt", f"no parameter of the model matches {pattern!r}")
            names += found
        else:
            model.parameters.index(pattern)  # a clear error for a name the model does not have
            if pattern not in names:
                names.append(pattern)
    return names


def _quantities(of: Sequence[str], model: ShipModel, grid: TimeGrid) -> tuple[list[str], list[tuple[str, int]]]:
    """Split `of` into turning indices and (variable, output index) pairs of outputs at times."""
    indices, at = [], []
    times = grid.times
    names = set(model.state_names) | {c.name for c in model.channels}
    for q in of:
        if "@" in q:
            var, _, when = q.partition("@")
            if var not in names:
                raise ScenarioError("--of", f"{var!r} is not a state or output of the model")
            try:
                t = float(when.rstrip("s").strip())
            except ValueError:
                raise ScenarioError("--of", f"{q!r}: expected VARIABLE@TIME (seconds), e.g. psi@600") from None
            k = int(np.argmin(np.abs(times - t))) if np.isfinite(t) else 0
            if not np.isfinite(t) or abs(times[k] - t) > 1e-9 * max(1.0, abs(t)):
                raise ScenarioError("--of", f"{q!r}: {t:g} s is not an output time (every {grid.output_step:g} s "
                                    f"from {grid.t0:g} s to {times[-1]:g} s)")
            at.append((var, k))
        elif q in TURNING_INDICES:
            indices.append(q)
        else:
            raise ScenarioError("--of", f"unknown quantity {q!r}: a turning index ({', '.join(TURNING_INDICES)}) or "
                                "VARIABLE@TIME")
    return indices, at


def _refuse_undifferentiable(model: ShipModel, wrt: Sequence[str], index: list[int], p0: np.ndarray) -> None:
    if model.has_discrete:
        raise AnalysisError("the model has switching logic (a zig-zag's rudder reversals are decided between steps, "
                            "not located as events): its outputs at times are not differentiable by this method; "
                            "a zig-zag's overshoots are (--of first_overshoot,second_overshoot)")
    P = model.parameters.symbols
    times = model.breakpoints(P)
    for name, k in zip(wrt, index):
        # a step's time itself (not the end of a ramp, which moves continuously): the run jumps as it crosses a
        # step's stage times
        if any(ca.is_equal(times[i], P[k]) for i in range(times.numel())):
            raise AnalysisError(f"{name} is the time of a step in the model (a step command's time): the run is "
                                "not differentiable with respect to it")
    refuse_initial_state_parameters(model, wrt, p0, "which is computed, not differentiated: differentiate with "
                                    "respect to a parameter of the forces")
    refuse_rudder_limit_kinks(model, wrt, p0)


def refuse_rudder_limit_kinks(model: ShipModel, wrt: Sequence[str], p0: np.ndarray) -> None:
    """Refuse a derivative taken where a rudder's command sits on its limit (command = +-max_angle): the angle is
    clipped there, the run has two one-sided derivatives (d tactical diameter / d command angle at 35 deg: -2.926
    per rad below, 0 above) and AD gives their mean (-1.448), a number neither side has."""
    from ..forces.rudder import Rudder

    for force in model.forces:
        if not isinstance(force, Rudder):
            continue
        names = [force.parameter(k) for k in ("command_angle", "command_before", "max_angle")]
        present = {n: p0[model.parameters.index(n)] for n in names if n in model.parameters}
        limit = present.get(names[2])
        if limit is None:
            continue
        for name in names[:2]:
            value = present.get(name)
            if value is not None and {name, names[2]} & set(wrt) and \
                    abs(abs(value) - limit) <= 1e-12 * max(limit, 1e-300):
                raise AnalysisError(f"{name} = {np.degrees(value):g} deg is at the rudder's limit {names[2]} = "
                                    f"{np.degrees(limit):g} deg: the angle is clipped there and the run has two "
                                    "one-sided derivatives (AD would give their mean); differentiate at a command "
                                    "inside the limit, or with respect to other parameters")


def sensitivities(scenario: Scenario | ShipModel, of: Sequence[str], wrt: Sequence[str],
                  parameters: Mapping[str, float] | None = None) -> Sensitivities:
    """Exact derivatives of manoeuvre indices and outputs at times with respect to model parameters.

    Parameters
    ----------
    scenario : Scenario or ShipModel
        The run: the scenario's RK4 with its ``dt`` and output step (a model built from it keeps them).
    of : sequence of str
        Turning-circle indices (``advance``, ``transfer``, ``tactical_diameter``, ``time_to_90``,
        ``time_to_180``, ``speed_ratio``) and outputs at output times (``psi@600``, ``propeller_thrust@300``);
        for a zig-zag, ``first_overshoot`` and ``second_overshoot`` (deg): then by forward AD through the batch
        integrator's DOPRI5, whose reversals are located as events.
    wrt : sequence of str
        Parameters by their model names (``mmg_hull.Y_v``, ``rudder.area``); a pattern (``mmg_hull.[YN]_*``)
        stands for every parameter it matches.
    parameters : mapping, optional
        Parameter values (SI) to take the derivatives at, instead of the scenario's.

    Returns
    -------
    Sensitivities
        Values, derivatives (SI per SI), normalised sensitivities and the ranking of the parameters.

    Raises
    ------
    AnalysisError
        A model with switching logic (zig-zag), a parameter that sets a kink's time or the initial state, or a
        run that is not a complete turn when turning indices are asked.
    """
    if isinstance(scenario, ShipModel):
        scenario = scenario.scenario
    if isinstance(of, str) or not len(of):
        raise ScenarioError("of", f"expected a list of at least one quantity (e.g. ['tactical_diameter', "
                                  f"'psi@600']); got {of!r}")
    if all(q in ZIGZAG_INDICES for q in of) and zigzag_command(scenario) is not None:
        return _zigzag(scenario, of, wrt, parameters)
    sim = scenario.simulation
    model = ShipModel(scenario.replace(simulation=replace(sim, solver="rk4")))
    wrt = expand_parameters(model, wrt)
    if not wrt:
        raise ScenarioError("--wrt", "name at least one parameter")
    index = [model.parameters.index(n) for n in wrt]
    p0 = model.parameter_values(parameters)
    _refuse_undifferentiable(model, wrt, index, p0)
    grid = TimeGrid.between(sim.t_start, sim.t_end, sim.output_step)
    turning, at = _quantities(of, model, grid)
    lpp = scenario.vessel.particular("lpp", "vessel")
    t, Z, dZ, rows = _trajectory(model, grid, sim.dt, parameters, wrt, turning, at)
    values, grads = [], []
    if turning:
        track = (Dual(Z[rows[name]], dZ[rows[name]]) for name in TRACK)
        found = turning_values(t, *track, Z[rows["command"]], lpp)
    for q in of:
        if "@" in q:
            var, k = at.pop(0)
            values.append(Z[rows[var]][k])
            grads.append(dZ[rows[var]][k])
        else:
            values.append(float(found[q].value))
            grads.append(np.asarray(found[q].grad))
    method = (f"forward AD through the scenario's RK4 run (dt = {sim.dt:g} s, outputs every {sim.output_step:g} s)")
    return Sensitivities(tuple(of), tuple(wrt), np.array(values), np.array(grads), p0[index], method,
                         quantity_units=quantity_units(model, of), parameter_units=_units_of(model, wrt))


def quantity_units(model: ShipModel, of: Sequence[str]) -> tuple[str, ...]:
    """The unit of each quantity: a manoeuvre index's (Lpp, s, deg, 1), a variable's SI unit at a time."""
    from .indices import INDEX_UNITS

    unit_of = dict(zip(model.state_names, model.state_units)) | {c.name: c.unit for c in model.channels}
    return tuple(unit_of.get(q.partition("@")[0], "") if "@" in q else INDEX_UNITS.get(q, "") for q in of)


def _units_of(model: ShipModel, wrt: Sequence[str]) -> tuple[str, ...]:
    return tuple(model.parameters.units[model.parameters.index(n)] or "1" for n in wrt)


def _zigzag(scenario: Scenario, of: Sequence[str], wrt: Sequence[str],
            parameters: Mapping[str, float] | None) -> Sensitivities:
    """A zig-zag's overshoots and their derivatives: forward AD through the batch's DOPRI5, whose reversals are
    located as events (`batch.zigzag_sensitivities`); the rudder's command angle is the zig-zag's, not a
    parameter here."""
    model = ShipModel(scenario)
    wrt = expand_parameters(model, wrt)
    command = model.control("rudder", "command_angle")
    if command is not None and command.name in wrt:
        raise AnalysisError(f"{command.name}: a zig-zag's rudder angle is its command's (`angle:`), not a parameter "
                            "of the run")
    index = [model.parameters.index(n) for n in wrt]
    p0 = model.parameter_values(parameters)
    refuse_initial_state_parameters(model, wrt, p0, "which is computed, not differentiated")
    values, grads = zigzag_sensitivities(scenario, wrt, p0[index])
    rows = [ZIGZAG_INDICES.index(q) for q in of]
    sim = scenario.simulation
    method = (f"forward AD through the batch integrator's DOPRI5 (rtol {sim.rtol:g}, atol {sim.atol:g}), the "
              "rudder reversals located as events")
    return Sensitivities(tuple(of), tuple(wrt), values[rows], grads[rows], p0[index], method,
                         _zigzag_run_notes(model, of, values[rows], parameters), "dopri5 (batch)",
                         quantity_units(model, of), _units_of(model, wrt))


def _zigzag_run_notes(model: ShipModel, of: Sequence[str], values: np.ndarray,
                      parameters: Mapping[str, float] | None) -> tuple[str, ...]:
    """The same indices from the scenario's own run (`shipsym run` + `shipsym manoeuvre`: its RK4 reverses the
    rudder after the step that crosses the switching heading, where the batch locates the crossing), and the
    difference, so that a reader is not left with two numbers for one index."""
    from ..solvers.simulate import simulate
    from .manoeuvres import indices

    run = model.scenario.simulation
    if run.solver not in ("rk4", None):
        return ()
    found = indices(simulate(model, parameters=parameters, progress=False)).values
    notes = []
    for q, v in zip(of, values):
        if q in found and q != "length_time":
            notes.append(f"{q}: {v:.4f} from the batch's located reversals; `shipsym run` + `shipsym manoeuvre` "
                         f"(RK4, dt = {run.dt:g} s, the rudder reversed after the step that crosses the heading) "
                         f"give {found[q]:.4f} ({found[q] - v:+.4f})")
    return tuple(notes)


def _trajectory(model: ShipModel, grid: TimeGrid, dt: float, parameters: Mapping[str, float] | None,
                wrt: Sequence[str], turning: list[str], at: list[tuple[str, int]]):
    """The rows asked for at every output time and their forward sensitivities, through the prepared RK4 run:
    (t, Z [m x T], dZ [m x T x n], the row of each name)."""
    from ..solvers.rk4 import RK4
    from ..solvers.simulate import prepare

    names: list[str] = []
    if turning:
        names += list(TRACK)
    names += [v for v, _ in at if v not in names]
    if turning:
        rudder = model.find_force("rudder")
        if rudder is None:
            raise AnalysisError("turning indices need a rudder (its commanded angle marks the execute)")
        names.append(rudder.output("delta_command"))
    run = prepare(model, solver=RK4(dt=dt), grid=grid, compiled=False)
    Z, dZ = run.tangents(wrt, names, parameters=parameters)
    rows = {name: k for k, name in enumerate(names)}
    if turning:
        rows["command"] = rows[names[-1]]
    return grid.times, Z, dZ, rows
