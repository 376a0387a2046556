"""Named symbolic parameters: every number of a scenario enters the compiled functions as an input.

A parameter sweep changes the value vector only, so one compiled function serves the whole sweep.
`Parameters` collects them while a model is built; the model then keeps a frozen `ParameterTable`, a read-only
mapping of names to `Parameter` records (`model.parameters["rudder.area"].unit == "m^2"`), ordered as the p
input of the compiled functions.
"""
from __future__ import annotations

import difflib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from ..errors import ParameterError, ScenarioError
from ..names import indexed_name, indexed_source


@dataclass
class Parameters:
    """An ordered set of scalar parameters with symbols, SI values and units, filled while a model is built."""

    names: list[str] = field(default_factory=list)
    values: list[float] = field(default_factory=list)
    units: list[str] = field(default_factory=list)
    symbols: list[ca.SX] = field(default_factory=list)
    ranges: list[Mapping[str, Any] | None] = field(default_factory=list)
    sources: list[str] = field(default_factory=list)

    def add(self, name: str, value: float, unit: str = "", admissible: Mapping[str, Any] | None = None,
            source: str = "") -> ca.SX:
        """A new scalar parameter; returns its symbol. `admissible`: its range, as the YAML key states it
        ({"positive": True}, {"nonnegative": True}, {"between": (lo, hi)}), checked on overrides; `source`:
        the scenario key path its value came from ('forces[5].area', 'kvlcc2.yaml:40: models.rudder.area')."""
        if name in self.names:
            raise ValueError(f"parameter {name!r} defined twice")
        sym = ca.SX.sym(name)
        self.names.append(name)
        self.values.append(float(value))
        self.units.append(unit)
        self.symbols.append(sym)
        self.ranges.append(dict(admissible) if admissible else None)
        self.sources.append(source)
        return sym

    def add_vector(self, name: str, values: np.ndarray | list[float], unit: str = "", source: str = "") -> ca.SX:
        """A column of scalar parameters name[0], name[1], …"""
        return ca.vertcat(*[self.add(indexed_name(name, i), v, unit, source=indexed_source(source, i))
                            for i, v in enumerate(np.ravel(values))])

    def claim(self, prefix: str, source_of) -> None:
        """Give the parameters named `prefix…` that have no source yet the one `source_of(name)` returns."""
        for k, name in enumerate(self.names):
            if name.startswith(prefix) and not self.sources[k]:
                self.sources[k] = source_of(name)

    def symbol(self, name: str) -> ca.SX:
        return self.symbols[self.names.index(name)]

    @property
    def vector(self) -> ca.SX:
        """All parameter symbols as one column."""
        return ca.vertcat(*self.symbols) if self.symbols else ca.SX(0, 1)

    def table(self) -> "ParameterTable":
        return ParameterTable(tuple(self.names), tuple(self.units), tuple(self.values), self.vector, tuple(self.ranges),
                              tuple(self.sources))


@dataclass(frozen=True)
class Parameter:
    """One parameter of a built model: what `model.parameters[name]` gives."""

    name: str  #: 'rudder.area': '<owner>.<key>' (`names.parameter_name`)
    unit: str  #: its SI unit, as pint reads it ('m^2', 'rad/s', '' for a pure number)
    default: float  #: the value of the scenario (SI)
    admissible: Mapping[str, Any] | None  #: its range as its YAML key states it (None: any finite value)
    source: str  #: the scenario key path its value came from ('forces[5].area'; '(derived)' when computed)
    index: int  #: its position in the p input of the model's functions


@dataclass(frozen=True, eq=False)
class ParameterTable(Mapping[str, Parameter]):
    """The parameters of a built model: a read-only mapping of names to `Parameter` records, in the order of the
    p input; `names`, `units`, `defaults` give the columns."""

    names: tuple[str, ...]
    units: tuple[str, ...]
    defaults: tuple[float, ...]
    symbols: ca.SX = field(repr=False)
    #: each parameter's admissible range (None: any finite value), as its YAML key states it
    ranges: tuple[Mapping[str, Any] | None, ...] = field(default=(), repr=False)
    #: the scenario key path each parameter's value came from
    sources: tuple[str, ...] = field(default=(), repr=False)

    def __getitem__(self, name: str) -> Parameter:
        k = self.index(name) if isinstance(name, str) else None
        if k is None:
            raise ParameterError(f"parameters are looked up by name (text); got {name!r}")
        return Parameter(self.names[k], self.units[k], self.defaults[k],
                         self.ranges[k] if k < len(self.ranges) else None,
                         self.sources[k] if k < len(self.sources) else "", k)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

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

    def value_vector(self, overrides: Mapping[str, float | str] | None = None) -> np.ndarray:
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

    def __contains__(self, name: object) -> bool:
        return name in self.names

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        rows = [f"  {n} = {v:.6g} {u}".rstrip() for n, v, u in zip(self.names, self.defaults, self.units)]
        return f"ParameterTable({self.size} parameters:\n" + "\n".join(rows) + "\n)"
