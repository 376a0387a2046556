"""The batch integrator of turning circles: each case's DOPRI5 with its own steps, the indices' events in the
compiled code, against single runs and `manoeuvre_indices`; its use by a sweep; what it refuses."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

import shipsym
from shipsym.analysis.batch import TurningBatch
from shipsym.analysis.indices import TURNING_INDICES as INDICES
from shipsym.errors import AnalysisError, ScenarioError
from shipsym.scenario.yamlfile import read_yaml

from ..conftest import SCENARIOS

AREAS = [60.0, 112.5, 140.0]


@pytest.fixture(scope="module")
def turn_model():
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    return shipsym.ShipModel(sc.replace(simulation=sc.simulation.replace(t_end=600.0)))


def test_each_case_equals_its_own_run(turn_model):
    batch = TurningBatch(turn_model, batch=4, rtol=1e-10, atol=1e-10)
    result = batch.run(["rudder.area"], np.array(AREAS)[:, None])
    assert result.indices.shape == (3, len(INDICES))
    assert len(set(result.steps)) == 3  # error control per case: each its own steps
    sc = turn_model.scenario
    fine = shipsym.ShipModel(sc.replace(simulation=sc.simulation.replace(output_every=1)))  # outputs every 0.1 s
    for k, area in enumerate(AREAS):
        res = shipsym.simulate(fine, parameters={"rudder.area": area}, rtol=1e-10, atol=1e-10)
        ref = shipsym.manoeuvre_indices(res).values
        got = dict(zip(INDICES, result.indices[k]))
        # the events on the dense output against linear interpolation between outputs 0.1 s apart
        for name in ("advance", "transfer", "tactical_diameter"):
            assert got[name] == pytest.approx(ref[name], abs=2e-6), name
        for name in ("time_to_90", "time_to_180"):
            assert got[name] == pytest.approx(ref[name], abs=2e-3), name
        assert got["speed_ratio"] == pytest.approx(ref["speed_ratio"], rel=1e-8)
    td = result["tactical_diameter"]
    assert td[0] > td[1] > td[2]  # a larger rudder turns tighter


def test_sweep_with_the_batch_integrator(tmp_path):
    data = read_yaml((SCENARIOS / "kvlcc2_rudder_sweep.yaml").read_text())
    data["ship"]["file"] = str(SCENARIOS / data["ship"]["file"])
    data["sweep"] = {"grid": {"rudder.area": ["90 m^2", "140 m^2"]}, "integrator": "batch"}
    data["keep"] = {"indices": True}
    path = tmp_path / "batch.yaml"
    path.write_text(yaml.safe_dump(data))
    ds = shipsym.sweep(path, workers=1)
    data["sweep"]["integrator"] = "runs"
    path.write_text(yaml.safe_dump(data))
    runs = shipsym.sweep(path, workers=1)
    assert set(ds.data_vars) == set(runs.data_vars)
    np.testing.assert_allclose(ds["tactical_diameter"].values, runs["tactical_diameter"].values, atol=2e-3)
    np.testing.assert_allclose(ds["time_to_90"].values, runs["time_to_90"].values, atol=0.05)
    data["keep"] = {"indices": True, "at": {"u": ["300 s"]}}
    data["sweep"]["integrator"] = "batch"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError, match="sweep.integrator: the batch keeps the turning indices only"):
        shipsym.load_sweep_spec(path)


def test_what_the_batch_refuses():
    zigzag = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml"))
    with pytest.raises(AnalysisError, match="switching logic"):
        TurningBatch(zigzag)
    towed = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "towed_box.yaml"))
    with pytest.raises(AnalysisError, match="needs a turning circle"):
        TurningBatch(towed)


def test_zigzag_overshoots_are_the_limit_of_shipsyms_stepped_reversals():
    """shipsym's zig-zag reverses the rudder after the RK4 step that crossed the switching heading (an error of
    the order of dt); the batch locates each reversal on the dense output: its overshoots are the dt -> 0 limit
    of the stepped runs (Richardson extrapolation of dt = 0.02 s and 0.01 s)."""
    from shipsym.analysis.batch import ZigzagBatch
    from shipsym.analysis.indices import ZIGZAG_INDICES

    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    batch = ZigzagBatch(sc, batch=2, rtol=1e-10, atol=1e-10)
    got = dict(zip(ZIGZAG_INDICES, batch.run(["rudder.area"], np.array([[112.5], [80.0]])).indices[0]))
    runs = {}
    for dt, every in ((0.02, 5), (0.01, 10)):  # outputs every 0.1 s
        fine = sc.replace(simulation=sc.simulation.replace(dt=dt, output_every=every, solver="rk4"))
        runs[dt] = shipsym.manoeuvre_indices(shipsym.simulate(shipsym.ShipModel(fine))).values
    for name in ("first_overshoot", "second_overshoot"):
        limit = 2 * runs[0.01][name] - runs[0.02][name]
        assert got[name] == pytest.approx(limit, abs=3e-3), name
        assert abs(got[name] - runs[0.02][name]) > abs(got[name] - runs[0.01][name])  # the runs converge to it
    assert got["rudder_angle"] == 10.0
    assert got["length_time"] == pytest.approx(runs[0.01]["length_time"], rel=1e-6)
