"""Quantities with units in scenario files ('15 kn', '15 deg', '1000 t'), converted to SI with pint."""
from __future__ import annotations

import atexit
import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..cachedir import cache_dir, discard_entry, installed_version, read_sealed, write_sealed
from ..errors import ScenarioError, ShipsymError
from ..version import __version__

if TYPE_CHECKING:
    import pint

#: one knot in m/s (exactly 1852 m per hour) and one degree in rad: the constants shipsym's prose and figures use
KNOT = 1852 / 3600  # m/s
DEGREE = np.pi / 180  # rad

#: dimension name -> (pint dimensionality, SI unit used inside shipsym)
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("[length]", "m"),
    "area": ("[length]**2", "m**2"),
    "volume": ("[length]**3", "m**3"),
    "mass": ("[mass]", "kg"),
    "time": ("[time]", "s"),
    "speed": ("[length]/[time]", "m/s"),
    "acceleration": ("[length]/[time]**2", "m/s**2"),
    "angle": ("", "rad"),
    "angular_speed": ("1/[time]", "rad/s"),
    "angular_acceleration": ("1/[time]**2", "rad/s**2"),
    "frequency": ("1/[time]", "1/s"),
    "density": ("[mass]/[length]**3", "kg/m**3"),
    "force": ("[mass]*[length]/[time]**2", "N"),
    "moment": ("[mass]*[length]**2/[time]**2", "N*m"),
    "inertia": ("[mass]*[length]**2", "kg*m**2"),
    "mass_length": ("[mass]*[length]", "kg*m"),
    "stiffness_force": ("[mass]/[time]**2", "N/m"),
    "linear_damping_force": ("[mass]/[time]", "N*s/m"),
    "quadratic_damping_force": ("[mass]/[length]", "N*s**2/m**2"),
    "linear_damping_moment": ("[mass]*[length]**2/[time]", "N*m*s"),
    "quadratic_damping_moment": ("[mass]*[length]**2", "N*m*s**2"),
    "stiffness_moment": ("[mass]*[length]**2/[time]**2", "N*m/rad"),
    "kinematic_viscosity": ("[length]**2/[time]", "m**2/s"),
    "power": ("[mass]*[length]**2/[time]**3", "W"),
}

_EXAMPLES = {
    "length": "'10 m'", "area": "'120 m^2'", "volume": "'1000 m^3'", "mass": "'1000 t'", "time": "'100 s'",
    "speed": "'15 kn'", "angle": "'15 deg'", "angular_speed": "'2.34 deg/s'", "density": "'1025 kg/m^3'",
    "acceleration": "'9.81 m/s^2'", "force": "'10 kN'", "moment": "'5 kN*m'", "inertia": "'1e6 kg*m^2'",
    "frequency": "'0.5 Hz'", "power": "'20 MW'",
}


@lru_cache(maxsize=1)
def registry() -> "pint.UnitRegistry":
    """The unit registry (built once: pint's registry is slow to create, and pint is imported only here)."""
    import pint

    try:  # pint's parsed definitions cached on disk (its own cache folder): a warm start skips the parsing
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable cache folder: the plain registry, parsed each time
        return pint.UnitRegistry()


#: pint unit names that make a value an angle (pint treats radians as dimensionless)
_ANGLE_UNITS = ("radian", "degree", "turn", "arcminute", "arcsecond")


def _a(dimension: str) -> str:
    """'a length', 'an angle', 'an angular speed'."""
    words = dimension.replace("_", " ")
    return f"{'an' if words[0] in 'aeiou' else 'a'} {words}"


