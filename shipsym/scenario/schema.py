"""Reading nested YAML mappings with the path of every field, for one-line errors."""
from __future__ import annotations

import difflib
from pathlib import Path
from typing import Any

from ..names import key_path
from ..errors import ScenarioError
from .keys import KeyTable, UndeclaredKey
from .units import DIMENSIONS, FroudeScaling, check_range, parse_number, parse_quantity

_REQUIRED = object()
#: the most values one sweep ({from, to, step} or a list) may have
MAX_GRID = 100_000


class Node:
    """A YAML mapping at a known path; remembers which keys were read to refuse unknown ones."""

    def __init__(
        self, data: Any, path: str, base_dir: Path, scaling: FroudeScaling | None = None,
        scaled_keys: set[str] | None = None, origins: dict[str, str] | None = None, missing_in: str = "",
        schema: KeyTable | None = None,
    ) -> None:
        if not isinstance(data, dict):
            raise ScenarioError(path or "<top>", f"expected a mapping of keys to values; got {type(data).__name__}")
        self.data = data
        self.path = path
        self.base_dir = base_dir
        #: Froude scaling applied to the values of `scaled_keys` (all keys if None): vessel-file data
        self.scaling = scaling
        self.scaled_keys = scaled_keys
        self._read: set[str] = set()
        #: where keys that came from another file are (an included vessel file: "kvlcc2.yaml:42: models.x.k")
        self.origins = origins or {}
        #: where else a missing key could be given (an included vessel file's block), for the message
        self.missing_in = missing_in
        #: every key this node's reader knows (`expect`), so that a missing one is not taken for a misspelling
        self._known: set[str] = set()
        #: the admissible ranges (SI) stated for the keys read: {key: {"positive": True, …}}; a parameter
        #: override of the built model is checked against the same range
        self.ranges: dict[str, dict[str, Any]] = {}
        #: the keys not given whose documented default was taken: {key: value (SI)}, recorded in results
        self.defaults_taken: dict[str, Any] = {}
        #: the declared keys of this mapping (what `shipsym schema` prints); a reader reading an undeclared key,
        #: or reading one otherwise than declared, is a defect (`keys.UndeclaredKey`)
        self.schema = schema

    def _declared(self, key: str, kind: str, default: Any, **limits: Any) -> None:
        if self.schema is not None:
            self.schema.check_read(key, self.sub(key), kind=kind, required=default is _REQUIRED,
                                   default=None if default is _REQUIRED else default, **limits)

    def _remember_range(self, key: str, **limits: Any) -> None:
        limits = {k: v for k, v in limits.items() if v}
        if limits:
            self.ranges[key] = limits

    def _scale(self, key: str, dimension: str) -> float:
        if self.scaling is None or (self.scaled_keys is not None and key not in self.scaled_keys):
            return 1.0
        return self.scaling.factor(dimension)

    def sub(self, key: str) -> str:
        if key in self.origins:
            return self.origins[key]
        return key_path(self.path, key)

    def expect(self, *keys: str) -> None:
        """Declare keys this node's reader will read (a missing one is then reported missing, not as a
        misspelling of another known key)."""
        self._known.update(keys)

    def has(self, key: str) -> bool:
        if self.schema is not None and key not in self.schema:
            self._declared(key, "raw", None)
        return key in self.data

    def raw(self, key: str, default: Any = _REQUIRED) -> Any:
        """The value as parsed YAML (a matrix, a switch of types); typed values are read by the methods below."""
        self._declared(key, "raw", default)
        return self._value(key, default)

    def _value(self, key: str, default: Any = _REQUIRED) -> Any:
        self._read.add(key)
        if key not in self.data:
            if default is _REQUIRED:
                self._refuse_misspelling(key)
                raise ScenarioError(self.sub(key), "missing required field" + (
                    f" (give it here or in {self.missing_in})" if self.missing_in else ""))
            return default
        return self.data[key]

    def _refuse_misspelling(self, *keys: str) -> None:
        """A missing key is likelier misspelt than forgotten: name the given key that is close to one of them."""
        others = [str(k) for k in self.data if k not in keys and k not in self._read and k not in self._known]
        for key in keys:
            near = difflib.get_close_matches(key, others, n=1)
            if near:
                raise ScenarioError(self.sub(near[0]), f"unknown key; did you mean {key!r}?")

    def one_of(self, *keys: str, hint: str = "") -> str:
        """Which of alternative keys is given: exactly one must be (a misspelt one is named as such)."""
        given = [k for k in keys if k in self.data]
        if len(given) != 1:
            if not given:
                self._refuse_misspelling(*keys)
            raise ScenarioError(self.path, "give exactly one of " + " or ".join(f"{k!r}" for k in keys) + hint)
        return given[0]

    def node(self, key: str, default: Any = _REQUIRED) -> "Node":
        self._declared(key, "mapping", default if default is _REQUIRED else None)
        value = self._value(key, default)
        return Node({} if value is None else value, self.sub(key), self.base_dir, self.scaling_of(key),
                    schema=self.schema_of(key))

    def item_node(self, key: str, index: int, item: Any) -> "Node":
        """A mapping of the list under `key` (read with `list`), with the key's declared keys."""
        return Node(item, f"{self.sub(key)}[{index}]", self.base_dir, self.scaling_of(key),
                    schema=self.schema_of(key))

    def scaling_of(self, key: str) -> FroudeScaling | None:
        """The Froude scaling that applies to the values under `key` (vessel-file data only)."""
        return self.scaling if self.scaled_keys is None or key in self.scaled_keys else None

    def schema_of(self, key: str) -> KeyTable | None:
        if self.schema is None or key not in self.schema:
            return None
        return self.schema[key].keys

    def read(self, key: str) -> Any:
        """A key read as its table declares it: its kind (a value with a unit, a number, a switch, a string), its
        range and its default come from the declaration, written once. A key whose need or default depends on
        other keys (`condition`, `default_varies`) is read with its reader's own arguments instead."""
        if self.schema is None or key not in self.schema:
            raise UndeclaredKey(f"{self.sub(key)}: read() of a key its table does not declare")
        k = self.schema[key]
        if k.condition or k.default_varies:
            raise UndeclaredKey(f"{self.sub(key)}: its need or default depends on other keys; read it with the "
                                "reader's own arguments")
        default = _REQUIRED if k.required else k.default
        limits = {"positive": k.positive, "nonnegative": k.nonnegative, "between": k.between}
        if k.dimension is not None:
            return self.quantity(key, k.kind, default, **limits)
        if k.kind in ("number", "integer"):
            return self.number(key, default, integer=k.kind == "integer", **limits)
        if k.kind == "boolean":
            return self.boolean(key, default)
        if k.kind == "string":
            return self.string(key, default, choices=k.choices)
        raise UndeclaredKey(f"{self.sub(key)}: a {k.kind} key is read by its reader")

    def quantity(self, key: str, dimension: str, default: Any = _REQUIRED, *, positive: bool = False,
                 nonnegative: bool = False, between: tuple[float, float] | None = None) -> float:
        """A value with a unit, in SI; `positive`, `nonnegative` and `between` (SI) state its admissible range."""
        self._declared(key, dimension, default, positive=positive, nonnegative=nonnegative, between=between)
        self._remember_range(key, positive=positive, nonnegative=nonnegative, between=between)
        if key not in self.data and default is not _REQUIRED:
            self._read.add(key)
            if default is not None:
                self.defaults_taken[key] = float(default)
            return default if default is None else float(default)
        value = parse_quantity(self._value(key), dimension, self.sub(key)) * self._scale(key, dimension)
        unit = DIMENSIONS[dimension][1]
        return check_range(value, self.sub(key), positive=positive, nonnegative=nonnegative, between=between, unit=unit)

    def number(self, key: str, default: Any = _REQUIRED, *, positive: bool = False, integer: bool = False,
               nonnegative: bool = False, between: tuple[float, float] | None = None) -> float:
        """A plain number; `positive`, `nonnegative`, `between` and `integer` state its admissible range."""
        self._declared(key, "integer" if integer else "number", default, positive=positive, nonnegative=nonnegative,
                       between=between)
        self._remember_range(key, positive=positive, nonnegative=nonnegative, between=between)
        value = self._value(key, default)
        if key not in self.data:
            if value is not None:
                self.defaults_taken[key] = value
            return value
        value = parse_number(value, self.sub(key), positive=positive, integer=integer)
        return check_range(value, self.sub(key), nonnegative=nonnegative, between=between)

    def boolean(self, key: str, default: Any = _REQUIRED) -> bool:
        """A switch: true or false (YAML booleans only, not 'yes' strings or numbers)."""
        self._declared(key, "boolean", default)
        value = self._value(key, default)
        if not isinstance(value, bool):
            raise ScenarioError(self.sub(key), f"expected true or false; got {value!r}")
        return value

    def string(self, key: str, default: Any = _REQUIRED, choices: tuple[str, ...] | None = None,
               kind: str = "string") -> str:
        self._declared(key, kind, default, choices=choices)
        value = self._value(key, default)
        if key not in self.data:
            return value
        if not isinstance(value, str):
            raise ScenarioError(self.sub(key), f"expected a string; got {value!r}")
        if choices is not None and value not in choices:
            raise ScenarioError(self.sub(key), f"expected one of {', '.join(choices)}; got {value!r}")
        return value

    def list(self, key: str, default: Any = _REQUIRED) -> list[Any]:
        self._declared(key, "list", default if default is _REQUIRED else None)
        value = self._value(key, default)
        if key not in self.data:
            return value
        if not isinstance(value, list):
            raise ScenarioError(self.sub(key), f"expected a list; got {value!r}")
        return value

    def grid(self, key: str, dimension: str | None, default: Any = _REQUIRED) -> list[float]:
        """Values of a sweep: a list (or one value) with units — plain numbers if `dimension` is None — or
        {from, to, step} (both ends included); never empty."""
        import numpy as np

        self._declared(key, "grid", default if default is _REQUIRED else None)
        raw = self._value(key, default)
        path = self.sub(key)
        if isinstance(raw, dict):
            g = Node(raw, path, self.base_dir, self.scaling_of(key))
            get = (lambda k, **kw: g.number(k, **kw)) if dimension is None else \
                (lambda k, **kw: g.quantity(k, dimension, **kw))
            lo, hi, step = get("from"), get("to"), get("step", positive=True)
            g.finish()
            if hi < lo:
                raise ScenarioError(path, f"empty grid: 'to' ({hi:g}) is below 'from' ({lo:g})")
            count = np.floor((hi - lo) / step + 1e-9) + 1
            if count > MAX_GRID:
                raise ScenarioError(f"{path}.step", f"{count:.3g} values from {lo:g} to {hi:g}: more than "
                                                    f"{MAX_GRID:,} in one sweep; give a larger step")
            return list(lo + step * np.arange(int(count)))
        items = raw if isinstance(raw, list) else [raw]
        if len(items) > MAX_GRID:
            raise ScenarioError(path, f"{len(items):,} values: more than {MAX_GRID:,} in one sweep")
        if not items:
            raise ScenarioError(path, "empty grid: expected at least one value")
        out = []
        for k, item in enumerate(items):
            where = f"{path}[{k}]"
            if dimension is None:
                if isinstance(item, bool) or not isinstance(item, (int, float)):
                    raise ScenarioError(where, f"expected a non-dimensional number; got {item!r}")
                value = float(item)
            else:
                value = parse_quantity(item, dimension, where)
            if not np.isfinite(value):
                raise ScenarioError(where, "expected a finite value")
            out.append(value)
        return out

    def path_to(self, key: str) -> Path:
        """A file named relative to the scenario file."""
        value = self.string(key, kind="file")
        p = Path(value)
        return p if p.is_absolute() else self.base_dir / p

    def finish(self) -> None:
        """Refuse keys that nothing read (misspelt or unknown), suggesting the nearest known key."""
        unknown = [k for k in self.data if k not in self._read]
        if unknown:
            key = unknown[0]
            near = difflib.get_close_matches(str(key), sorted(self._read), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else f"; known keys: {', '.join(sorted(self._read))}"
            raise ScenarioError(self.sub(str(key)), f"unknown key{hint}")
