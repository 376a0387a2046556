"""Sailing polars: every point a balanced steady state, re-checked by time-domain runs; zero wind is the ship
without sails; points without a balance are flagged, not dropped (issue 13)."""
from pathlib import Path

import numpy as np
import pytest

import shipsym
from shipsym.analysis.equilibrium import solve_equilibrium
from shipsym.analysis.polar import (
    BALANCED,
    FURLED,
    NO_STEADY_STATE,
    RUDDER_LIMIT,
    compute_polar,
    load_polar_spec,
    without_sails,
)
from shipsym.errors import ScenarioError
from shipsym.loading.scenario_file import load_edited

from ..conftest import SCENARIOS, study_file

RPM = np.pi / 30


def polar_file(tmp: Path, polar: dict, ship_add: dict | None = None, name: str = "polar.yaml") -> Path:
    """The committed polar file with its `polar:` block replaced."""
    return study_file(tmp, "kvlcc2_sails_polar.yaml", replace={"polar": polar}, ship_add=ship_add, to=name)


@pytest.fixture(scope="module")
def small_polar(tmp_path_factory):
    path = polar_file(tmp_path_factory.mktemp("polar"), {"tws": ["0 m/s", "10 m/s", "20 m/s"],
                                                         "twa": ["0 deg", "60 deg", "90 deg", "120 deg", "180 deg"],
                                                         "rpm": ["99 rpm"], "speed": ["15.5 kn"]})
    spec = load_polar_spec(path)
    return spec, compute_polar(spec, workers=1)


def test_every_point_is_balanced_or_flagged(small_polar):
    _, ds = small_polar
    st = ds["status"].values
    ok = st <= FURLED
    assert ok.sum() >= 24
    assert np.all(ds["residual"].values[ok] <= 1e-9)
    for name in ("speed", "rudder_angle", "delivered_power", "heel", "drift_angle"):
        assert np.all(np.isfinite(ds[name].values[ok])), name
        assert np.all(np.isnan(ds[name].values[st == NO_STEADY_STATE])), name
    # the speed held is held, the propeller speed held is held
    assert np.allclose(ds["speed"].sel(condition="15.5 kn").values[ok[1]], 15.5 * 1852 / 3600, rtol=1e-9)
    assert np.allclose(ds["propeller_speed"].sel(condition="99 rpm").values[ok[0]], 99 / 60, rtol=1e-12)
    # a beam wind of 20 m/s saves power at 15.5 kn and speeds the ship at 99 rpm
    assert float(ds["power_saving"].sel(condition="15.5 kn", tws=20.0, twa=np.pi / 2)) > 0.2
    assert float(ds["speed"].sel(condition="99 rpm", tws=20.0, twa=np.pi / 2)) > \
        float(ds["speed"].sel(condition="99 rpm", tws=0.0, twa=np.pi / 2))


def test_zero_wind_is_the_straight_run_without_sails(small_polar):
    """At TWS 0 the sails only add drag: furled, and the point equals the sail-less ship's steady state."""
    spec, ds = small_polar
    assert np.all(ds["status"].sel(tws=0.0).values == FURLED)
    bare = shipsym.ShipModel(without_sails(spec.ship))
    eq = solve_equilibrium(bare, solve=("rudder",))
    assert float(ds["speed"].sel(condition="99 rpm", tws=0.0, twa=0.0)) == pytest.approx(np.hypot(eq["u"], eq["v"]),
                                                                                             rel=1e-9)
    eq = solve_equilibrium(bare, solve=("rudder", "rpm"), speed=15.5 * 1852 / 3600)
    assert float(ds["propeller_speed"].sel(condition="15.5 kn", tws=0.0, twa=0.0)) == pytest.approx(
        eq.solved["propeller.speed"] / (2 * np.pi), rel=1e-9)
    # with the sails left set, calm air is a head wind of the ship's own speed: they brake it
    unfurled = compute_polar(load_polar_spec(polar_file(Path(spec.path).parent, {
        "tws": ["0 m/s"], "twa": ["90 deg"], "rpm": ["99 rpm"], "furl": False}, name="unfurled.yaml")), workers=1)
    point = unfurled.squeeze()
    assert int(point["status"]) == BALANCED
    assert float(point["sail_thrust"]) < 0 and float(point["power_saving"]) < 0


