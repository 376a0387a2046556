"""The documentation's reference pages generated from the code: each force model's page (its module's equations
and its key table), the scenario-file reference, the list of exported API names and the output variables of a
manoeuvre. They are committed (a clone shows them; `tests/test_reference_pages.py` checks them equal to
the code) and rewritten by the documentation build when the code changes."""
from __future__ import annotations

import inspect
from pathlib import Path

#: between these lines `docs/guide/force_models.md` lists every registered model (generated)
MODELS_BEGIN = "<!-- generated from the force-model registry: do not edit below -->"
MODELS_END = "<!-- end of the generated list -->"


def model_pages() -> dict[str, str]:
    """`guide/models/<kind>.md` for every registered force model: summary, equations and sources, keys."""
    from .forces.registry import REGISTRY
    from .scenario.keys import KeyTable, render_markdown

    pages = {}
    for kind, cls in REGISTRY.items():
        module = inspect.getmodule(cls)
        doc = inspect.getdoc(module) or ""
        text = [f"# `{kind}`", "", cls.KEYS.summary, "",
                f"Implemented by `{cls.__name__}` in `{module.__name__}`.", "", "## Equations and sources", "",
                "```text", doc, "```", "", "## Keys", "",
                "Given in the scenario's `forces:` entry or in the vessel file's `models." + kind + "` block "
                "(values with a dimension take units; the unit column is the SI unit inside).", "",
                render_markdown(KeyTable(cls.KEYS.title, cls.KEYS.entries), 3).split("\n", 2)[2]]
        pages[f"guide/models/{kind}.md"] = "\n".join(text) + "\n"
    return pages


def models_list() -> str:
    """The list of every registered force model with a link to its page, for `guide/force_models.md`."""
    from .forces.registry import REGISTRY

    lines = [MODELS_BEGIN, "", "Every model, with its page (equations, sources, keys):", ""]
    lines += [f"- [`{kind}`](models/{kind}.md): {' '.join(cls.KEYS.summary.split())}" for kind, cls in
              REGISTRY.items()]
    return "\n".join(lines + ["", MODELS_END])


def with_models_list(page: str) -> str:
    """`guide/force_models.md` with its generated list replaced by the current one (appended if it has none)."""
    if MODELS_BEGIN in page and MODELS_END in page:
        head, rest = page.split(MODELS_BEGIN, 1)
        tail = rest.split(MODELS_END, 1)[1]
        return head + models_list() + tail
    return page.rstrip("\n") + "\n\n" + models_list() + "\n"


def scenario_page() -> str:
    """`reference/scenario_file.md`: the keys the scenario reader enforces."""
    from .loading.reference import reference

    return "\n".join(["# Scenario-file reference", "",
                      "Generated from the code (`shipsym schema scenario --markdown`): the keys the scenario reader "
                      "reads, with their units, defaults and ranges. The vessel's keys are in the "
                      "[vessel-file reference](vessel_file.md), each force model's on its page of the user guide.",
                      "", reference("scenario", markdown=True)])


def api_page() -> str:
    """`reference/api.md`: the names `shipsym` exports, for autodoc."""
    import shipsym

    lines = ["# Python API", "", "The names `shipsym` exports: the contract (everything else may move). "
             "See [the Python API guide](../guide/python_api.md) for how they fit together.", "",
             "```{eval-rst}", ".. module:: shipsym", ""]
    for name in sorted(n for n in shipsym.__all__ if not n.startswith("_")):
        obj = getattr(shipsym, name)
        if isinstance(obj, type):
            lines += [f".. autoclass:: shipsym.{name}", ""]
        elif callable(obj):
            lines += [f".. autofunction:: shipsym.{name}", ""]
    return "\n".join(lines + ["```", ""])


def outputs_table(root: Path) -> str:
    """`reference/generated_outputs.md`: every variable of the KVLCC2 turning circle's result file."""
    from .core.model import ShipModel
    from .io.results import LONG_NAMES
    from .loading.scenario_file import load_scenario

    model = ShipModel(load_scenario(root / "scenarios" / "kvlcc2_turning_35_stbd.yaml"))
    rows = ["| variable | unit | meaning |", "| --- | --- | --- |"]
    rows += [f"| `{n}` | {u or '-'} | {LONG_NAMES.get(n, n)} |" for n, u in zip(model.state_names, model.state_units)]
    rows += [f"| `{ch.name}` | {ch.unit or '-'} | {ch.long_name} |" for ch in model.channels]
    return "\n".join(rows) + "\n"


def reference_pages(docs: Path) -> dict[str, str]:
    """Every generated page by its path under `docs` (the repository's `docs/` folder), as the code makes it."""
    root = docs.parent
    pages = {**model_pages(), "reference/scenario_file.md": scenario_page(), "reference/api.md": api_page(),
             "reference/generated_outputs.md": outputs_table(root)}
    pages["guide/force_models.md"] = with_models_list((docs / "guide" / "force_models.md").read_text())
    return pages


def write_reference_pages(docs: Path) -> list[Path]:
    """Rewrite the generated pages that differ from the code (and remove the pages of models no longer
    registered); returns the pages written."""
    written = []
    pages = reference_pages(docs)
    for rel, text in pages.items():
        page = docs / rel
        page.parent.mkdir(parents=True, exist_ok=True)
        if not page.exists() or page.read_text() != text:
            page.write_text(text)
            written.append(page)
    for old in (docs / "guide" / "models").glob("*.md"):
        if f"guide/models/{old.name}" not in pages:
            old.unlink()
    return written
