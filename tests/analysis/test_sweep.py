"""Sweeps: every run equals the same run made alone, samples have the stated distributions, bad input is one
line, and the command writes its files."""
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import shipsym
from shipsym.analysis.sweep import load_sweep_spec, sweep
from shipsym.cli import main
from shipsym.errors import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
TURN = ROOT / "scenarios" / "kvlcc2_turning_35_stbd.yaml"


def _file(tmp_path, sweep_section, keep=None, t_end="400 s"):
    data = {"name": "s", "ship": {"file": str(TURN), "set": {"simulation.t_end": t_end}}, "sweep": sweep_section}
    if keep is not None:
        data["keep"] = keep
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_grid_runs_equal_single_runs(tmp_path):
    path = _file(tmp_path, {"grid": {"rudder.area": ["100 m^2", "125 m^2"], "mmg_hull.Y_v": [-0.32, -0.31]}},
                 keep={"at": {"u": ["300 s"]}, "extremes": ["phi"], "series": ["psi"]})
    ds = sweep(path, workers=1)
    assert ds["tactical_diameter"].dims == ("rudder.area", "mmg_hull.Y_v")
    assert ds["rudder.area"].values.tolist() == [100.0, 125.0] and ds["rudder.area"].attrs["units"] == "m^2"
    model = shipsym.ShipModel(shipsym.load_scenario(TURN, overrides={"simulation.t_end": "400 s"}))
    res = shipsym.simulate(model, parameters={"rudder.area": 125.0, "mmg_hull.Y_v": -0.32}, progress=False)
    point = ds.sel({"rudder.area": 125.0, "mmg_hull.Y_v": -0.32})
    assert float(point["tactical_diameter"]) == shipsym.manoeuvre_indices(res)["tactical_diameter"]
    assert float(point["u_at_300s"]) == res.at("u", 300.0)
    assert float(point["phi_max"]) == float(np.max(res["phi"]))
    np.testing.assert_array_equal(point["psi_series"].values, np.unwrap(res["psi"]))
    assert ds["tactical_diameter"].attrs["units"] == "Lpp" and ds["u_at_300s"].attrs["units"] == "m/s"
    # a larger rudder turns tighter, at both values of Y'_v
    assert (ds["tactical_diameter"].sel({"rudder.area": 125.0}) < ds["tactical_diameter"].sel(
        {"rudder.area": 100.0})).all()


def test_cases_and_the_process_pool_give_the_same_runs(tmp_path):
    path = _file(tmp_path, {"cases": [{"rudder.area": "110 m^2"}, {"rudder.area": "120 m^2", "mmg_hull.N_r": -0.05},
                                      {"mmg_hull.N_r": -0.045}, {"rudder.area": "130 m^2"}]})
    one, pool = sweep(path, workers=1), sweep(path, workers=2)
    assert one["tactical_diameter"].dims == ("case",) and one.sizes["case"] == 4
    np.testing.assert_array_equal(one["tactical_diameter"].values, pool["tactical_diameter"].values)
    assert one["rudder.area"].values[2] == 112.5  # a case without it keeps the scenario's value
    assert one["mmg_hull.N_r"].values[0] == -0.049


def test_samples_have_the_stated_distributions(tmp_path):
    path = _file(tmp_path, {"samples": {"count": 4000, "seed": 3, "uniform": {"rudder.area": ["100 m^2", "120 m^2"]},
                                        "normal": {"mmg_hull.Y_v": {"mean": -0.315, "std": 0.01}},
                                        "multivariate": {"names": ["mmg_hull.N_v", "mmg_hull.N_r"],
                                                         "mean": [-0.137, -0.049],
                                                         "covariance": [[4e-6, -2e-6], [-2e-6, 4e-6]]}}})
    spec = load_sweep_spec(path)
    values = dict(zip(spec.names, spec.values))
    assert spec.runs == 4000 and spec.kind == "samples"
    area, yv = values["rudder.area"], values["mmg_hull.Y_v"]
    assert 100 <= area.min() and area.max() <= 120 and abs(area.mean() - 110) < 0.3  # sd of the mean 0.09
    assert abs(yv.mean() + 0.315) < 0.001 and abs(yv.std() - 0.01) < 0.0005
    corr = np.corrcoef(values["mmg_hull.N_v"], values["mmg_hull.N_r"])[0, 1]
    assert corr == pytest.approx(-0.5, abs=0.05)
    again = load_sweep_spec(path)
    np.testing.assert_array_equal(again.values[0], spec.values[0])  # seeded


