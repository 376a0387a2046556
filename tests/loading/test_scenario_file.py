"""Loading: frozen records, edits by YAML path, force-model dependencies in any order."""
import dataclasses

import numpy as np
import pytest

import shipsym
from shipsym.errors import ScenarioError
from shipsym.scenario.edit import edit_mapping

from ..conftest import SCENARIOS

TURN = SCENARIOS / "kvlcc2_turning_35_stbd.yaml"


def test_scenario_records_are_frozen():
    sc = shipsym.load_scenario(TURN)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.simulation.t_end = 5.0
    with pytest.raises(TypeError):
        sc.initial.velocity["u"] = 1.0
    with pytest.raises(ValueError):
        sc.vessel.cog[0] = 1.0
    assert sc.replace(name="other").name == "other" and sc.name == "kvlcc2_turning_35_stbd"


def test_a_built_model_cannot_be_changed():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "towed_box.yaml"))
    with pytest.raises(AttributeError):
        model.initial = None


def test_overrides_edit_the_parsed_mapping_by_yaml_path():
    sc = shipsym.load_scenario(TURN, overrides={"simulation.t_end": "100 s", "forces.rudder.area": "136.2 m^2",
                                                "initial.u": "10 kn"})
    assert sc.simulation.t_end == 100.0
    assert sc.force("rudder").inputs.geom["area"] == pytest.approx(136.2)
    assert sc.initial.velocity["u"] == pytest.approx(10 * 1852 / 3600)
    assert "with overrides" in sc.text  # what a result file records as its source


@pytest.mark.parametrize("path, words", [
    ("simulation.t_ned", "t_ned"),  # a new key, refused by the schema like a misspelt key of the file
    ("forces.ruder.area", "no single list item named 'ruder'"),
    ("forces[42].area", "no item 42"),
])
def test_an_override_of_a_missing_key_is_an_error_naming_it(path, words):
    with pytest.raises(ScenarioError, match=words) as err:
        shipsym.load_scenario(TURN, overrides={path: "1 s"})
    assert err.value.path.split(".")[0] in path


def test_edit_mapping_leaves_the_original_alone_and_refuses_absent_keys():
    data = {"a": {"b": 1}, "items": [{"name": "x", "v": 1}]}
    out = edit_mapping(data, {"a.b": 2, "items.x.v": 3})
    assert out == {"a": {"b": 2}, "items": [{"name": "x", "v": 3}]} and data["a"]["b"] == 1
    with pytest.raises(ScenarioError, match="not in the scenario"):
        edit_mapping(data, {"a.c": 2})
    assert edit_mapping(data, {"a.c": 2}, add=True)["a"] == {"b": 1, "c": 2}


def test_models_may_be_listed_before_the_models_they_read():
    """The rudder reads the propeller: listed first, it gives the same run."""
    text = TURN.read_text()
    sc = shipsym.load_scenario(TURN, overrides={"simulation.t_end": "60 s"})
    forces = shipsym.scenario.yamlfile.read_yaml(text)["forces"]
    reordered = [f for f in forces if f.get("model") == "rudder"] + [f for f in forces if f.get("model") != "rudder"]
    sc2 = shipsym.load_scenario(TURN, overrides={"simulation.t_end": "60 s", "forces": reordered})
    assert [f.kind for f in sc2.forces][0] == "rudder"
    a = shipsym.simulate(shipsym.ShipModel(sc), solver="dopri5", progress=False)
    b = shipsym.simulate(shipsym.ShipModel(sc2), solver="dopri5", progress=False)
    np.testing.assert_allclose(b["psi"], a["psi"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(b["rudder_Y_R"], a["rudder_Y_R"], rtol=1e-12)


def test_a_missing_dependency_is_a_one_line_error_at_load():
    forces = shipsym.scenario.yamlfile.read_yaml(TURN.read_text())["forces"]
    without = [f for f in forces if f.get("model") != "propeller"]
    with pytest.raises(ScenarioError, match=r"rudder needs a force model named 'propeller'") as err:
        shipsym.load_scenario(TURN, overrides={"forces": without})
    assert err.value.path.endswith(".propeller")


def test_radiation_replaces_the_vessel_added_mass_whatever_the_order():
    """The database's A(inf) replaces the vessel's heave/pitch added mass; critical damping (which reads the
    vessel's own added mass) is the same with radiation listed before or after it."""
    path = SCENARIOS / "oblique_towing.yaml"
    forces = shipsym.scenario.yamlfile.read_yaml(path.read_text())["forces"]
    rad = [f for f in forces if f.get("model") == "radiation"]
    rest = [f for f in forces if f.get("model") != "radiation"]
    a = shipsym.ShipModel(shipsym.load_scenario(path))
    b = shipsym.ShipModel(shipsym.load_scenario(path, overrides={"forces": rad + rest}))
    pa, pb = a.parameter_values(), b.parameter_values()
    for name in a.parameters.names:
        if name.startswith(("linear_damping.", "vessel.added_mass")):
            assert pb[b.parameters.index(name)] == pa[a.parameters.index(name)], name
    assert not any(n.startswith("vessel.added_mass[2,2]") for n in a.parameters.names)  # replaced: not a parameter
