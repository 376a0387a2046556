"""What each key of a scenario or vessel file means: the declared tables that `shipsym schema` prints.

A force model (or the vessel record) declares its keys in a `KeyTable`: per key its meaning, the dimension
its value is read in (a value with a unit, SI inside), whether it is required, its default and why, and its
admissible range. A `Node` reading a mapping with a table refuses to read a key the table does not declare,
and checks that what the reader asks (dimension, default, range) is what the table says: the reference
cannot drift from the code.
"""
from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..names import key_path
from .units import DIMENSIONS

#: the SI unit of a value read with a dimension, as the reference prints it
def si_unit(dimension: str | None) -> str:
    if dimension is None:
        return "-"
    return DIMENSIONS[dimension][1].replace("**", "^")


#: kinds whose dimension follows the DOF they belong to (x, y, z: lengths; phi, theta, psi: angles)
DOF_KINDS = {"dof_value": ("length", "angle"), "dof_rate": ("speed", "angular_speed"),
             "dof_acceleration": ("acceleration", "angular_acceleration")}
DOF_UNITS = {"dof_value": "m or rad", "dof_rate": "m/s or rad/s", "dof_acceleration": "m/s^2 or rad/s^2"}


class UndeclaredKey(RuntimeError):
    """A reader asked for a key its table does not declare, or read it otherwise than declared: a defect of
    the code (its reference would be wrong), not of the user's file."""


@dataclass(frozen=True)
class Key:
    """One key of a mapping."""

    meaning: str  #: one line: what the value is
    #: what the value is read as: a dimension of `units.DIMENSIONS` (a value with a unit), "number",
    #: "integer", "boolean", "string", "list", "mapping", "signal" (a value or a time table) or "file"
    kind: str = "number"
    required: bool = True
    default: Any = None  #: the value (SI) taken when the key is not given (None: absent means "not used")
    why_default: str = ""  #: why that default (required for a key that has one other than None)
    positive: bool = False
    nonnegative: bool = False
    between: tuple[float, float] | None = None
    choices: tuple[str, ...] | None = None
    #: the keys of a nested mapping (or of each mapping of a list)
    keys: "KeyTable | None" = None
    #: a default that depends on the vessel (Froude-scaled, or another key's value): not compared at read time
    default_varies: bool = False
    #: when the key is needed, if that depends on other keys ("one of diagonal or matrix_si", "required with
    #: kt_model: wageningen"): then neither required-ness nor the default is compared at read time
    condition: str = ""

    @property
    def dimension(self) -> str | None:
        return self.kind if self.kind in DIMENSIONS else None

    @property
    def unit(self) -> str:
        if self.kind in DOF_UNITS:
            return DOF_UNITS[self.kind]
        if self.kind in DIMENSIONS:
            return si_unit(self.kind)
        return "-" if self.kind in ("number", "integer") else ""

    def admissible(self) -> str:
        """The admissible range in words ('> 0', '[0, 0.99]', 'one of mmg, none'), or ''."""
        parts = []
        if self.positive:
            parts.append("> 0")
        if self.nonnegative:
            parts.append(">= 0")
        if self.between is not None:
            parts.append(f"[{self.between[0]:g}, {self.between[1]:g}]")
        if self.kind == "integer":
            parts.append("integer")
        if self.choices:
            parts.append("one of " + ", ".join(self.choices))
        return ", ".join(parts)

    def default_text(self) -> str:
        if self.condition:
            return self.condition + (f"; {self._default_value()}" if self.default is not None else "")
        if self.required:
            return "required"
        if self.default is None:
            return f"optional (absent: {self.why_default or 'not used'})"
        return self._default_value()

    def _default_value(self) -> str:
        if self.default_varies and self.why_default:
            return f"default: {self.why_default}"
        value = self.default
        if isinstance(value, bool):
            text = str(value).lower()
        elif value == "":
            text = '""'
        else:
            text = f"{value:g}" if isinstance(value, float) else str(value)
        unit = self.unit if self.unit not in ("", "-") else ""
        return f"default {text}{(' ' + unit) if unit else ''}"