class QuantityMemo:
    """The SI values pint gave for (text, dimension) pairs already read, kept in the cache folder so that a warm
    start reads a scenario without importing pint (a third of a short run's start-up). Only pint's successful
    conversions are kept; the file is named by the shipsym and pint versions, sealed with the digest of its
    content and those versions (`cachedir.seal`: an edited or damaged table is discarded with one warning and
    every value read again by pint), written atomically at exit."""

    def __init__(self) -> None:
        self.values: dict[str, float] | None = None
        self.added = False

    @staticmethod
    def path() -> Path:
        return cache_dir() / f"quantities-{__version__}-pint{installed_version('pint')}.json"

    @staticmethod
    def depends() -> dict[str, str]:
        return {"kind": "quantities", "shipsym": __version__, "pint": installed_version("pint")}

    @classmethod
    def read(cls) -> dict[str, float]:
        """The table on disk (empty if there is none; a damaged one is discarded with a warning)."""
        path = cls.path()
        content = read_sealed(path, cls.depends())
        if content is None:
            return {}
        try:
            loaded = json.loads(content)
            if not isinstance(loaded, dict) or not all(
                    isinstance(k, str) and type(v) in (int, float) for k, v in loaded.items()):
                raise ValueError("not a table of numbers")
        except ValueError as exc:
            discard_entry(path, f"its content cannot be read ({exc})")
            return {}
        return {k: float(v) for k, v in loaded.items()}

    def _load(self) -> dict[str, float]:
        if self.values is None:
            self.values = self.read()  # read_sealed takes a missing or unreadable file as no table
        return self.values

    def get(self, text: str, dimension: str) -> float | None:
        return self._load().get(f"{dimension}|{text}")

    def put(self, text: str, dimension: str, value: float) -> None:
        values = self._load()
        if len(values) < MEMO_SIZE and f"{dimension}|{text}" not in values:
            values[f"{dimension}|{text}"] = value
            if not self.added:
                atexit.register(self.save)
            self.added = True

    def save(self) -> None:
        """Merge this process's new values into the file (another process may have written it meanwhile)."""
        if not self.added or self.values is None:
            return
        try:
            merged = {**self.read(), **self.values}
            write_sealed(self.path(), json.dumps(merged).encode(), self.depends())
            self.added = False
        except (OSError, ShipsymError):
            pass  # a cache that cannot be written (or a bad budget, refused already) costs a slower start


#: at most this many remembered quantities (a sweep writing distinct values must not grow the file for ever)
MEMO_SIZE = 20_000
_MEMO = QuantityMemo()


def parse_quantity(value: Any, dimension: str, path: str) -> float:
    """A scenario value with units as an SI float; a bare number (other than 0) is refused."""
    if isinstance(value, str) and dimension in DIMENSIONS:
        remembered = _MEMO.get(value.strip(), dimension)
        if remembered is not None:
            return remembered
    result = _parse_with_pint(value, dimension, path)
    if isinstance(value, str):
        _MEMO.put(value.strip(), dimension, result)
    return result


def _parse_with_pint(value: Any, dimension: str, path: str) -> float:
    """`parse_quantity` by pint: every check, every error message."""
    expected_dim, si_unit = DIMENSIONS[dimension]
    example = _EXAMPLES.get(dimension, f"a value in {si_unit}")
    if isinstance(value, bool) or value is None:
        raise ScenarioError(path, f"expected {_a(dimension)} with a unit, e.g. {example}; got {value!r}")
    if isinstance(value, (int, float)):
        if value == 0:
            return 0.0  # zero needs no unit
        raise ScenarioError(
            path, f"missing unit: expected {_a(dimension)} with a unit, e.g. {example}; got {value!r}"
        )
    if not isinstance(value, str):
        raise ScenarioError(path, f"expected {_a(dimension)} with a unit, e.g. {example}; got {value!r}")
    ureg = registry()
    try:
        q = ureg.Quantity(value.strip())
    except Exception:
        raise ScenarioError(path, f"cannot read {value!r} as a quantity with a unit, e.g. {example}") from None
    if not isinstance(q, ureg.Quantity) or q.unitless and dimension != "angle":
        raise ScenarioError(path, f"missing unit in {value!r}: expected {_a(dimension)}, e.g. {example}")
    target = ureg.Unit(si_unit)
    if dimension == "angle":
        # pint treats radians as dimensionless: insist on an explicit angle unit
        if q.unitless or not any(u in str(q.units) for u in _ANGLE_UNITS):
            raise ScenarioError(path, f"expected an angle with a unit (deg or rad), e.g. {example}; got {value!r}")
    elif dimension == "angular_speed" and not any(u in str(q.units) for u in (*_ANGLE_UNITS, "revolution")):
        # '10 Hz' or '1/s' would be read as 10 rad/s, not 10 revolutions per second: insist on an angle unit
        raise ScenarioError(path, f"expected an angular speed with an angle unit (rpm, rps, deg/s, rad/s), e.g. "
                            f"{example}; got {value!r}")
    elif q.dimensionality != ureg.Quantity(1, target).dimensionality:
        raise ScenarioError(
            path, f"wrong unit in {value!r}: expected {_a(dimension)} (e.g. {example}), "
            f"got dimension {q.dimensionality}"
        )
    return finite(float(q.to(target).magnitude), path, value)