@pytest.mark.parametrize("twa", [60, 90, 120])
def test_polar_points_are_the_end_of_autopilot_runs(small_polar, twa):
    """An autopilot with integral action, 3000 s in that wind, ends in the polar's speed and rudder angle."""
    _, ds = small_polar
    point = ds.sel(condition="99 rpm", tws=10.0, twa=np.radians(twa))
    assert int(point["status"]) == BALANCED
    sc = load_edited(SCENARIOS / "forced_heading_free.yaml", set={
        "forces.wind.speed": "10 m/s", "forces.wind.direction": f"{twa + 180} deg",
        "forces.rudder.command": {"type": "autopilot", "heading": "0 deg", "kp": 3.0, "ki": "0.01 1/s", "kd": "60 s"},
        "simulation.t_end": "3000 s", "simulation.dt": "0.5 s", "simulation.output_step": "10 s",
        "initial.u": f"{float(point['speed'])!r} m/s"}, add={"forces.propeller.kt_model": "wageningen"})
    run = shipsym.simulate(shipsym.ShipModel(sc), progress=False)
    assert np.hypot(run["u"][-1], run["v"][-1]) == pytest.approx(float(point["speed"]), rel=1e-6)
    assert np.degrees(run["rudder_delta"][-1]) == pytest.approx(np.degrees(float(point["rudder_angle"])), abs=1e-4)
    assert np.degrees(run["phi"][-1]) == pytest.approx(np.degrees(float(point["heel"])), abs=1e-5)
    assert float(point["delivered_power"]) == pytest.approx(
        2 * np.pi * run["propeller_rps"][-1] * run["propeller_torque"][-1], rel=1e-6)


def test_points_beyond_the_rudder_limit_are_flagged_with_the_angle_needed(tmp_path):
    path = polar_file(tmp_path, {"tws": ["20 m/s"], "twa": ["40 deg", "90 deg"], "rpm": ["99 rpm"]},
                      ship_add={"forces.propeller.kt_model": "wageningen", "forces.rudder.max_angle": "1 deg"})
    ds = compute_polar(load_polar_spec(path), workers=1)
    st = ds["status"].values.ravel()
    assert st[0] == RUDDER_LIMIT  # a 20 m/s wind at 40 deg needs about 2.7 deg of rudder
    assert abs(np.degrees(float(ds["rudder_angle"].values.ravel()[0]))) > 1
    assert np.isnan(ds["speed"].values.ravel()[0])


def test_pool_and_serial_agree(small_polar):
    spec, ds = small_polar
    pooled = compute_polar(spec, workers=2)
    assert np.array_equal(pooled["status"].values, ds["status"].values)
    assert np.allclose(pooled["speed"].values, ds["speed"].values, rtol=1e-12, equal_nan=True)


@pytest.mark.parametrize("polar, add, message", [
    ({"tws": [], "twa": ["90 deg"], "rpm": ["99 rpm"]}, None, "polar.tws: empty grid"),
    ({"tws": {"from": "10 m/s", "to": "5 m/s", "step": "1 m/s"}, "twa": ["90 deg"], "rpm": ["99 rpm"]}, None,
     "polar.tws: empty grid"),
    ({"tws": ["10 m/s"], "twa": ["400 deg"], "rpm": ["99 rpm"]}, None, r"polar.twa\[0\]: expected values in"),
    ({"tws": ["10 m/s"], "twa": ["90 deg"]}, None, "give the propeller speeds held"),
    ({"tws": ["10 m/s"], "twa": ["90 deg"], "rpm": ["99 rpm"]}, {}, "kt_model: wageningen"),
])
def test_bad_polar_files(tmp_path, polar, add, message):
    with pytest.raises(ScenarioError, match=message):
        load_polar_spec(polar_file(tmp_path, polar, ship_add=add))


