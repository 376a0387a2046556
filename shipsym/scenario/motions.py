"""Prescribed motions of forced DOFs as symbolic functions of time.

First and second time derivatives are taken by CasADi differentiation of these expressions, never by
finite differences. Tabulated series are interpolated with a cubic B-spline (C² continuous).
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Protocol

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..names import parameter_name
from .keys import Key, table
from .schema import Node


class ParameterSink(Protocol):
    """Where a motion's numbers become symbolic parameters when the model is built (the model's `Parameters`)."""

    def add(self, name: str, value: float, unit: str = "", admissible=None) -> ca.SX: ...


class Motion:
    """A prescribed motion Xi_i(t) of a DOF whose unit is `unit` (m or rad)."""

    kind: ClassVar[str]

    def expression(self, t: ca.SX, params: ParameterSink, owner: str, unit: str) -> ca.SX:
        """Xi_i(t), its numbers added to `params` as parameters of `owner` ('forcing.psi.value', …)."""
        raise NotImplementedError


def _rate_unit(unit: str, power: int = 1) -> str:
    return f"{unit}/s" if power == 1 else f"{unit}/s^{power}"


@dataclass(frozen=True)
class Constant(Motion):
    kind: ClassVar[str] = "constant"
    value: float

    def expression(self, t, params, owner, unit):
        return params.add(parameter_name(owner, "value"), self.value, unit) + 0 * t


@dataclass(frozen=True)
class Ramp(Motion):
    """x0 + rate t."""

    kind: ClassVar[str] = "ramp"
    initial: float
    rate: float

    def expression(self, t, params, owner, unit):
        x0 = params.add(parameter_name(owner, "initial"), self.initial, unit)
        return x0 + params.add(parameter_name(owner, "rate"), self.rate, _rate_unit(unit)) * t


@dataclass(frozen=True)
class Harmonic(Motion):
    """mean + amplitude sin(2 pi t / period + phase)."""

    kind: ClassVar[str] = "harmonic"
    mean: float
    amplitude: float
    period: float
    phase: float

    def expression(self, t, params, owner, unit):
        mean = params.add(parameter_name(owner, "mean"), self.mean, unit)
        amp = params.add(parameter_name(owner, "amplitude"), self.amplitude, unit)
        period = params.add(parameter_name(owner, "period"), self.period, "s")
        phase = params.add(parameter_name(owner, "phase"), self.phase, "rad")
        return mean + amp * ca.sin(2 * ca.pi * t / period + phase)


@dataclass(frozen=True)
class SmoothStep(Motion):
    """From `start_value` to `end_value` over [start, start + duration], quintic (C², zero rate and acceleration at
    the ends)."""

    kind: ClassVar[str] = "smooth_step"
    start_value: float
    end_value: float
    start: float
    duration: float

    def expression(self, t, params, owner, unit):
        a = params.add(parameter_name(owner, "start_value"), self.start_value, unit)
        b = params.add(parameter_name(owner, "end_value"), self.end_value, unit)
        t0 = params.add(parameter_name(owner, "start"), self.start, "s")
        T = params.add(parameter_name(owner, "duration"), self.duration, "s")
        s = ca.fmin(ca.fmax((t - t0) / T, 0), 1)
        return a + (b - a) * s**3 * (10 - 15 * s + 6 * s**2)


@dataclass(frozen=True)
class Table(Motion):
    """A tabulated time series, cubic B-spline interpolated (held at the end values outside the table)."""

    kind: ClassVar[str] = "table"
    time: np.ndarray
    value: np.ndarray

    def expression(self, t, params, owner, unit):
        spline = ca.interpolant(owner.replace(".", "_"), "bspline", [self.time], self.value)
        return spline(ca.fmin(ca.fmax(t, self.time[0]), self.time[-1]))


@dataclass(frozen=True)
class Input(Motion):
    """A motion another program gives as it runs (a co-simulation input): its value, rate and acceleration at
    `reference_time`, extrapolated to second order, value + rate (t - t_ref) + acceleration (t - t_ref)^2 / 2.
    The four are parameters: an FMU sets the first three at each communication point and the reference time
    to that point, so a step sees the prescription the importer gave, exact for a constant acceleration."""

    kind: ClassVar[str] = "input"
    value: float = 0.0
    rate: float = 0.0
    acceleration: float = 0.0
    reference_time: float = 0.0

    #: the parameter keys of an input motion, in the order of the fields
    KEYS: ClassVar[tuple[str, ...]] = ("value", "rate", "acceleration", "reference_time")

    def expression(self, t, params, owner, unit):
        x, v, a = (params.add(parameter_name(owner, k), getattr(self, k), _rate_unit(unit, n) if n else unit)
                   for n, k in enumerate(self.KEYS[:3]))
        tau = t - params.add(parameter_name(owner, "reference_time"), self.reference_time, "s")
        return x + v * tau + a * tau**2 / 2


def read_table(path: Path, node: Node, dimension: str) -> tuple[np.ndarray, np.ndarray]:
    from .units import parse_quantity

    where = node.sub("file")
    if not path.is_file():
        raise ScenarioError(where, f"no such file: {path}")
    time_unit = node.string("time_unit", "s")
    value_unit = node.string("value_unit")
    column = node.string("column", None)
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ScenarioError(where, f"{path.name}: not a UTF-8 CSV text file ({exc.__class__.__name__})") from None
    if len(rows) < 5:
        raise ScenarioError(where, f"{path.name}: expected a header and at least 4 rows")
    header = [h.strip() for h in rows[0]]
    col = 1 if column is None else (header.index(column) if column in header else -1)
    if col < 0:
        raise ScenarioError(node.sub("column"), f"no column {column!r} in {path.name} (columns: {', '.join(header)})")
    t_scale = parse_quantity(f"1 {time_unit}", "time", node.sub("time_unit"))
    v_scale = parse_quantity(f"1 {value_unit}", dimension, node.sub("value_unit"))
    try:
        data = np.array([[float(r[0]), float(r[col])] for r in rows[1:] if r], dtype=float)
    except (ValueError, IndexError):
        raise ScenarioError(where, f"{path.name}: every row needs numbers in columns 1 and {col + 1}") from None
    if not np.all(np.isfinite(data)):
        bad = int(np.argmax(~np.all(np.isfinite(data), axis=1))) + 2
        raise ScenarioError(where, f"{path.name}: a value that is not a finite number at line {bad}")
    steps = np.diff(data[:, 0])
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 2
        raise ScenarioError(where, f"{path.name}: time column not strictly increasing at data row {bad}")
    return data[:, 0] * t_scale, data[:, 1] * v_scale


#: the kinds of prescribed motion (`motion:`)
MOTION_KINDS = ("constant", "ramp", "harmonic", "smooth_step", "table", "input")

#: the keys of a prescribed motion (`forcing.dofs.<dof>`); values in the DOF's unit, a length or an angle
MOTION_KEYS = table(
    "forcing.dofs.<dof>",
    "motion: constant {value} | ramp {initial, rate} | harmonic {mean, amplitude, period, phase} | smooth_step "
    "{from, to, start, duration} | table {file, time_unit, value_unit, column} | input {value, rate, acceleration}",
    motion=Key("the kind of prescribed motion", "string", choices=MOTION_KINDS),
    value=Key("the constant value; an input motion's value at t = 0", "dof_value", condition="required by constant"),
    initial=Key("the ramp's value at t = 0", "dof_value", required=False, default=0.0, why_default="from zero"),
    rate=Key("the ramp's rate; an input motion's rate at t = 0", "dof_rate", condition="required by ramp"),
    acceleration=Key("an input motion's acceleration at t = 0 (the value of a co-simulation input before the "
                     "importer sets it)", "dof_acceleration", required=False, default=0.0,
                     why_default="no acceleration"),
    mean=Key("the harmonic's mean", "dof_value", required=False, default=0.0, why_default="about zero"),
    amplitude=Key("the harmonic's amplitude", "dof_value", condition="required by harmonic"),
    period=Key("the harmonic's period", "time", positive=True, condition="required by harmonic"),
    phase=Key("the harmonic's phase", "angle", required=False, default=0.0, why_default="a sine from zero"),
    **{"from": Key("the smooth step's start value", "dof_value", required=False, default=0.0,
                   why_default="from zero")},
    to=Key("the smooth step's end value", "dof_value", condition="required by smooth_step"),
    start=Key("when the smooth step begins", "time", required=False, default=0.0,
              why_default="at the start of the run"),
    duration=Key("the smooth step's duration (a C2 polynomial)", "time", positive=True,
                 condition="required by smooth_step"),
    file=Key("a CSV table of time and value (relative to the scenario file)", "file",
             condition="required by table"),
    time_unit=Key("the unit of the table's time column", "string", required=False, default="s",
                  why_default="seconds"),
    value_unit=Key("the unit of the table's values (m, deg, …)", "string", condition="required by table"),
    column=Key("the value column's header, when the table has more than two", "string", required=False,
               why_default="the second column"),
)


def parse_motion(node: Node, dimension: str) -> Motion:
    """A motion from its YAML mapping; values carry the DOF's unit (length or angle)."""
    kind = node.string("motion", choices=MOTION_KINDS)
    rate_dim = "speed" if dimension == "length" else "angular_speed"
    acceleration_dim = "acceleration" if dimension == "length" else "angular_acceleration"
    if kind == "constant":
        m: Motion = Constant(node.quantity("value", dimension))
    elif kind == "ramp":
        m = Ramp(node.quantity("initial", dimension, 0.0), node.quantity("rate", rate_dim))
    elif kind == "harmonic":
        period = node.quantity("period", "time", positive=True)
        if period <= 0:
            raise ScenarioError(node.sub("period"), "expected a positive period")
        m = Harmonic(node.quantity("mean", dimension, 0.0), node.quantity("amplitude", dimension), period,
                     node.quantity("phase", "angle", 0.0))
    elif kind == "smooth_step":
        duration = node.quantity("duration", "time", positive=True)
        if duration <= 0:
            raise ScenarioError(node.sub("duration"), "expected a positive duration")
        m = SmoothStep(node.quantity("from", dimension, 0.0), node.quantity("to", dimension),
                       node.quantity("start", "time", 0.0), duration)
    elif kind == "input":
        m = Input(node.quantity("value", dimension, 0.0), node.quantity("rate", rate_dim, 0.0),
                  node.quantity("acceleration", acceleration_dim, 0.0))
    else:
        m = Table(*read_table(node.path_to("file"), node, dimension))
    node.finish()
    return m
