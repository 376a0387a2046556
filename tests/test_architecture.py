"""The package's shape: imports run one way (no cycle among modules) and no private name crosses modules.

Every import counts, at module level, inside a function (a lazy import hides a cycle, it does not remove it)
or under `if TYPE_CHECKING:` (a type-only import is still a dependency: the records that name a class of a
higher layer cannot be read, documented or checked without it).
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("shipsym", "ocp")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}


def _imports(tree: ast.AST):
    """Import statements anywhere in the module, `if TYPE_CHECKING:` blocks included."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    if node.level > 1:
        base = base[: -(node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _graph():
    modules = _modules()
    edges: dict[str, set[str]] = {m: set() for m in modules}
    private: list[str] = []
    for mod, path in modules.items():
        tree = ast.parse(path.read_text(), str(path))
        for node in _imports(tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name in modules:
                        edges[mod].add(alias.name)
                continue
            target = _resolve(mod, path.name == "__init__.py", node)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if sub in modules:
                    edges[mod].add(sub)
                elif target in modules:
                    edges[mod].add(target)
                    if alias.name.startswith("_") and not alias.name.startswith("__"):
                        private.append(f"{mod} imports {alias.name} from {target}")
    return edges, private


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan), or a module importing itself."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in edges[v]:
                found.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_type_only_imports_are_counted():
    tree = ast.parse("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .b import B\n"
                     "def f():\n    from .c import C\n")
    assert sorted(n.module for n in _imports(tree)) == ["b", "c", "typing"]


def test_the_vocabulary_imports_nothing_of_shipsym():
    """`shipsym/names.py` is the ground floor: every layer asks it for names, so it may import none of them."""
    tree = ast.parse((ROOT / "shipsym" / "names.py").read_text())
    imported = [n.module if isinstance(n, ast.ImportFrom) else a.name
                for n in _imports(tree) for a in (n.names if isinstance(n, ast.Import) else [n])]
    assert all(not (m or "").startswith("shipsym") for m in imported)
    assert all(n.level == 0 for n in _imports(tree) if isinstance(n, ast.ImportFrom))


def test_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_among_the_package_modules():
    edges, _ = _graph()
    assert sum(len(e) for e in edges.values()) > 50  # the graph was really read
    cycles = _cycles(edges)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_no_private_name_is_imported_from_another_module():
    _, private = _graph()
    assert not private, "\n".join(private)


def _readme_section(title: str) -> str:
    text = (ROOT / "README.md").read_text()
    start = text.index(f"## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


def test_layout_page_lists_every_module():
    """Every module file is named in the documentation's layout page (as `name.py`), every subpackage as
    `folder/`."""
    layout = (ROOT / "docs" / "developer" / "layout.md").read_text()
    missing = set()
    for path in _modules().values():
        rel = path.relative_to(ROOT)
        if rel.name == "__init__.py":
            if len(rel.parts) > 2 and f"`{rel.parts[-2]}/`" not in layout:
                missing.add(f"{rel.parts[-2]}/")
        elif f"`{rel.name}`" not in layout:
            missing.add(str(rel))
    assert not missing, "docs/developer/layout.md does not list: " + ", ".join(sorted(missing))


def test_readme_python_api_example_runs():
    """The README's Python API block, executed as it stands (from the repository root)."""
    import os

    block = _readme_section("Python API").split("```python\n", 1)[1].split("```", 1)[0]
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        namespace: dict = {}
        exec(compile(block, "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    res, model = namespace["res"], namespace["model"]
    assert res.t[-1] == 600.0 and res.p[model.parameters.index("rudder.area")] == 120.0
    assert namespace["psi"].shape == res.t.shape and "psi" in namespace["ds"]


def test_readme_own_ship_commands_run(tmp_path, capsys):
    """The README's three own-ship commands, as they stand (outputs moved to a temporary folder)."""
    import os
    import shlex

    from shipsym.cli import main

    block = _readme_section("Your own ship").split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [shlex.split(line.split("#")[0].replace("out/", f"{tmp_path}/")) for line in block.splitlines()]
    assert [c[:2] for c in commands] == [["shipsym", "vessel"], ["shipsym", "vessel"], ["shipsym", "run"]]
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        for command in commands:
            assert main(command[1:]) == 0, command
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "tactical diameter / Lpp        3.47 <=   5.00  pass" in out
    assert (tmp_path / "s175_turn.nc").is_file()


#: shipsym's domain packages, lowest first: each imports only packages before it (lazy imports included), along
#: the data path scenario records → the equations and the force-model contract → files and results → hydrodynamic
#: data → force models → solvers → the scenario loader → analyses → the towing tank → the studies → the commands
#: (the independent numpy ship of `verification/` reads the records and the quaternion gain); the top-level
#: modules (errors, parallel work, plug-ins, the CLI) sit beside them and may not close a cycle either
LAYERS = (
    "shipsym.scenario",
    "shipsym.core",
    "shipsym.verification",
    "shipsym.io",
    "shipsym.hydro",
    "shipsym.forces",
    "shipsym.estimate",
    "shipsym.solvers",
    "shipsym.loading",
    "shipsym.fmi",
    "shipsym.analysis",
    "shipsym.captive",
    "shipsym.studies",
    "shipsym.commands",
)


def _package_of(module: str) -> str:
    parts = module.split(".")
    if parts[0] == "ocp":
        return "ocp"
    if len(parts) >= 2 and (ROOT / "shipsym" / parts[1]).is_dir():
        return f"shipsym.{parts[1]}"
    return module  # a top-level module of shipsym


def test_packages_import_one_way_and_ocp_only_the_public_api():
    """Package-level imports, lazy ones included: nothing in shipsym imports ocp (it plugs in through entry
    points), ocp imports only shipsym's public API (`shipsym` and `shipsym.extend`), the domain packages import
    only the layers below them, and the packages form a DAG."""
    edges, _ = _graph()
    wrong = []
    packages: dict[str, set[str]] = {}
    for mod, targets in edges.items():
        src = _package_of(mod)
        for target in targets:
            dst = _package_of(target)
            if src == "ocp" and dst != "ocp" and target not in ("shipsym", "shipsym.extend"):
                wrong.append(f"{mod} imports {target}: ocp uses shipsym's public API only")
            if src != "ocp" and dst == "ocp":
                wrong.append(f"{mod} imports {target}: shipsym never imports ocp")
            if src in LAYERS and dst in LAYERS and LAYERS.index(dst) > LAYERS.index(src):
                wrong.append(f"{mod} imports {target}: {src} sits below {dst}")
            if src != dst:
                packages.setdefault(src, set()).add(dst)
    assert not wrong, "\n".join(sorted(wrong))
    nodes = set(packages) | {d for ds in packages.values() for d in ds}
    subpackages = {f"shipsym.{p.parent.name}" for p in (ROOT / "shipsym").glob("*/__init__.py")}
    assert subpackages == set(LAYERS), f"LAYERS does not list: {sorted(subpackages - set(LAYERS))}"
    assert _cycles({n: packages.get(n, set()) for n in nodes}) == []


#: the code that builds the model and may address it directly (the vocabulary's home builds the names)
MODEL_BUILDERS = ("shipsym/core/", "shipsym/forces/", "shipsym/names.py")
#: every other module of shipsym and ocp: each addresses the model by name (the ratchet stands at 0; the
#: independent numpy ship of verification/ names its own state layout once, as slices)
MODEL_USERS = tuple(sorted(str(p.relative_to(ROOT)) for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")
                           if not str(p.relative_to(ROOT)).startswith(MODEL_BUILDERS)))
#: file formats of shipsym's own whose keys happen to spell a model's name: the captive-test data's columns
#: ('rudder_normal_force'), the particulars file's keys ('rudder.area', a YAML path of that file)
FILE_FORMATS = ("shipsym/captive/measured.py", "shipsym/estimate/particulars.py")
#: variables that hold a state vector (or its rate) in the code that uses the model
STATE_VECTORS = {"s", "s0", "s_dot", "state", "states_0"}


def _model_names() -> set[str]:
    """Every parameter, output and state name of two committed ships (between them: the vessel, the MMG hull,
    Holtrop-Mennen, propeller, rudder, wind and sails, damping, hydrostatics)."""
    import shipsym

    names: set[str] = set()
    for stem in ("forced_heading_perfect_rudder", "kvlcc2_turning_35_stbd"):
        model = shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios" / f"{stem}.yaml"))
        names |= set(model.parameters.names) | {c.name for c in model.channels} | set(model.states)
        names |= set(model.state_names)
    return names


def _hand_built(tree: ast.AST, model_names: set[str]) -> list[tuple[int, str]]:
    """Literal indices of a state vector (s[7:13], s[2]; any slice bound at the layout's 7 or 13) and strings
    built by formatting that spell a model's parameter, output or state name (f"{prop}.speed", f"{f.name}_delta",
    f"vessel.cog[{i}]")."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript):
            parts = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
            literal = [p for p in parts if _literal_index(p)]
            held = node.value.id if isinstance(node.value, ast.Name) else getattr(node.value, "attr", "")
            layout = any(isinstance(p, ast.Slice) and any(isinstance(b, ast.Constant) and b.value in (7, 13)
                                                          for b in (p.lower, p.upper)) for p in parts)
            if literal and (held in STATE_VECTORS or layout):
                out.append((node.lineno, "a literal state index"))
        if isinstance(node, ast.JoinedStr) and any(isinstance(v, ast.FormattedValue) for v in node.values) \
                and any(isinstance(v, ast.Constant) for v in node.values):
            # a placeholder stands for one segment of a name (a model's name, a key, an index)
            pattern = re.compile("".join(re.escape(v.value) if isinstance(v, ast.Constant) else r"[\w-]+"
                                         for v in node.values) + r"\Z")
            spelled = next((name for name in model_names if pattern.match(name)), None)
            if spelled:
                out.append((node.lineno, f"a name built by formatting ({spelled!r})"))
    return out


def _literal_index(part: ast.AST) -> bool:
    if isinstance(part, ast.Slice):
        bounds = [b for b in (part.lower, part.upper) if b is not None]
        return bool(bounds) and all(isinstance(b, ast.Constant) and isinstance(b.value, int) for b in bounds)
    return isinstance(part, ast.Constant) and isinstance(part.value, int)


def test_the_model_is_addressed_by_name():
    """Code that uses the model addresses it through `model.states`, `model.controls`, `model.parameters` and
    the force models' own names (`rudder.parameter("area")`), never by literal state indices or by names built
    by formatting: renaming a force model or adding a state cannot break a study."""
    names = _model_names()
    found = []
    assert len(MODEL_USERS) > 80 and "shipsym/solvers/simulate.py" in MODEL_USERS
    for rel in MODEL_USERS:
        path = ROOT / rel
        found += [f"{rel}:{line}: {what}" for line, what in _hand_built(ast.parse(path.read_text()), names)]
    assert not found, "use model.states / model.controls / the force model's names instead:\n" + "\n".join(found)


def test_no_model_name_is_spelled_out():
    """Nor by a literal: a force model's or the forcing's parameter, output or state name written out
    ('rudder_delta', 'rudder.area', 'mu_psi', 'environment.water_density') breaks when a scenario names its
    rudder otherwise; the names come from `model.first_force(kind).output(key)`, `forcing_force_name`,
    `model.environment_parameter`. The captive-test data format's column names ('rudder_normal_force', a
    documented file format, `captive/measured.py`) are not model names."""
    from shipsym.captive.measured import COLUMNS

    generic = {n for n in _model_names() if "_" not in n and "." not in n}  # x, u, psi, …: the vessel's own
    owned = _model_names() - generic - {c.variable for c in COLUMNS.values()}
    found = []
    for rel in MODEL_USERS:
        if rel in FILE_FORMATS:
            continue
        found += [f"{rel}:{node.lineno}: {node.value!r}" for node in ast.walk(ast.parse((ROOT / rel).read_text()))
                  if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in owned]
    assert not found, "ask the model for these names:\n" + "\n".join(found)


def test_the_hand_built_finder_finds_both_kinds():
    tree = ast.parse('v = s[7:13]\nz = s[2]\nr = y[13:]\nname = f"{prop}.speed"\nok = f"{a} and {b}"\n'
                     'w = x[0:2]\nfile = f"{name}.nc"\ncog = f"vessel.cog[{i}]"\n')
    names = {"propeller.speed", "vessel.cog[0]", "rudder_delta"}
    assert [(line, what.split(" (")[0]) for line, what in _hand_built(tree, names)] == [
        (1, "a literal state index"), (2, "a literal state index"), (3, "a literal state index"),
        (4, "a name built by formatting"), (8, "a name built by formatting")]


def test_import_and_help_do_not_load_the_numerics():
    """`import shipsym` and `shipsym --help` load neither CasADi nor xarray nor pint (the door stays quick:
    `shipsym bench` times them against `import casadi`), and the solver names the help lists are the
    registry's."""
    import subprocess
    import sys

    from shipsym.solvers.names import SOLVER_NAMES
    from shipsym.solvers.registry import SOLVERS

    assert tuple(SOLVERS) == SOLVER_NAMES
    probe = ("import sys, runpy; sys.argv = ['shipsym', '--help']\n"
             "import shipsym\n"
             "try:\n    runpy.run_module('shipsym.cli', run_name='__main__')\nexcept SystemExit:\n    pass\n"
             "print(sorted(m for m in ('casadi', 'xarray', 'pint', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_the_public_api_is_written_out_as_the_lazy_table_exports_it():
    """`shipsym/__init__.py` names every export twice, for two readers: the lazy table (what `import shipsym`
    resolves on first use) and the explicit imports under TYPE_CHECKING (what IDEs, type checkers and Sphinx
    read); both give the same objects, and `__all__` lists exactly them."""
    import shipsym

    tree = ast.parse((ROOT / "shipsym" / "__init__.py").read_text())
    block = next(n for n in tree.body if isinstance(n, ast.If) and getattr(n.test, "id", "") == "TYPE_CHECKING")
    written = {}
    for node in block.body:
        module = _resolve("shipsym", True, node)
        for alias in node.names:
            written[alias.asname or alias.name] = (module, alias.name)
    errors = {n for n in dir(shipsym.errors) if n.endswith("Error")}
    assert set(written) | errors | {"__version__"} == set(shipsym.__all__)
    for name, (module, attr) in written.items():
        import importlib

        target = importlib.import_module(module)
        expected = getattr(target, attr) if hasattr(target, attr) else importlib.import_module(f"{module}.{attr}")
        assert getattr(shipsym, name) is expected, name


def test_every_command_is_a_module_and_extend_does_not_import_the_command_line():
    """The parser is assembled from `shipsym/commands/<name>.py` (each `register(sub)`), and the names an
    extension builds on do not come from `cli.py` (whose parser imports the extension's commands)."""
    from shipsym.cli import build_parser
    from shipsym.commands import COMMANDS

    assert sorted(COMMANDS) == sorted(p.stem for p in (ROOT / "shipsym" / "commands").glob("*.py")
                                      if p.stem not in ("__init__", "common"))
    sub = next(a for a in build_parser(plugins=False)._subparsers._group_actions if a.dest == "command")
    assert list(sub.choices) == list(COMMANDS)
    extend = (ROOT / "shipsym" / "extend.py").read_text()
    assert "shipsym.cli" not in extend
    assert len((ROOT / "shipsym" / "cli.py").read_text().splitlines()) < 200