def test_polar_on_a_dask_cluster_equals_the_pool(small_polar):
    distributed = pytest.importorskip("distributed")
    spec, ds = small_polar
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = compute_polar(spec, dask_address=cluster.scheduler_address)
    assert np.array_equal(on_dask["status"].values, ds["status"].values)
    assert np.allclose(on_dask["delivered_power"].values, ds["delivered_power"].values, rtol=1e-12, equal_nan=True)


def test_power_held_is_the_speed_held_inverted(small_polar, tmp_path):
    """Holding the power the sail-less ship needs at 15.5 kn gives 15.5 kn in calm air, and more with a wind."""
    _, ds = small_polar
    P0 = float(ds["power_without_sails"].sel(condition="15.5 kn", tws=0.0, twa=np.pi / 2))
    spec = load_polar_spec(polar_file(tmp_path, {"tws": ["0 m/s", "15 m/s"], "twa": ["90 deg"],
                                                 "power": [f"{P0!r} W"]}, name="power.yaml"))
    held = compute_polar(spec, workers=1).squeeze()
    assert float(held["speed"].sel(tws=0.0)) == pytest.approx(15.5 * 1852 / 3600, rel=1e-7)
    assert np.allclose(held["delivered_power"].values, P0, rtol=1e-9)
    assert float(held["speed"].sel(tws=15.0)) > 15.5 * 1852 / 3600 * 1.02
    assert float(held["power_saving"].sel(tws=15.0)) > 0.1


def test_wind_from_port_mirrors_the_balance(tmp_path):
    """TWA 270 deg (wind from port) needs rudder and leeway of the other sign than 90 deg, of similar size (the MMG
    ship is not quite symmetric: gamma_R and the propeller wake differ by side)."""
    spec = load_polar_spec(polar_file(tmp_path, {"tws": ["15 m/s"], "twa": ["90 deg", "270 deg"], "speed": ["15.5 kn"]},
                                      name="port.yaml"))
    ds = compute_polar(spec, workers=1).squeeze()
    rudder, drift = ds["rudder_angle"].values, ds["drift_angle"].values
    assert np.sign(rudder[0]) == -np.sign(rudder[1]) and np.sign(drift[0]) == -np.sign(drift[1])
    assert abs(rudder[1]) == pytest.approx(abs(rudder[0]), rel=0.5)
    assert float(ds["power_saving"][1]) == pytest.approx(float(ds["power_saving"][0]), rel=0.05)


def test_a_root_outside_the_models_validity_is_flagged_not_balanced(tmp_path):
    """At 100 kn the speed-held root needs the propeller to run astern and brake (negative K_T, K_Q, power),
    at 1 W the propeller windmills: flagged `outside_model_validity` with the quantities named, never balanced;
    the 99 rpm points beside them stay balanced."""
    from shipsym.analysis.polar import OUTSIDE_VALIDITY, summary

    path = polar_file(tmp_path, {"tws": ["10 m/s"], "twa": ["90 deg"], "rpm": ["99 rpm"], "speed": ["100 kn"],
                                 "power": ["1 W"]})
    ds = compute_polar(load_polar_spec(path), workers=1)
    st = ds["status"].values[:, 0, 0]
    assert list(st) == [BALANCED, OUTSIDE_VALIDITY, OUTSIDE_VALIDITY]
    assert float(ds["delivered_power"].values[1, 0, 0]) < 0  # the root is kept for the user to see
    assert np.isnan(ds["power_saving"].values[1, 0, 0])
    lines = ds.attrs["validity_warnings"].splitlines()
    assert lines[0].startswith("100 kn: ") and "propeller speed n" in lines[0] and "torque coefficient K_Q" in lines[0]
    assert "Froude number" in lines[0] and "the delivered power is negative" in lines[0]
    assert lines[1].startswith("1e-06 MW: ") and "thrust coefficient K_T" in lines[1]
    assert "2 points outside" not in summary(ds) and "1 points outside the models' validity" in summary(ds)
