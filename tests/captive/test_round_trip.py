"""Virtual captive tests and identification: the round trip on the 3-DOF MMG ship recovers the vessel file's
coefficients, and a turning circle with them reproduces the original; the reduction's hydrodynamic force
equals the sum of the model forces; measured CSV data identify the same coefficients (issue 12)."""
from pathlib import Path

import numpy as np
import pytest
import yaml

import shipsym
from shipsym.analysis.manoeuvres import indices
from shipsym.captive.identify import HULL_N, HULL_X, HULL_Y, identify
from shipsym.captive.measured import read_measured
from shipsym.captive.programme import load_captive_spec
from shipsym.captive.run import CaptiveRig, run_programme
from shipsym.errors import AnalysisError, ScenarioError
from shipsym.loading.scenario_file import load_edited

from ..conftest import SCENARIOS, study_file

VESSEL = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())["models"]
LINEAR = ("Y_v", "Y_r", "N_v", "N_r")
RUDDER = ("t_R", "a_H", "x_H", "gamma_R_negative", "gamma_R_positive", "l_R")


def programme(tmp: Path, carriage: dict | None = None, tests: list | None = None, name: str = "captive.yaml") -> Path:
    """The committed captive programme, its carriage and tests edited."""
    return study_file(tmp, "kvlcc2_captive.yaml", update={"carriage": carriage or {}},
                      replace=None if tests is None else {"tests": tests}, to=name)


@pytest.fixture(scope="module")
def three_dof(tmp_path_factory):
    """The committed programme on the 3-DOF MMG ship (heave, roll, pitch held)."""
    spec = load_captive_spec(programme(tmp_path_factory.mktemp("captive"), {"free": []}))
    return spec, run_programme(spec)


def test_round_trip_recovers_the_vessel_file(three_dof):
    _, ds = three_dof
    ident = identify(ds)
    for name in HULL_X + HULL_Y + HULL_N + ("m_x", "m_y", "J_z"):
        tol = 1e-3 if name in LINEAR else 1e-2
        assert ident.hull[name].value == pytest.approx(VESSEL["mmg_hull"][name], rel=tol), name
    for name in RUDDER:
        assert ident.rudder[name].value == pytest.approx(VESSEL["rudder"][name], rel=2e-2), name
    # exact virtual data: the residual standard errors are tiny, and the constant added mass does not depend on w'
    assert ident.hull["Y_v"].std_error < 1e-6
    for name, pairs in ident.added_mass_by_frequency.items():
        m = np.array([v for _, v in pairs])
        assert np.ptp(m) < 1e-6 * np.abs(m).max(), name
    # one part alone still runs the steps it needs (the added masses and the rudder for the hull), and gives only it
    hull_only = identify(ds, rudder=False, added_mass=False)
    assert set(hull_only.hull) == set(HULL_X + HULL_Y + HULL_N) and not hull_only.rudder
    assert hull_only.hull["N_r"].value == ident.hull["N_r"].value
    text = ident.to_yaml()
    block = yaml.safe_load(text)["models"]
    assert block["mmg_hull"]["Y_v"] == pytest.approx(ident.hull["Y_v"].value, rel=1e-7)
    assert set(block["rudder"]) == set(RUDDER)


def test_turning_circle_with_identified_coefficients(three_dof, tmp_path):
    """The 35 deg turn of the model with the identified coefficients: advance and tactical diameter to 0.5 %."""
    _, ds = three_dof
    values = identify(ds).values()
    path = SCENARIOS / "yy2015" / "kvlcc2_turning_35_stbd.yaml"
    original = indices(shipsym.simulate(shipsym.ShipModel(shipsym.load_scenario(path)), progress=False).to_dataset())
    add = {f"forces.mmg_hull.{k}": float(v) for k, v in values["mmg_hull"].items()}
    add.update({f"forces.rudder.{k}": float(v) for k, v in values["rudder"].items()})
    identified = load_edited(path, add=add)
    assert identified.force("mmg_hull").inputs.coef["Y_v"] == pytest.approx(values["mmg_hull"]["Y_v"])
    again = indices(shipsym.simulate(shipsym.ShipModel(identified), progress=False).to_dataset())
    for key in ("advance", "tactical_diameter"):
        assert again.values[key] == pytest.approx(original.values[key], rel=5e-3), key


def test_hydrodynamic_force_is_the_sum_of_the_model_forces(three_dof):
    """Rig force minus rigid-body inertia (the carriage's view) = hull + rudder + propeller at midship (the
    model's view), in a circular motion with drift."""
    spec, ds = three_dof
    rig = CaptiveRig(spec)
    k = int(np.nonzero((ds["type"].values == "circular_motion") & (ds["drift_angle"].values > 0.1))[0][-1])
    series = rig.run(spec.tests[k])
    m = rig.model
    F = rig.at_midship(rig.hydrodynamic_force(series["S"], series["Y"], series["V_dot"]))[-1]
    y = series["Y"][-1]
    total = np.zeros(6)
    for f in m.forces:
        if f.kind in ("mmg_hull", "rudder", "propeller"):
            total += np.array([y[m.channel_index(f"{f.name}_{c}")] for c in "XYZKMN"])
    x_G = rig.cog[0]
    expected = np.array([total[0], total[1], total[5] + x_G * total[1]])
    assert F == pytest.approx(expected, rel=1e-9, abs=1e-9 * np.abs(expected).max())
    assert np.abs(expected[1]) > 1.0  # a real side force, N