#: the largest magnitude a scenario value may have in SI units: beyond it products overflow (a 1e308 t mass)
LARGEST_SI = 1e18


def finite(value: float, path: str, given: Any = None) -> float:
    """The value, if it is a finite number within ±LARGEST_SI; else a one-line error naming the field."""
    if not np.isfinite(value):
        raise ScenarioError(path, f"expected a finite value; got {given if given is not None else value!r}")
    if abs(value) > LARGEST_SI:
        raise ScenarioError(
            path, f"{given if given is not None else value!r} is out of range (more than {LARGEST_SI:g} in SI units)"
        )
    return value


def check_range(value: float | None, path: str, *, positive: bool = False, nonnegative: bool = False,
                between: tuple[float, float] | None = None, unit: str = "") -> float | None:
    """The value if it is in the admissible range (None passes: an absent optional input)."""
    if value is None:
        return None
    shown = f"{value:g}{' ' + unit if unit else ''}"
    if positive and not value > 0:
        raise ScenarioError(path, f"expected a positive value; got {shown}")
    if nonnegative and not value >= 0:
        raise ScenarioError(path, f"expected a value >= 0; got {shown}")
    if between is not None and not between[0] <= value <= between[1]:
        raise ScenarioError(path, f"expected a value in [{between[0]:g}, {between[1]:g}]{' ' + unit if unit else ''}; "
                            f"got {shown}")
    return value


def parse_number(value: Any, path: str, *, positive: bool = False, integer: bool = False) -> float:
    """A dimensionless scenario number."""
    if isinstance(value, str):
        # YAML 1.1 reads 1e-10 (no dot) as a string: accept any plain numeric spelling
        try:
            value = float(value)
        except ValueError:
            raise ScenarioError(path, f"expected a number; got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise ScenarioError(path, f"expected a number; got {value!r}")
    if integer and int(value) != value:
        raise ScenarioError(path, f"expected a whole number; got {value!r}")
    if positive and not value > 0:
        raise ScenarioError(path, f"expected a positive number; got {value!r}")
    return finite(float(value), path)


@dataclass(frozen=True)
class FroudeScaling:
    """Full scale -> model scale by Froude similarity: lengths / lambda, times / sqrt(lambda), masses by
    rho_model / rho_full / lambda**3. A quantity of dimension M^a L^b T^c is multiplied by
    (rho_model / rho_full)**a * lambda**(-3a - b - c/2); angles and non-dimensional numbers are unchanged."""

    scale: float  #: lambda = L_full / L_model
    density_ratio: float = 1.0  #: rho_model / rho_full

    def factor(self, dimension: str) -> float:
        dims = registry().Quantity(1, DIMENSIONS[dimension][1]).dimensionality
        a, b, c = dims.get("[mass]", 0), dims.get("[length]", 0), dims.get("[time]", 0)
        return self.density_ratio**a * self.scale ** (-3 * a - b - c / 2)


def same_unit(a: str, b: str) -> bool:
    """Whether two SI unit spellings are the same unit ('m^2' and 'm**2', '' and '-' for none, 'N*s/m' and
    'kg/s')."""
    a, b = ("" if u in ("", "-", "1") else u.replace("**", "^") for u in (a, b))
    if a == b:
        return True
    try:
        return abs(registry().Quantity(1.0, a or "dimensionless").to(b or "dimensionless").magnitude - 1) < 1e-12
    except Exception:  # noqa: BLE001 — not convertible (or not a unit) is not the same
        return False
