"""What an FMU of a ship model declares: its variables (parameters, inputs, states, derivatives, outputs), their
value references and their units as FMI unit definitions (exponents of the SI base units).

The value references follow the compiled wrapper (`c/shipsym_core.h`): the parameter vector p first (each
entry a parameter, an input — a model control or a prescribed motion — or hidden), then the states s, their
rates, the output channels, and the internal RK4 step.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..core.model import ShipModel
from ..io.results import LONG_NAMES
from ..names import DOF_NAMES, motion_owner, parameter_name
from ..scenario.motions import Input
from ..scenario.units import registry

#: what a parameter-vector entry is to the importer (the numbers of `c/shipsym_core.h`)
PARAMETER, INPUT, MOTION_INPUT, HIDDEN = 0, 1, 2, 3

#: the name of the internal RK4 step of a Co-Simulation FMU
STEP_NAME = "solver.step"

#: pint's base units by the attribute of an FMI BaseUnit
BASE_UNITS = {"kilogram": "kg", "meter": "m", "second": "s", "ampere": "A", "kelvin": "K", "mole": "mol",
              "candela": "cd", "radian": "rad"}


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable."""

    name: str
    value_reference: int
    causality: str  #: parameter, input, output or local
    variability: str  #: tunable, fixed or continuous
    initial: str | None  #: exact, calculated (None: the causality's only choice)
    start: float | None
    unit: str
    description: str
    derivative_of: str | None = None  #: the state this variable is the time derivative of


@dataclass(frozen=True)
class Layout:
    """The variables of one FMU and the per-entry kinds of the parameter vector (for the wrapper)."""

    variables: tuple[Variable, ...]
    p_kind: tuple[int, ...]  #: PARAMETER, INPUT, MOTION_INPUT or HIDDEN for each entry of p
    p_reference: tuple[int, ...]  #: for a motion input, the index in p of its reference time (else -1)
    p_start: np.ndarray
    s_start: np.ndarray
    #: for an ideal rudder's command input, (index in p of the command time, of the angle before, the output
    #: channel of the angle), which the FMU sets when the input changes (`rebase_parameters`); else (-1, -1, -1)
    p_rebase: tuple[tuple[int, int, int], ...] = ()

    def index(self, name: str) -> int:
        """The 1-based index of a variable in ModelVariables (as ModelStructure refers to it)."""
        for k, v in enumerate(self.variables):
            if v.name == name:
                return k + 1
        raise KeyError(name)

    def by_causality(self, causality: str) -> tuple[Variable, ...]:
        return tuple(v for v in self.variables if v.causality == causality)


def rate_unit(unit: str) -> str:
    """The unit of the time derivative of a quantity in `unit`."""
    return {"": "1/s", "1": "1/s", "m": "m/s", "m/s": "m/s^2", "rad": "rad/s", "rad/s": "rad/s^2"}.get(unit,
                                                                                                     f"({unit})/s")


@lru_cache(maxsize=256)
def base_units(unit: str) -> tuple[float, tuple[tuple[str, int], ...]]:
    """A unit as (factor, ((FMI base-unit attribute, exponent), …)): 'N*m' -> (1, (('kg', 1), ('m', 2), ('s', -2)))."""
    q = registry().Quantity(1.0, unit).to_base_units()
    exponents = []
    for name, power in q.unit_items():
        if name not in BASE_UNITS or float(power) != int(power):
            raise ValueError(f"unit {unit!r}: {name}**{power} is not an FMI base unit")
        exponents.append((BASE_UNITS[name], int(power)))
    return float(q.magnitude), tuple(sorted(exponents))


