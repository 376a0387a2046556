"""Scenario and study files as text and parsed YAML, guarded: UTF-8 text only, duplicate keys, deep nesting and
alias bombs refused, a syntax error as one line, the line of every key for messages."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from ..names import key_path
from ..errors import ScenarioError


#: the most values a scenario may expand to (YAML aliases repeat whole subtrees: nine nested ones make 10^9)
MAX_YAML_VALUES = 200_000
#: the deepest nesting a scenario may have
MAX_YAML_DEPTH = 50


def _refuse_duplicate_keys(node: yaml.Node, path: str, seen_nodes: set[int] | None = None, depth: int = 0) -> None:
    """YAML silently keeps the last of two equal keys; a scenario must not (e.g. a DOF forced twice).
    A node shared through an alias is checked once; nesting deeper than MAX_YAML_DEPTH is refused."""
    seen_nodes = set() if seen_nodes is None else seen_nodes
    if id(node) in seen_nodes:
        return
    seen_nodes.add(id(node))
    if depth > MAX_YAML_DEPTH:
        raise ScenarioError(path or "<top>", f"nested more than {MAX_YAML_DEPTH} levels deep")
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            sub = key_path(path, key)
            if key in seen:
                raise ScenarioError(sub, f"given twice (line {key_node.start_mark.line + 1})")
            seen.add(key)
            _refuse_duplicate_keys(value_node, sub, seen_nodes, depth + 1)
    elif isinstance(node, yaml.SequenceNode):
        for k, item in enumerate(node.value):
            _refuse_duplicate_keys(item, f"{path}[{k}]", seen_nodes, depth + 1)


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    """How many values the node becomes once its aliases are expanded (each shared node counted by memo)."""
    if id(node) in memo:
        return memo[id(node)]
    memo[id(node)] = 1  # a recursive alias counts once
    if isinstance(node, yaml.MappingNode):
        size = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    elif isinstance(node, yaml.SequenceNode):
        size = 1 + sum(_expanded_size(v, memo) for v in node.value)
    else:
        size = 1
    memo[id(node)] = size
    return size


def read_text(path: Path, where: str = "") -> str:
    """A text file's contents; one that is not UTF-8 text is a one-line error naming the file."""
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(where, f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason})") from None
    except OSError as exc:
        raise ScenarioError(where, f"{path}: cannot be read ({exc.strerror})") from None


#: libyaml's parser where PyYAML has it (several times faster); an invalid file is read again by the Python
#: parser, whose messages the errors quote
FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(text: str, where: str = "") -> Any:
    """Parsed YAML, refusing duplicate keys, deep nesting and alias bombs; a syntax error is a one-line
    ScenarioError."""
    try:
        return _read_yaml(text, where, FAST_LOADER)
    except yaml.YAMLError:
        return _read_yaml(text, where, yaml.SafeLoader)


def _read_yaml(text: str, where: str, loader: type) -> Any:
    try:
        root = yaml.compose(text, Loader=loader)
        if root is not None:
            _refuse_duplicate_keys(root, "")
            size = _expanded_size(root, {})
            if size > MAX_YAML_VALUES:
                raise ScenarioError(where or "<top>", f"expands to {size:,} values (aliases repeating whole "
                                    f"subtrees?); a scenario has at most {MAX_YAML_VALUES:,}")
        return yaml.load(text, Loader=loader)
    except RecursionError:
        raise ScenarioError(where or "<top>", f"nested too deeply (at most {MAX_YAML_DEPTH} levels)") from None
    except yaml.YAMLError as exc:
        if loader is not yaml.SafeLoader:
            raise  # read again by the Python parser, for its message
        mark = getattr(exc, "problem_mark", None)
        line = f"line {mark.line + 1}" if mark else "<yaml>"
        raise ScenarioError(f"{where}: {line}" if where else line,
                            f"not valid YAML ({getattr(exc, 'problem', exc)})") from None


def key_lines(text: str) -> dict[str, int]:
    """{dotted YAML path: line number} of every mapping key of a YAML text (list items as [k])."""
    out: dict[str, int] = {}

    def walk(node, path: str) -> None:
        if isinstance(node, yaml.MappingNode):
            for key_node, value_node in node.value:
                sub = key_path(path, str(key_node.value))
                out.setdefault(sub, key_node.start_mark.line + 1)
                walk(value_node, sub)
        elif isinstance(node, yaml.SequenceNode):
            for k, item in enumerate(node.value):
                out.setdefault(f"{path}[{k}]", item.start_mark.line + 1)
                walk(item, f"{path}[{k}]")

    try:
        walk(yaml.compose(text, Loader=FAST_LOADER), "")
    except yaml.YAMLError:
        pass
    return out


def located_in_file(exc: ScenarioError, name: str, lines: dict[str, int]) -> ScenarioError:
    """An error at a YAML path of a file (a vessel or particulars file), named by the file and the key's line
    (`key_lines`); one already located is returned as it is."""
    if exc.path.startswith(f"{name}:"):
        return exc
    line = lines.get(exc.path) or lines.get(exc.path.rsplit(".", 1)[0])
    if line:
        return ScenarioError(f"{name}:{line}: {exc.path}", exc.message)
    return ScenarioError(f"{name}: {exc.path}" if exc.path else name, exc.message)


def path_argument(path: Any, what: str) -> Path:
    """A file path given to a public function (text or os.PathLike), else a one-line error."""
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise ScenarioError("", f"{what}: expected a file path; got {path!r}")
    return Path(path)
