"""`model.parameters`: a read-only mapping of names to records (unit, default, range, the key path it came from),
the units taken from the force models' declared keys."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import pytest

import shipsym
from shipsym.core.force_model import Scope, rigid_body_unit
from shipsym.core.parameters import Parameters
from shipsym.errors import ParameterError
from shipsym.forces.rudder import Rudder
from shipsym.scenario.keys import UndeclaredKey
from shipsym.scenario.units import registry, same_unit

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def turning():
    return shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios" / "kvlcc2_turning_35_stbd.yaml"))


def test_a_parameter_is_a_record_by_name(turning):
    area = turning.parameters["rudder.area"]
    assert area.unit == "m^2" and area.default == 112.5 and area.admissible == {"positive": True}
    assert area.source == "kvlcc2.yaml:75: models.rudder.area"  # from the vessel file the scenario includes
    assert turning.parameter_values()[area.index] == 112.5 and area.index == turning.parameters.index("rudder.area")
    speed = turning.parameters["propeller.speed"]
    assert (speed.unit, speed.source) == ("rad/s", "forces[4].speed")  # given in the scenario itself
    assert turning.parameters["rudder.lpp"].source == "vessel.particulars.lpp"
    assert turning.parameters["numerics.quaternion_gain"].source == "simulation.quaternion_gain"
    assert turning.parameters["vessel.cog[0]"].source == "vessel.centre_of_gravity"
    assert turning.parameters["linear_damping.B[3,3]"].source == "forces[2] (derived)"  # from critical fractions


def test_the_mapping_is_read_only_and_refuses_unknown_names(turning):
    table = turning.parameters
    assert list(table) == list(table.names) and len(table) == table.size and "rudder.area" in table
    assert table.get("rudder.aera") is None
    with pytest.raises(ParameterError, match="did you mean rudder.area"):
        table["rudder.aera"]
    with pytest.raises(TypeError):
        table["rudder.area"] = 1.0  # type: ignore[index]


def test_every_unit_is_one_pint_reads_and_matrices_carry_theirs(turning):
    for record in turning.parameters.values():
        registry().Quantity(1.0, record.unit or "dimensionless")  # raises on a unit pint cannot read
    assert turning.parameters["vessel.added_mass[2,2]"].unit == "kg"
    assert turning.parameters["vessel.added_mass[3,3]"].unit == "kg*m^2"
    assert same_unit(turning.parameters["linear_damping.B[3,3]"].unit, "N*m*s")  # K = -B p: N*m per rad/s
    assert same_unit(rigid_body_unit("kg/m", column_power=2)(0, 4), "N*s^2")  # X = -B |q| q: N per (rad/s)^2


def test_a_forced_dof_s_motion_carries_the_dof_s_unit(towed_box):
    rate = towed_box.parameters["forcing.x.rate"]
    assert (rate.unit, rate.source) == ("m/s", "forcing.dofs.x.rate")


def test_a_build_in_another_unit_than_its_declared_key_is_a_defect():
    """The key table drives the build: a parameter named after a declared key takes the key's unit; a build that
    registers it in another unit fails on its first build (here the autopilot's integral gain, once ''), and
    gives the declared unit when it names none."""
    params = Parameters()
    scope = Scope(params, "rudder", keys=Rudder.KEYS)
    assert scope.unit("command_ki", None) == "1/s" and scope.unit("command_kd", None) == "s"
    assert scope.unit("area", "m**2") == "m^2"
    with pytest.raises(UndeclaredKey, match="rudder.area: built in 'm', but its key is declared in 'm\\^2'"):
        scope.scalar("area", 112.5, "m")
    assert isinstance(scope.scalar("span", 15.8), ca.SX) and params.units == ["m"]


def test_an_item_of_a_list_is_the_source_of_its_parameters():
    """A sail's area and x, y, z come from its item of the `sails` list; the K_T polynomial's from its list."""
    model = shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios" / "forced_heading_perfect_rudder.yaml"))
    sources = {n: model.parameters[n].source for n in ("sails.sail2.area", "sails.sail2.position[2]",
                                                       "propeller.kt1")}
    assert sources["sails.sail2.area"].endswith("models.sails.sails[1].area")
    assert sources["sails.sail2.position[2]"].endswith("models.sails.sails[1].z")
    assert sources["propeller.kt1"].endswith("models.propeller.kt_quadratic[1]")
    assert model.parameters["sails.sail2.position[2]"].unit == "m"
