"""Sphinx configuration of the shipsym documentation (`python -m sphinx -W -b html docs docs/_build/html`).

The force-model pages, the scenario-file reference, the API list and the output table are generated from the
code (`shipsym/reference_pages.py`), committed, and rewritten at each build when the code changed; the
gallery runs `scenarios/examples/*.py` and shows the figures they make.
"""
from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))

from shipsym.version import __version__  # noqa: E402

project = "shipsym"
author = "the shipsym developers"
copyright = "2026, the shipsym developers"
release = __version__
version = ".".join(__version__.split(".")[:2])

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "sphinxarg.ext",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip",
                    "auto_examples/*.json", "**/*.md5", "auto_examples/*.codeobj.json"]
myst_heading_anchors = 3
suppress_warnings = [
    "myst.header",  # the report's and the pages' section levels follow the Markdown files
    "config.cache",  # the gallery's figure scraper is a function: the configuration is not cached
    "myst.domains",  # sphinx-argparse's domain has no any-reference resolver (MyST asks every domain)
]
html_theme = "furo"
html_title = f"shipsym {release}"
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the signatures' annotations name internal types; the text says what they are
numpydoc_show_class_members = False  # the API page lists the exported names themselves
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False


NUMPYDOC_SECTIONS = ("Parameters", "Returns", "Attributes", "Raises", "Notes", "Warns")


def _literal_docstring(app, what, name, obj, options, lines) -> None:
    """The exported names' docstrings are numpydoc; any other one (a method's, written as plain text with
    ASCII equations such as |v'|) is shown as written rather than parsed as reStructuredText."""
    numpydoc = any(line.strip() in NUMPYDOC_SECTIONS and k + 1 < len(lines) and set(lines[k + 1].strip()) == {"-"}
                   for k, line in enumerate(lines))
    plain = not any(c in "".join(lines) for c in "|*")
    if lines and not numpydoc and not plain:
        lines[:] = ["::", ""] + ["    " + line for line in lines] + [""]


# --- pages generated from the code (committed; tests/test_reference_pages.py checks them) ---------------

from shipsym.reference_pages import write_reference_pages  # noqa: E402

write_reference_pages(DOCS)


# --- the gallery: figures are `Figure` objects the examples keep (no pyplot, no backend switch) --------------

def _figure_scraper(block, block_vars, gallery_conf):
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen = _SEEN.setdefault(block_vars["src_file"], set())
    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and id(value) not in seen:
            seen.add(id(value))
            path = next(block_vars["image_path_iterator"])
            value.tight_layout()
            value.savefig(path, dpi=96)
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


_SEEN: dict[str, set[int]] = {}

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "scenarios" / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py",
    "image_scrapers": (_figure_scraper,),
    "abort_on_example_error": True,
    "download_all_examples": False,
    "show_memory": False,
    "reset_modules": (),
}


def setup(app) -> None:
    app.connect("autodoc-process-docstring", _literal_docstring, priority=100)  # before numpydoc's
