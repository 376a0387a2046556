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


def _shipped_scenarios():
    import yaml

    for path in sorted(SCENARIOS.glob("*.yaml")):
        if "vessel" in yaml.safe_load(path.read_text()):  # not a study file (captive, polar, OCP, sweep)
            yield path


@pytest.mark.parametrize("path", list(_shipped_scenarios()), ids=lambda p: p.stem)
def test_every_output_channel_of_a_shipped_scenario_has_its_own_name(path):
    """The windage model declared windage_X ... windage_N twice: res["windage_N"] gave the moment about G, the
    result file the one about the midship. Now a duplicate is an error at build, and none is left."""
    model = shipsym.ShipModel(shipsym.load_scenario(path))
    names = [c.name for c in model.channels]
    assert len(names) == len(set(names))
    # an output of a state's name (a servo rudder's angle) is that state, exactly
    p = model.parameter_values()
    s = model.initial_state(p) + 0.01 * np.arange(model.n_states)
    y = model.outputs(1.0, s, p).full().ravel()
    for name in set(names) & set(model.state_names):
        assert y[model.channel_index(name)] == s[model.state_names.index(name)], name


def test_a_channel_declared_twice_is_refused_at_build():
    from shipsym.core.model import Channel, refuse_duplicate_channels
    from shipsym.errors import ScenarioError

    with pytest.raises(ScenarioError, match="two output channels are named 'windage_N'"):
        refuse_duplicate_channels([Channel("windage_N", "N*m", "at G"), Channel("windage_N", "N*m", "at midship")])