@pytest.mark.parametrize("section, keep, message", [
    ({"grid": {"rudder.aera": [100.0]}}, None, "no parameter 'rudder.aera'; did you mean 'rudder.area'?"),
    ({"grid": {"rudder.area": ["100 m"]}}, None, "rudder.area"),
    ({"grid": {"rudder.area": ["-5 m^2"]}}, None, "rudder.area"),
    ({"grid": {"rudder.area": ["100 m^2"]}, "cases": [{"rudder.area": "90 m^2"}]}, None, "give exactly one of"),
    ({"cases": []}, None, "expected a list of {parameter: value} mappings"),
    ({"grid": {"rudder.area": ["100 m^2"]}}, {"at": {"u": ["300.05 s"]}}, "not an output time"),
    ({"grid": {"rudder.area": ["100 m^2"]}}, {"extremes": ["speed"]}, "no such state or output variable"),
    # bare numbers ran as SI: 100 meant as rpm ran as 100 rad/s (955 rpm) and failed later, far from the cause
    ({"grid": {"propeller.speed": [100, 105]}}, None,
     "sweep.grid.propeller.speed[0]: 100: a bare number; propeller.speed is in rad/s: give the unit, e.g. '100 rad/s'"),
    ({"grid": {"rudder.area": {"from": "90 m^2", "to": "100 m^2", "step": 5}}}, None,
     "sweep.grid.rudder.area.step: 5: a bare number; rudder.area is in m^2"),
    ({"cases": [{"rudder.area": 130.0}]}, None, "sweep.cases[0].rudder.area: 130.0: a bare number"),
    ({"samples": {"count": 10, "uniform": {"rudder.area": [100, "120 m^2"]}}}, None,
     "sweep.samples.uniform.rudder.area[0]: 100: a bare number"),
    ({"samples": {"count": 10, "normal": {"mmg_hull.Y_v": {"mean": -0.3}}}}, None, "expected {mean, std}"),
    ({"samples": {"count": 10, "multivariate": {"names": ["mmg_hull.N_v"], "mean": [0.0],
                                                "covariance": [[-1.0]]}}}, None, "positive semi-definite"),
    ({"samples": {"count": 10, "multivariate": {"names": ["mmg_hull.N_v"], "mean": ["a"],
                                                "covariance": [[1e-6]]}}}, None, "covariance of SI numbers"),
    ({"samples": {"count": 10, "multivariate": {"names": ["mmg_hull.N_v", "mmg_hull.N_r"], "mean": [0.0, 0.0],
                                                "covariance": [[1e-6], [0.0, 1e-6]]}}}, None, "SI numbers"),
])
def test_bad_sweeps_are_one_line_errors(tmp_path, section, keep, message):
    with pytest.raises(ScenarioError, match=re.escape(message)):
        load_sweep_spec(_file(tmp_path, section, keep))


def test_series_over_the_memory_budget_are_refused(tmp_path, monkeypatch):
    monkeypatch.setenv("SHIPSYM_MEMORY_BUDGET", "0.000001")
    with pytest.raises(ScenarioError, match="over the memory budget"):
        load_sweep_spec(_file(tmp_path, {"grid": {"rudder.area": ["100 m^2", "110 m^2"]}}, {"series": ["psi"]}))


def test_sweep_command_writes_netcdf_and_csv(tmp_path, capsys):
    out, csv = tmp_path / "o.nc", tmp_path / "o.csv"
    path = _file(tmp_path, {"grid": {"rudder.area": ["100 m^2", "120 m^2"]}})
    assert main(["sweep", str(path), "-o", str(out), "--csv", str(csv), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert "2 runs of kvlcc2_turning_35_stbd, about" in err
    import xarray as xr

    ds = xr.open_dataset(out)
    assert ds.attrs["swept_parameters"] == "rudder.area" and "tactical_diameter" in ds
    header = csv.read_text().splitlines()[0].split(",")
    assert header[0] == "rudder.area [m^2]" and "tactical_diameter [Lpp]" in header and "time_to_90 [s]" in header
    assert main(["sweep", str(path), "--workers", "0"]) == 2


def test_a_failing_case_is_named_by_its_place_and_its_parameters(tmp_path):
    """An error of a run said neither which case it was nor its values (`np.float64(90.0)`)."""
    from shipsym.errors import AnalysisError

    path = _file(tmp_path, {"grid": {"rudder.area": ["1 m^2", "120 m^2"]}})
    with pytest.raises(AnalysisError, match=re.escape("s: grid point 1 of 2 (rudder.area = 1 m^2): ")) as info:
        sweep(path, workers=1)
    assert "np.float64" not in str(info.value)


@pytest.mark.parametrize("section, message", [
    ({"cases": [{"mmg_hull.draught": "0 m"}]}, "sweep.cases[0].mmg_hull.draught: expected a positive value; got 0 m"),
    ({"samples": {"count": 3, "seed": -3, "uniform": {"rudder.area": ["100 m^2", "120 m^2"]}}},
     "sweep.samples.seed: expected a value in [0, 9.22337e+18]; got -3"),
])
def test_what_ran_or_crashed_before_is_refused_by_its_path(tmp_path, section, message):
    """A hull draught of 0 ran (dividing by it); `seed: -3` was numpy's traceback."""
    with pytest.raises(ScenarioError, match=re.escape(message)):
        load_sweep_spec(_file(tmp_path, section))


def test_a_dask_address_without_a_scheduler_is_refused_before_any_run(tmp_path, capsys, monkeypatch):
    """With two runs the scheduler was never asked: the sweep ran locally and exited 0."""
    import socket

    pytest.importorskip("distributed")
    monkeypatch.setenv("SHIPSYM_DASK_TIMEOUT", "1")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # nothing listens there once closed
    path = _file(tmp_path, {"grid": {"rudder.area": ["100 m^2", "120 m^2"]}})
    out = tmp_path / "o.nc"
    assert main(["sweep", str(path), "--dask", f"tcp://127.0.0.1:{port}", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"--dask: cannot reach a Dask scheduler at 'tcp://127.0.0.1:{port}'" in err and "Traceback" not in err
    assert not out.exists()
