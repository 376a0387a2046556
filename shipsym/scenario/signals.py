"""Time signals of scenario inputs (propeller speed, rudder commands): constant or tabulated.

Tables are interpolated linearly (no overshoot between sparse points; held at the end values) — unlike
prescribed motions, which need a C² spline for their second derivative.
"""
from __future__ import annotations

from typing import Protocol

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..names import output_name
from .motions import read_table
from .schema import Node


class SignalScope(Protocol):
    """The scope of the force model that reads a signal (`core.force_model.Scope`): a constant signal becomes
    one of its parameters."""

    prefix: str

    def scalar(self, name: str, value: float, unit: str | None = None) -> ca.SX: ...


class Signal:
    """A scalar input of time: constant (a parameter) or a table (linear, held at the ends)."""

    def __init__(self, node: Node, key: str, dimension: str, nonnegative: bool = False) -> None:
        value = node.raw(key)
        if isinstance(value, dict):
            if "file" not in value:
                raise ScenarioError(node.sub(key), "expected a value with a unit or {file: …, value_unit: …}")
            sub = node.node(key)
            self.table = read_table(sub.path_to("file"), sub, dimension)
            sub.finish()
            self.constant = None
            if nonnegative and np.any(self.table[1] < 0):
                raise ScenarioError(sub.sub("file"), f"expected values >= 0; the table has {self.table[1].min():g}")
        else:
            self.table = None
            self.constant = node.quantity(key, dimension, nonnegative=nonnegative)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The table's times (kinks of the linear interpolation); none for a constant."""
        return () if self.table is None else tuple(float(v) for v in self.table[0])

    def expression(self, t: ca.SX, scope: SignalScope, name: str, unit: str) -> ca.SX:
        if self.table is None:
            return scope.scalar(name, self.constant, unit)
        time, value = self.table
        table = ca.interpolant(output_name(scope.prefix, name).replace(".", "_"), "linear", [time], value)
        return table(ca.fmin(ca.fmax(t, time[0]), time[-1]))


def read_signal(node: Node, key: str, dimension: str, nonnegative: bool = False) -> Signal:
    """The signal under `key` (required: a missing key is a one-line error with its path)."""
    return Signal(node, key, dimension, nonnegative)
