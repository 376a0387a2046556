from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shipsym.core.model import ShipModel
from shipsym.scenario.load import load_edited, load_scenario

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def towed_box() -> ShipModel:
    return ShipModel(load_scenario(SCENARIOS / "towed_box.yaml"))


def edited_scenario(name: str, set: dict | None = None, add: dict | None = None, remove: tuple[str, ...] = ()):
    """A committed scenario with its parsed mapping edited by YAML path: `set` replaces values whose keys must
    exist, `add` puts new keys into existing mappings, `remove` deletes keys that must exist."""
    return load_edited(SCENARIOS / name, set, add, remove)


def scenario_with(name: str, set: dict | None = None, add: dict | None = None, remove: tuple[str, ...] = ()) -> ShipModel:
    """The model of a committed scenario edited by `edited_scenario`."""
    return ShipModel(edited_scenario(name, set, add, remove))


def study_file(tmp: Path, name: str, *, replace: dict | None = None, update: dict | None = None,
               ship_add: dict | None = None, to: str = "study.yaml") -> Path:
    """A committed polar or captive-test file written to tmp: its ship path made absolute, top-level blocks
    replaced (`replace`) or merged into (`update`), `ship_add` the ship's `add:` edits."""
    import yaml

    from shipsym.scenario.load import read_yaml

    data = read_yaml((SCENARIOS / name).read_text())
    data["ship"]["file"] = str(SCENARIOS / data["ship"]["file"])
    if ship_add is not None:
        data["ship"]["add"] = ship_add
    for key, value in (update or {}).items():
        data[key].update(value)
    data.update(replace or {})
    path = tmp / to
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def damped_oscillator(t, x0, m, b, k):
    """Free decay of m x'' + b x' + k x = 0 from x(0) = x0, x'(0) = 0 (underdamped)."""
    wn = np.sqrt(k / m)
    zeta = b / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * wn * t) * (x0 * np.cos(wd * t) + zeta * wn * x0 / wd * np.sin(wd * t))


@pytest.fixture(scope="session", autouse=True)
def _no_build_left_running():
    """Optimised builds started in the background finish before the session ends (none is left running)."""
    yield
    from shipsym.solvers.compiled import wait_for_background_builds

    wait_for_background_builds()
