"""The committed reference pages are the ones the code generates (a clone shows them; the documentation build
rewrites them when the code changes): a changed key table, model or output that is not regenerated fails here."""
from __future__ import annotations

from pathlib import Path

import pytest

from shipsym.forces.registry import REGISTRY
from shipsym.reference_pages import reference_pages

DOCS = Path(__file__).resolve().parents[1] / "docs"
PAGES = reference_pages(DOCS)


@pytest.mark.parametrize("page", sorted(PAGES))
def test_the_committed_page_is_the_generated_one(page):
    assert (DOCS / page).read_text() == PAGES[page], "regenerate: python -c 'from pathlib import Path; " \
        "from shipsym.reference_pages import write_reference_pages; write_reference_pages(Path(\"docs\"))'"


def test_every_model_has_a_page_and_a_line_in_the_force_models_guide():
    guide = (DOCS / "guide" / "force_models.md").read_text()
    for kind in REGISTRY:
        assert (DOCS / "guide" / "models" / f"{kind}.md").is_file(), kind
        assert f"[`{kind}`](models/{kind}.md)" in guide, kind
    assert len(REGISTRY) > 6
