"""Rudder commands (autopilot, table) and a tabulated propeller speed."""
import numpy as np

from shipsym.core.model import ShipModel
from shipsym.io.results import simulation_dataset
from shipsym.loading.scenario_file import load_scenario
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS, scenario_with


def _with_rudder(command: dict):
    return scenario_with("forced_heading_free.yaml", set={"forces.rudder.command": command})


def test_pid_autopilot_holds_the_heading_in_the_wind_where_the_free_ship_turns_away():
    free = simulation_dataset(
        simulate(ShipModel(load_scenario(SCENARIOS / "forced_heading_free.yaml")), t_end=600.0, progress=False)
    )
    auto = simulation_dataset(
        simulate(
            _with_rudder({"type": "autopilot", "heading": "0 deg", "kp": 3.0, "ki": "0.01 1/s", "kd": "20 s"}),
            t_end=600.0,
            progress=False,
        )
    )
    assert abs(np.degrees(free.psi[-1])) > 20
    late = auto.sel(time=slice(400, 600))
    assert np.degrees(np.abs(late.psi).max()) < 0.5
    # it needs starboard-side force at the stern: a steady rudder angle within the limits
    assert 0 < abs(np.degrees(float(late.rudder_delta.mean()))) < 35


def test_tabulated_rudder_and_propeller_speed(tmp_path):
    (tmp_path / "delta.csv").write_text("time,delta\n0,0\n50,0\n60,10\n500,10\n")
    (tmp_path / "rpm.csv").write_text("time,rpm\n0,99\n100,99\n200,60\n500,60\n")
    model = scenario_with("forced_heading_free.yaml", set={
        "forces.rudder.command": {"type": "table", "angle": {"file": f"{tmp_path}/delta.csv", "value_unit": "deg"}},
        "forces.propeller.speed": {"file": f"{tmp_path}/rpm.csv", "value_unit": "rpm"}})
    # the tables' times are the kinks where the adaptive solver stops and restarts
    assert {0.0, 50.0, 60.0, 100.0, 200.0, 500.0} == set(model.breakpoints(model.parameter_values()).full().ravel())
    ds = simulation_dataset(simulate(model, t_end=400.0, progress=False))
    adaptive = simulation_dataset(simulate(model, t_end=400.0, solver="dopri5", progress=False))
    np.testing.assert_allclose(adaptive.psi, ds.psi, rtol=0, atol=1e-6)
    np.testing.assert_allclose(adaptive.u, ds.u, rtol=0, atol=1e-6)
    assert abs(float(ds.propeller_rps.sel(time=50)) * 60 - 99) < 1e-6
    assert abs(float(ds.propeller_rps.sel(time=300)) * 60 - 60) < 1e-6
    np.testing.assert_allclose(np.degrees(float(ds.rudder_delta_command.sel(time=300))), 10, atol=1e-6)
    # the actuator follows the ramp (1 deg/s, below its 2.34 deg/s limit) and has settled long after
    assert abs(float(ds.rudder_delta.sel(time=300)) - float(ds.rudder_delta_command.sel(time=300))) < 1e-12
    rate = np.degrees(np.diff(ds.rudder_delta.values))  # per 1 s output step
    assert rate.max() <= 2.34 + 1e-9
