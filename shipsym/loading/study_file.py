"""Study files (OCP, polar, captive tests) that name a ship scenario and edit it by YAML path."""
from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

from ..names import key_path
from ..errors import ScenarioError
from ..scenario.schema import Node
from ..scenario.spec import Scenario
from ..scenario.yamlfile import path_argument, read_text, read_yaml
from .scenario_file import load_edited


def open_study_file(path: str | Path, what: str) -> tuple[str, Node, str]:
    """(text, top node, name) of a study file (OCP, polar, captive tests) that names a ship scenario: read with
    the guards of scenario files, its `name` (default the file's stem) and `description` taken."""
    path = path_argument(path, f"a {what} file")
    if not path.is_file():
        raise ScenarioError("", f"no such {what} file: {path}")
    text = read_text(path)
    top = Node(read_yaml(text), "", path.parent)
    name = top.string("name", path.stem)
    top.string("description", "")
    return text, top, name


def load_ship(top: Node, key: str = "ship", overridden: Mapping[str, str] | None = None) -> Scenario:
    """The ship scenario a study file names: `ship: {file: …, set: {…}, add: {…}}` (edits by YAML path, as
    `load_edited`), the file relative to the study file.

    `overridden`: {pattern of YAML paths (fnmatch, e.g. 'forces.*.command*'): what the study sets there
    instead}: an edit there would change nothing and is refused with that reason; so is a key both set and
    added."""
    import fnmatch

    node = top.node(key)
    ship_file = node.path_to("file")
    if not ship_file.is_file():
        raise ScenarioError(node.sub("file"), f"no such scenario file: {ship_file}")
    edits = {k: node.raw(k, {}) or {} for k in ("set", "add")}
    for k, v in edits.items():
        if not isinstance(v, dict):
            raise ScenarioError(node.sub(k), "expected a mapping of YAML paths to values")
        for path in v:
            if not isinstance(path, str):
                raise ScenarioError(node.sub(k), f"expected YAML paths (text) as keys; got {path!r}")
            for pattern, reason in (overridden or {}).items():
                if fnmatch.fnmatchcase(path, pattern):
                    raise ScenarioError(key_path(node.sub(k), path), f"this edit would change nothing: {reason}")
    both = sorted(set(edits["set"]) & set(edits["add"]))
    if both:
        raise ScenarioError(node.sub("add"), f"{', '.join(both)}: both set and added; give each key once")
    node.finish()
    try:
        return load_edited(ship_file, edits["set"], edits["add"])
    except ScenarioError as exc:
        raise _edit_error(exc, node, edits, ship_file) from None


def _edit_error(exc: ScenarioError, node: Node, edits: dict[str, dict], ship_file: Path) -> ScenarioError:
    """An error of an edited ship scenario, named at the study file's edit that caused it (`ship.add.forces.
    rudder.area`) when one did, else in the ship's file."""
    if exc.path.startswith(("ship", ship_file.name)):
        return exc
    for kind, paths in edits.items():
        for path in paths:
            first, last = re.split(r"[.\[]", path, maxsplit=1)[0], path.rsplit(".", 1)[-1]
            if exc.path.split(".")[0].split("[")[0] == first and (exc.path.endswith(f".{last}") or exc.path == path):
                return ScenarioError(key_path(node.sub(kind), path), exc.message)
    return ScenarioError(f"{ship_file.name}: {exc.path}", exc.message)
