"""The model's declared interface: controls as parameters, and the state vector by name."""
from __future__ import annotations

import numpy as np
import pytest

import shipsym
from shipsym.errors import ShipsymError

from ..conftest import DATA, SCENARIOS


@pytest.fixture(scope="module")
def sailing() -> shipsym.ShipModel:
    return shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml"))


def test_controls_are_the_declared_inputs_that_are_parameters(sailing):
    names = [c.name for c in sailing.controls]
    assert names == ["propeller.speed", "rudder.command_angle", "wind.speed", "wind.direction"]
    for c in sailing.controls:
        assert sailing.parameters.names[c.index] == c.name and c.unit == sailing.parameters.units[c.index]
    assert sailing.control("rudder", "command_angle").unit == "rad"
    assert sailing.control("rudder", "command_rate") is None  # only the rate actuator has it
    # a tabulated command is no parameter, hence no control
    table = shipsym.ShipModel(
        shipsym.load_scenario(
            SCENARIOS / "forced_heading_free.yaml",
            overrides={
                "forces.rudder.command": {
                    "type": "table",
                    "angle": {"file": str(DATA / "psi_table.csv"), "value_unit": "deg"},
                }
            },
        )
    )
    assert table.control("rudder", "command_angle") is None
    assert [c.name for c in table.controls] == ["propeller.speed", "wind.speed", "wind.direction"]


def test_state_blocks_name_the_state_vector(sailing):
    s = sailing.states
    assert (s.position.indices, s.attitude.indices, s.velocity.indices) == (slice(0, 3), slice(3, 7), slice(7, 13))
    assert s["rudder.delta"].index == 13 == s.of("rudder", "delta").index
    assert s["rudder.delta"].units == ("rad",) and s.of("rudder", "nothing") is None
    assert list(s) == ["position", "attitude", "velocity", "rudder.delta"]
    # the blocks cover the state vector once, in order
    covered = np.concatenate([np.arange(b.indices.start, b.indices.stop) for b in s.values()])
    np.testing.assert_array_equal(covered, np.arange(sailing.n_states))
    with pytest.raises(ShipsymError, match="no state 'rudder.angle'"):
        s["rudder.angle"]
    with pytest.raises(ValueError, match="has 6 entries"):
        s.velocity.index
