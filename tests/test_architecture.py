"""The package's shape: imports run one way (no cycle among modules) and no private name crosses modules.

Every import counts, at module level or inside a function (a lazy import hides a cycle, it does not remove
it); imports under `if TYPE_CHECKING:` are type annotations only and are left out.
"""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("shipsym", "ocp")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Import statements, skipping `if TYPE_CHECKING:` blocks."""
    stack = [tree]
    while stack:
        node = stack.pop()
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                stack.extend(child.orelse)
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                yield child
            stack.append(child)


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


def test_readme_layout_lists_every_module():
    """Every module file is named in the README's Layout (as `name.py`), every subpackage as `folder/`."""
    layout = _readme_section("Layout")
    missing = set()
    for path in _modules().values():
        rel = path.relative_to(ROOT)
        if rel.name == "__init__.py":
            if len(rel.parts) > 2 and f"`{rel.parts[-2]}/`" not in layout:
                missing.add(f"{rel.parts[-2]}/")
        elif f"`{rel.name}`" not in layout:
            missing.add(str(rel))
    assert not missing, "README Layout does not list: " + ", ".join(sorted(missing))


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


#: shipsym's domain packages, lowest first: each imports only packages before it (lazy imports included), along
#: the data path scenario records → the equations and the force-model contract → files and results → hydrodynamic
#: data → force models → solvers → the scenario loader → analyses → the towing tank → the studies (the independent
#: numpy ship of `verification/` reads the records and the quaternion gain); the top-level modules (errors,
#: parallel work, plug-ins, the CLI) sit beside them and may not close a cycle either
LAYERS = ("shipsym.scenario", "shipsym.core", "shipsym.verification", "shipsym.io", "shipsym.hydro", "shipsym.forces", "shipsym.solvers",
          "shipsym.loading", "shipsym.analysis", "shipsym.captive", "shipsym.studies")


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


#: code that uses the model addresses it through `model.states`, `model.controls` and `model.parameters`,
#: not by literal state slices (s[7:13]) or names built by formatting (f"{name}.speed", f"{name}_delta"); these
#: are the counts that remain per module (a ratchet: a module may only go down, a new one must be clean)
HAND_BUILT_BASELINE = {
    "shipsym/analysis/equilibrium.py": 20, "shipsym/analysis/manoeuvres.py": 2, "shipsym/analysis/polar.py": 7,
    "shipsym/analysis/stability.py": 8, "shipsym/analysis/trim.py": 5, "shipsym/captive/carriage.py": 1,
    "shipsym/captive/identify.py": 2, "shipsym/captive/run.py": 8, "shipsym/studies/bench.py": 2,
    "shipsym/studies/captive.py": 4, "shipsym/studies/common.py": 3, "shipsym/studies/figures.py": 2,
    "shipsym/studies/paper_calm.py": 3, "shipsym/studies/sensitivity.py": 2, "shipsym/studies/steady.py": 1,
    "shipsym/studies/validation.py": 2, "shipsym/io/plotting.py": 5, "ocp/cli.py": 1, "ocp/heading.py": 2,
}
#: the packages that use the model (core/ and forces/ build it and may address it directly)
MODEL_USERS = ("shipsym/analysis", "shipsym/captive", "shipsym/studies", "shipsym/io", "ocp")


def _hand_built(tree: ast.AST) -> list[tuple[int, str]]:
    """Literal slices touching the state layout's boundaries (3, 7, 13) and names built by formatting
    (a formatted value followed by '.name' or '_name')."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Slice):
            bounds = [b for b in (node.slice.lower, node.slice.upper) if b is not None]
            if bounds and all(isinstance(b, ast.Constant) and isinstance(b.value, int) for b in bounds) \
                    and any(b.value in (3, 7, 13) for b in bounds):
                out.append((node.lineno, "a literal state slice"))
        if isinstance(node, ast.JoinedStr):
            for a, b in zip(node.values, node.values[1:]):
                if isinstance(a, ast.FormattedValue) and isinstance(b, ast.Constant) and isinstance(b.value, str) \
                        and len(b.value) > 1 and b.value[0] in "._" and b.value[1].isalpha() and " " not in b.value:
                    out.append((node.lineno, f"a name built by formatting (…{b.value!r})"))
                    break
    return out


def test_the_model_is_addressed_by_name_and_hand_built_lookups_only_decrease():
    found = {}
    for pkg in MODEL_USERS:
        for path in sorted(ROOT.glob(f"{pkg}/**/*.py")):
            hits = _hand_built(ast.parse(path.read_text()))
            if hits:
                found[str(path.relative_to(ROOT))] = hits
    grown = [f"{name}: {len(hits)} (baseline {HAND_BUILT_BASELINE.get(name, 0)}): "
             + ", ".join(f"line {line} {what}" for line, what in hits[:5])
             for name, hits in found.items() if len(hits) > HAND_BUILT_BASELINE.get(name, 0)]
    assert not grown, "use model.states / model.controls instead:\n" + "\n".join(grown)
    assert sum(len(h) for h in found.values()) > 0  # the finder finds (lower the baseline as lookups go)


def test_the_hand_built_finder_finds_both_kinds():
    tree = ast.parse('v = s[7:13]\nname = f"{prop}.speed"\nok = f"{a} and {b}"\nw = x[0:2]\n')
    assert [what.split(" (")[0] for _, what in _hand_built(tree)] == ["a literal state slice",
                                                                       "a name built by formatting"]
