from __future__ import annotations

from pathlib import Path

import pytest

from shipsym.model import ShipModel
from shipsym.scenario import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def towed_box() -> ShipModel:
    return ShipModel(load_scenario(SCENARIOS / "towed_box.yaml"))


def scenario_with(name: str, edit) -> ShipModel:
    """A model of a committed scenario after `edit(text) -> text`."""
    path = SCENARIOS / name
    return ShipModel(parse_scenario(edit(path.read_text()), path))