@dataclass(frozen=True)
class KeyTable(Mapping[str, Key]):
    """The declared keys of one mapping, in reading order."""

    title: str
    entries: Mapping[str, Key] = field(default_factory=dict)
    #: one paragraph shown above the table (where the keys are given, what the model computes)
    summary: str = ""

    def __getitem__(self, key: str) -> Key:
        return self.entries[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.entries)

    def __len__(self) -> int:
        return len(self.entries)

    def __hash__(self) -> int:
        return hash(self.title)

    def problems(self, path: str = "") -> list[str]:
        """What the table lacks (a meaning, the reason of a default), as lines naming the key."""
        out = []
        for name, key in self.entries.items():
            where = key_path(f"{path}{self.title}", name)
            if not key.meaning.strip():
                out.append(f"{where}: no meaning")
            if not key.required and key.default is not None and not key.why_default.strip():
                out.append(f"{where}: a default ({key.default!r}) without its reason")
            if key.keys is not None:
                out.extend(key.keys.problems(f"{where} > "))
        return out

    def check_read(self, key: str, path: str, *, kind: str, required: bool, default: Any = None,
                   positive: bool = False, nonnegative: bool = False,
                   between: tuple[float, float] | None = None, choices: tuple[str, ...] | None = None) -> Key:
        """The declared key, after checking that a reader reads it as declared (else UndeclaredKey)."""
        if key not in self.entries:
            raise UndeclaredKey(f"{path}: the reader of {self.title!r} reads key {key!r}, which its key table does "
                                "not declare (add it, with its meaning, to the table)")
        k = self.entries[key]
        asked = {"kind": kind, "required": required, "positive": positive, "nonnegative": nonnegative,
                 "between": between, "choices": choices}
        declared = {"kind": k.kind, "required": k.required, "positive": k.positive, "nonnegative": k.nonnegative,
                    "between": k.between, "choices": k.choices}
        if k.kind == "integer" and kind == "number":
            asked["kind"] = "integer"
        if k.kind in DOF_KINDS and kind in DOF_KINDS[k.kind]:
            asked["kind"] = k.kind  # a length or an angle, by the DOF
        if k.kind == "signal" and (kind in DIMENSIONS or kind == "mapping"):
            asked["kind"] = "signal"  # a value with a unit, or a {file: …} time table
            asked["nonnegative"] = declared["nonnegative"]
        if kind == "raw":  # read without a type (a matrix, a switch of several types): only its presence
            asked, declared = {}, {}
        if k.condition or kind in ("mapping", "list"):  # read after `has()`: a branch of the reader
            asked.pop("required", None)
            declared.pop("required", None)
        wrong = [name for name in asked if asked[name] != declared[name]]
        if not required and not k.required and not k.default_varies and not k.condition \
                and kind not in ("raw", "mapping", "list", "grid") and _differs(default, k.default):
            wrong.append("default")
        if wrong:
            detail = ", ".join(f"{w}: read {asked.get(w, default)!r}, declared {declared.get(w, k.default)!r}"
                               for w in wrong)
            raise UndeclaredKey(f"{path}: key {key!r} of {self.title!r} is read otherwise than declared ({detail})")
        return k


def _differs(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(float(a) - float(b)) > 1e-12 * max(1.0, abs(float(b)))
    return a != b


def table(title: str, summary: str = "", **entries: Key) -> KeyTable:
    """A key table from keyword entries (the keys' names)."""
    return KeyTable(title, dict(entries), summary)


def merged(title: str, *tables: KeyTable, summary: str = "") -> KeyTable:
    """One table holding the keys of several (the variants of a `type:` switch, for reading)."""
    entries: dict[str, Key] = {}
    for t in tables:
        entries.update(t.entries)
    return KeyTable(title, entries, summary)


def render_text(t: KeyTable, indent: str = "") -> str:
    """The table as plain text, nested tables indented below their key."""
    lines = [f"{indent}{t.title}"]
    if t.summary and not indent:
        lines.append(f"{indent}  {t.summary}")
    width = max((len(n) for n in t), default=0)
    for name, k in t.items():
        unit = f" [{k.unit}]" if k.unit else ""
        rng = k.admissible()
        lines.append(f"{indent}  {name:<{width}}  {k.meaning}{unit}; {k.default_text()}"
                     + (f"; {rng}" if rng else ""))
        if k.why_default and k.default is not None and not k.default_varies:
            lines.append(f"{indent}  {'':<{width}}    (default: {k.why_default})")
        if k.keys is not None:
            lines.append(render_text(k.keys, indent + "    "))
    return "\n".join(lines)


def render_markdown(t: KeyTable, level: int = 3) -> str:
    """The table as Markdown: a heading, the summary and one row per key; nested tables follow."""
    out = [f"{'#' * level} `{t.title}`", ""]
    if t.summary:
        out += [t.summary, ""]
    out += ["| key | meaning | unit | required / default | admissible |", "|---|---|---|---|---|"]
    nested = []
    for name, k in t.items():
        default = k.default_text() + (f" ({k.why_default})" if k.why_default and k.default is not None
                                      and not k.default_varies else "")
        out.append(f"| `{name}` | {k.meaning} | {k.unit or ''} | {default} | {k.admissible()} |")
        if k.keys is not None:
            nested.append(k.keys)
    for sub in nested:
        out += ["", render_markdown(sub, level + 1)]
    return "\n".join(out)


def point(title: str, meaning: str, required: bool = False) -> Key:
    """A point {x, y, z} (body axes from O_b unless said otherwise), each coordinate defaulting to 0."""
    why = "" if required else "the body origin's coordinate"
    return Key(meaning, "mapping", required=False, why_default="the body origin O_b", keys=table(
        title, **{c: Key(f"{c} coordinate", "length", required=required, default=None if required else 0.0,
                         why_default=why) for c in ("x", "y", "z")}))