def test_measured_csv_identifies_the_same(three_dof, tmp_path):
    """The steady and PMM values written in the documented CSV columns give the same coefficients."""
    _, ds = three_dof
    header = ["type", "U", "beta", "r_prime", "delta", "X", "Y", "N", "L", "d", "rho", "X_P", "F_N", "u_R", "A_R",
              "f_alpha", "x_R", "omega_prime", "X_quadrature", "Y_quadrature", "N_quadrature", "acceleration_amplitude"]
    lines = ["# measured elsewhere: " + ds.attrs["title"], ",".join(header)]
    for k in range(ds.sizes["test"]):
        t = ds.isel(test=k)
        row = [
            str(t["type"].values),
            t["speed"],
            np.degrees(t["drift_angle"]),
            t["yaw_rate"],
            np.degrees(t["rudder_angle"]),
            t["X"],
            t["Y"],
            t["N"],
            ds.attrs["lpp"],
            ds.attrs["draught"],
            ds.attrs["water_density"],
            t["propeller_surge_force"],
            t["rudder_normal_force"],
            t["rudder_inflow_speed"],
            ds.attrs["rudder_area"],
            ds.attrs["rudder_f_alpha"],
            ds.attrs["rudder_x_R"],
            t["frequency"],
            t["X_quadrature"],
            t["Y_quadrature"],
            t["N_quadrature"],
            t["acceleration_amplitude"],
        ]
        lines.append(",".join(v if isinstance(v, str) else ("" if np.isnan(float(v)) else repr(float(v))) for v in row))
    path = tmp_path / "measured.csv"
    path.write_text("\n".join(lines) + "\n")
    a, b = identify(ds).values(), identify(read_measured(path)).values()
    for block in a:
        for name, value in a[block].items():
            assert b[block][name] == pytest.approx(value, rel=1e-9), name


def test_missing_columns_and_too_few_tests_are_clear_errors(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("type,U,beta,delta,X,Y\nstatic_drift,1.0,5,0,1,2\n")
    with pytest.raises(ScenarioError, match="missing columns: r_prime, N, L, d, rho"):
        read_measured(path)
    spec = load_captive_spec(
        programme(
            tmp_path,
            {"free": []},
            [
                {"type": "static_drift", "drift_angle": ["4 deg", "8 deg"]},
                {"type": "pure_sway", "amplitude": 0.02, "frequency": [1.0]},
                {"type": "pure_surge", "amplitude": 0.02, "frequency": [1.0]},
            ],
            name="few.yaml",
        )
    )
    ds = run_programme(spec, workers=1)
    with pytest.raises(AnalysisError, match="static_rudder"):
        identify(ds)


def test_captive_tests_on_a_dask_cluster_equal_the_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    tests = [{"type": "static_drift", "drift_angle": ["4 deg", "-8 deg"]},
             {"type": "pure_sway", "amplitude": 0.02, "frequency": [1.0, 2.0]}]
    spec = load_captive_spec(programme(tmp_path, {"free": []}, tests, name="dask.yaml"))
    local = run_programme(spec, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = run_programme(spec, dask_address=cluster.scheduler_address)
    for name in ("Y", "N", "Y_quadrature"):
        assert np.allclose(on_dask[name].values, local[name].values, rtol=1e-12, equal_nan=True), name


def test_identified_vessel_file_runs_the_same_turn(three_dof, tmp_path):
    """`identify --vessel`: the vessel file written again with the identified coefficients, taken as is by a
    scenario, turns like the original."""
    from shipsym.cli import main

    _, ds = three_dof
    data = tmp_path / "captive.nc"
    ds.to_netcdf(data)
    out = tmp_path / "kvlcc2_identified.yaml"
    assert main(["identify", str(data), "--vessel", str(SCENARIOS / "vessels" / "kvlcc2.yaml"), "-o", str(out)]) == 0
    written = yaml.safe_load(out.read_text())
    assert written["models"]["mmg_hull"]["Y_v"] == pytest.approx(VESSEL["mmg_hull"]["Y_v"], rel=1e-3)
    assert written["models"]["rudder"]["area"] == VESSEL["rudder"]["area"]  # everything else kept
    path = SCENARIOS / "yy2015" / "kvlcc2_turning_35_stbd.yaml"
    original = indices(shipsym.simulate(shipsym.ShipModel(shipsym.load_scenario(path)), progress=False).to_dataset())
    again = indices(shipsym.simulate(shipsym.ShipModel(load_edited(path, set={"vessel.file": str(out)})),
                                     progress=False).to_dataset())
    for key in ("advance", "tactical_diameter"):
        assert again.values[key] == pytest.approx(original.values[key], rel=5e-3), key