def motion_parameters(model: ShipModel) -> dict[int, tuple[int, int]]:
    """For each forced DOF whose motion is an input: {index in p of value/rate/acceleration: (kind, index of its
    reference time)}."""
    found: dict[int, tuple[int, int]] = {}
    if model.forcing_spec is None:
        return found
    for dof, motion in model.forcing_spec.motions.items():
        if not isinstance(motion, Input):
            continue
        owner = motion_owner(DOF_NAMES[dof])
        ref = model.parameters.index(parameter_name(owner, Input.KEYS[3]))
        for key in Input.KEYS[:3]:
            found[model.parameters.index(parameter_name(owner, key))] = (MOTION_INPUT, ref)
        found[ref] = (HIDDEN, -1)
    return found


def rebase_parameters(model: ShipModel) -> dict[int, tuple[int, int, int]]:
    """For each ideal rudder (servo time constant 0, a step command), {index in p of its command angle: (index of
    the command time, index of the angle before, the channel of the rudder angle)}: when the importer changes
    the command, the FMU restarts the closed form from the angle the rudder has at that time, so that it moves
    to the new command at the rate limit, as the ideal actuator does (the command time and the angle before are
    then the FMU's own, hidden)."""
    from ..forces.rudder import Rudder, StepCommand

    found: dict[int, tuple[int, int, int]] = {}
    for force in model.forces:
        if isinstance(force, Rudder) and force.ideal and isinstance(force.inputs.command, StepCommand):
            index = model.parameters.index
            found[index(force.parameter("command_angle"))] = (
                index(force.parameter("command_time")), index(force.parameter("command_before")),
                model.channel_index(force.output("delta")))
    return found


def layout(model: ShipModel, model_exchange: bool, co_simulation: bool) -> Layout:
    """Every variable of the FMU of `model`, in value-reference order."""
    table = model.parameters
    p0 = model.parameter_values()
    s0 = model.initial_state(p0)
    controls = {c.index: c for c in model.controls}
    motions = motion_parameters(model)
    rebase = rebase_parameters(model)
    hidden = {k for triple in rebase.values() for k in triple[:2]}
    variables: list[Variable] = []
    kinds, refs = [], []
    for k, name in enumerate(table.names):
        kind, ref = motions.get(k, (HIDDEN if k in hidden else INPUT if k in controls else PARAMETER, -1))
        kinds.append(kind)
        refs.append(ref)
        if kind == HIDDEN:
            continue
        if kind == PARAMETER:
            variables.append(Variable(name, k, "parameter", "tunable", "exact", float(p0[k]), table.units[k],
                                      "model parameter (SI)"))
        else:
            what = controls[k].description if k in controls else "prescribed motion of a forced DOF, at the time " \
                "it is set (extrapolated to second order until the next)"
            variables.append(Variable(name, k, "input", "continuous", None, float(p0[k]), table.units[k], what))
    np_, ns = table.size, model.n_states
    for i, (name, unit) in enumerate(zip(model.state_names, model.state_units)):
        variables.append(Variable(name, np_ + i, "output", "continuous", "exact", float(s0[i]), unit,
                                  LONG_NAMES.get(name, name)))
    if model_exchange:
        for i, (name, unit) in enumerate(zip(model.state_names, model.state_units)):
            variables.append(Variable(f"der({name})", np_ + ns + i, "local", "continuous", "calculated", None,
                                      rate_unit(unit), f"time derivative of {name}", derivative_of=name))
    taken = {v.name for v in variables}
    for j, ch in enumerate(model.channels):
        if ch.name in taken:  # an output that repeats a state (the rudder angle): the state is the variable
            continue
        variables.append(Variable(ch.name, np_ + 2 * ns + j, "output", "continuous", "calculated", None, ch.unit,
                                  ch.long_name))
    if co_simulation:
        variables.append(Variable(STEP_NAME, np_ + 2 * ns + len(model.channels), "parameter", "fixed", "exact",
                                  float(model.simulation.dt), "s",
                                  "the internal RK4 step of doStep (a communication step is a whole number of them)"))
    return Layout(tuple(variables), tuple(kinds), tuple(refs), p0, s0,
                  tuple(rebase.get(k, (-1, -1, -1)) for k in range(table.size)))
