"""Named symbolic parameters: every number of a scenario enters the compiled functions as an input.

A parameter sweep changes the value vector only, so one compiled function serves the whole sweep.
`Parameters` collects them while a model is built; the model then keeps a frozen `ParameterTable`.
"""
from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from ..errors import ParameterError, ScenarioError
from ..names import indexed_name


@dataclass
class Parameters:
    """An ordered set of scalar parameters with symbols, SI values and units, filled while a model is built."""

    names: list[str] = field(default_factory=list)
    values: list[float] = field(default_factory=list)
    units: list[str] = field(default_factory=list)
    symbols: list[ca.SX] = field(default_factory=list)
    ranges: list[Mapping[str, Any] | None] = field(default_factory=list)

    def add(self, name: str, value: float, unit: str = "", admissible: Mapping[str, Any] | None = None) -> ca.SX:
        """A new scalar parameter; returns its symbol. `admissible`: its range, as the YAML key states it
        ({"positive": True}, {"nonnegative": True}, {"between": (lo, hi)}), checked on overrides."""
        if name in self.names:
            raise ValueError(f"parameter {name!r} defined twice")
        sym = ca.SX.sym(name)
        self.names.append(name)
        self.values.append(float(value))
        self.units.append(unit)
        self.symbols.append(sym)
        self.ranges.append(dict(admissible) if admissible else None)
        return sym

    def add_vector(self, name: str, values: np.ndarray | list[float], unit: str = "") -> ca.SX:
        """A column of scalar parameters name[0], name[1], …"""
        return ca.vertcat(*[self.add(indexed_name(name, i), v, unit) for i, v in enumerate(np.ravel(values))])

    def symbol(self, name: str) -> ca.SX:
        return self.symbols[self.names.index(name)]

    @property
    def vector(self) -> ca.SX:
        """All parameter symbols as one column."""
        return ca.vertcat(*self.symbols) if self.symbols else ca.SX(0, 1)

    def table(self) -> "ParameterTable":
        return ParameterTable(tuple(self.names), tuple(self.units), tuple(self.values), self.vector, tuple(self.ranges))


@dataclass(frozen=True)
class ParameterTable:
    """The parameters of a built model: names, SI units and default values, in the order of the p input."""

    names: tuple[str, ...]
    units: tuple[str, ...]
    defaults: tuple[float, ...]
    symbols: ca.SX = field(repr=False, compare=False)
    #: each parameter's admissible range (None: any finite value), as its YAML key states it
    ranges: tuple[Mapping[str, Any] | None, ...] = field(default=(), repr=False, compare=False)

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            near = difflib.get_close_matches(name, self.names, n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise ParameterError(f"the model has no parameter {name!r}{hint}") from None

    def values(self, overrides: Mapping[str, float | str] | None = None) -> np.ndarray:
        """The numeric parameter vector (SI), with some values replaced by name: a number (SI) or a value with
        a unit ('120 m^2', '15 deg'), checked finite and within the parameter's admissible range."""
        p = np.array(self.defaults, dtype=float)
        if overrides is None:
            return p
        if not isinstance(overrides, Mapping):
            raise ScenarioError("parameters", f"expected a mapping of parameter names to values; got "
                                              f"{type(overrides).__name__}")
        for name, value in overrides.items():
            if not isinstance(name, str):
                raise ScenarioError("parameters", f"expected parameter names (text) as keys; got {name!r}")
            k = self.index(name)
            p[k] = self.checked(k, value)
        return p

    def checked(self, k: int, value: Any) -> float:
        """An override of parameter k in SI: finite, of the parameter's unit, within its admissible range."""
        from ..scenario.units import check_range

        where = f"parameters[{self.names[k]!r}]"
        value = self.in_si(k, value, where)
        limits = self.ranges[k] if k < len(self.ranges) else None
        return check_range(value, where, unit=self.units[k], **(limits or {}))

    def in_si(self, k: int, value: Any, where: str) -> float:
        """A number (SI) or a value with a unit, in parameter k's SI unit and finite; no range (a spread or a
        step of the parameter has its unit, not its range)."""
        from ..scenario.units import LARGEST_SI, registry

        unit = self.units[k]
        if isinstance(value, str):
            try:
                q = registry().Quantity(value.strip())
                value = float(q.to(unit or "dimensionless").magnitude) if hasattr(q, "to") else float(q)
            except Exception:
                raise ScenarioError(where, f"cannot read {value!r} as a value in {unit or 'no unit'}") from None
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ScenarioError(where, f"expected a number (SI: {unit or 'no unit'}) or a value with a unit; got "
                                       f"{value!r}")
        value = float(value)
        if not np.isfinite(value) or abs(value) > LARGEST_SI:
            raise ScenarioError(where, f"expected a finite value within ±{LARGEST_SI:g}; got {value!r}")
        return value

    def __contains__(self, name: str) -> bool:
        return name in self.names

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        rows = [f"  {n} = {v:.6g} {u}".rstrip() for n, v, u in zip(self.names, self.defaults, self.units)]
        return f"ParameterTable({self.size} parameters:\n" + "\n".join(rows) + "\n)"
