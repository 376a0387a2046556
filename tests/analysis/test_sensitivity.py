"""Exact sensitivities of turning indices and outputs at times: forward AD through the RK4 run against central
differences of independent runs (`simulate` + `manoeuvre_indices`), and the refusals of what is not
differentiable."""
from __future__ import annotations

import numpy as np
import pytest

import shipsym
from shipsym.analysis.sensitivity import expand_parameters, sensitivities
from shipsym.cli import main
from shipsym.errors import AnalysisError, ParameterError, ScenarioError

from ..conftest import SCENARIOS

OF = ["advance", "transfer", "tactical_diameter", "time_to_90", "time_to_180", "speed_ratio", "u@600"]
WRT = ["mmg_hull.Y_v", "mmg_hull.N_r", "rudder.area"]


@pytest.fixture(scope="module")
def turn():
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    return sc.replace(simulation=sc.simulation.replace(t_end=700.0))


def _quantities(model, p: dict) -> np.ndarray:
    res = shipsym.simulate(model, parameters=p, progress=False)
    ind = shipsym.manoeuvre_indices(res).values
    return np.array([ind[q] if "@" not in q else res.at(q.split("@")[0], float(q.split("@")[1])) for q in OF])


def test_derivatives_equal_central_differences_of_independent_runs(turn):
    s = sensitivities(turn, OF, WRT)
    model = shipsym.ShipModel(turn.replace(simulation=turn.simulation.replace(solver="rk4")))
    np.testing.assert_allclose(s.values, _quantities(model, {}), rtol=1e-12)  # the indices shipsym reports
    for j, name in enumerate(WRT):
        h = 1e-4 * abs(s.parameter_values[j])
        up, down = (_quantities(model, {name: s.parameter_values[j] + d}) for d in (h, -h))
        fd = (up - down) / (2 * h)
        assert np.all(np.abs(fd - s.derivatives[:, j]) <= 1e-5 * np.abs(s.derivatives[:, j])), (name, fd)
    # what a naval architect expects of the signs: a larger rudder turns tighter, a less negative N_r (less yaw
    # damping) too
    k = s.of.index("tactical_diameter")
    assert s.derivatives[k, WRT.index("rudder.area")] < 0 and s.normalised[k, WRT.index("mmg_hull.N_r")] > 0
    assert s.ranking("tactical_diameter")[-1][0] == "mmg_hull.Y_v"  # the least of the three
    np.testing.assert_allclose(s.normalised, s.derivatives * s.parameter_values / s.values[:, None])


def test_the_guide_s_ranking_for_the_35_deg_turn(turn):
    """docs/guide/sensitivity.md states these normalised sensitivities of the tactical diameter."""
    s = sensitivities(turn, ["tactical_diameter"], ["rudder.epsilon", "mmg_hull.N_v", "mmg_hull.N_r", "rudder.area",
                                                    "propeller.speed", "mmg_hull.Y_v"])
    assert [name for name, _ in s.ranking("tactical_diameter")] == list(s.wrt)
    np.testing.assert_allclose(np.round(s.normalised[0, :5], 2), [-0.99, -0.48, 0.39, -0.38, -0.25])
    assert abs(s.normalised[0, 5]) < 0.1


def test_patterns_and_names(turn):
    model = shipsym.ShipModel(turn)
    names = expand_parameters(model, ["mmg_hull.N_*", "rudder.area", "mmg_hull.N_r"])
    assert names[0] == "mmg_hull.N_v" and "mmg_hull.N_rrr" in names and names[-1] == "rudder.area"
    assert names.count("mmg_hull.N_r") == 1
    with pytest.raises(ParameterError, match="no parameter 'mmg_hull.Nr'"):
        expand_parameters(model, ["mmg_hull.Nr"])
    with pytest.raises(ScenarioError, match="matches 'hull.*'"):
        expand_parameters(model, ["hull.*"])


def test_what_is_not_differentiable_is_refused(turn):
    with pytest.raises(AnalysisError, match="time of a step"):
        sensitivities(turn, ["advance"], ["rudder.command_time"])
    towed = shipsym.load_scenario(SCENARIOS / "towed_box.yaml")  # towed at a prescribed speed
    with pytest.raises(AnalysisError, match="forcing.x.rate changes the initial state"):
        sensitivities(towed, ["z@10"], ["forcing.x.rate"])
    zigzag = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    with pytest.raises(AnalysisError, match="switching logic.*a zig-zag's overshoots are"):
        sensitivities(zigzag, ["psi@100"], ["rudder.area"])
    with pytest.raises(AnalysisError, match="a zig-zag's rudder angle is its command's"):
        sensitivities(zigzag, ["first_overshoot"], ["rudder.command_angle"])
    with pytest.raises(ScenarioError, match="not an output time"):
        sensitivities(turn, ["psi@100.25"], ["rudder.area"])
    with pytest.raises(ScenarioError, match="psi@nan': nan s is not an output time"):
        sensitivities(turn, ["psi@nan"], ["rudder.area"])
    with pytest.raises(ScenarioError, match="unknown quantity 'overshoot'"):
        sensitivities(turn, ["overshoot"], ["rudder.area"])
    short = turn.replace(simulation=turn.simulation.replace(t_end=100.0))
    with pytest.raises(AnalysisError, match="not a complete turn"):
        sensitivities(short, ["tactical_diameter"], ["rudder.area"])


def test_command_writes_the_dataset(tmp_path, capsys):
    out = tmp_path / "s.nc"
    code = main(["sensitivity", str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"), "--of", "tactical_diameter,psi@300",
                 "--wrt", "rudder.area,mmg_hull.N_r", "-o", str(out), "--csv", str(tmp_path / "s.csv")])
    text = capsys.readouterr().out
    assert code == 0
    assert "tactical_diameter: " in text and "rudder.area" in text
    import xarray as xr

    ds = xr.open_dataset(out)
    assert ds["normalised"].dims == ("quantity", "parameter")
    assert ds.attrs["scenario_name"] == "kvlcc2_turning_35_stbd" and "shipsym_version" in ds.attrs
    assert (tmp_path / "s.csv").read_text().count("\n") == 5
    import csv

    rows = list(csv.DictReader((tmp_path / "s.csv").read_text().splitlines()))
    assert set(rows[0]) >= {"quantity []", "parameter []", "quantity_unit []", "parameter_unit []", "value []",
                            "derivative []", "normalised [1]", "parameter_value []"}
    units = {(r["quantity []"], r["parameter []"]): (r["quantity_unit []"], r["parameter_unit []"]) for r in rows}
    assert units[("tactical_diameter", "rudder.area")] == ("Lpp", "m^2")
    assert units[("psi@300", "mmg_hull.N_r")] == ("rad", "1")


def test_zigzag_overshoot_derivatives_equal_central_differences():
    """A zig-zag's overshoots differentiated through the batch's DOPRI5 (reversals and extremes located as
    events, the step control included) against central differences of the batch's own runs."""
    from shipsym.analysis.batch import ZigzagBatch
    from shipsym.analysis.indices import ZIGZAG_INDICES

    zigzag = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    names = ["rudder.area", "mmg_hull.N_r"]
    s = sensitivities(zigzag, ["first_overshoot", "second_overshoot"], names)
    batch = ZigzagBatch(zigzag, batch=5)
    rows = np.repeat(s.parameter_values[None, :], 5, axis=0)
    h = 1e-5 * np.abs(s.parameter_values)
    for j in range(2):
        rows[1 + 2 * j, j] += h[j]
        rows[2 + 2 * j, j] -= h[j]
    table = batch.run(names, rows).indices[:, [ZIGZAG_INDICES.index(q) for q in s.of]]
    np.testing.assert_allclose(s.values, table[0], rtol=1e-12)
    for j in range(2):
        fd = (table[1 + 2 * j] - table[2 + 2 * j]) / (2 * h[j])
        assert np.all(np.abs(fd - s.derivatives[:, j]) <= 1e-5 * np.abs(s.derivatives[:, j])), (names[j], fd)
    # a larger rudder checks the yaw sooner: smaller overshoots; more yaw damping (N_r more negative) too
    assert np.all(s.derivatives[:, 0] < 0) and np.all(s.derivatives[:, 1] > 0)


def test_the_heading_after_a_full_turn_is_continuous_and_so_are_its_sensitivities(turn):
    """The README's example `--of psi@600 --wrt rudder.area` printed the wrapped heading -1.1054 rad and
    d ln psi / d ln A_R = -1.041; the heading after 600 s of turning is 5.1777 rad, and central differences of
    the continuous heading give +0.222."""
    s = sensitivities(turn, ["psi@600"], ["rudder.area"])
    model = shipsym.ShipModel(turn.replace(simulation=turn.simulation.replace(solver="rk4")))
    res = shipsym.simulate(model, t_end=600.0, progress=False)
    assert res.at("psi", 600.0) == pytest.approx(5.1777, abs=1e-4)
    assert s.values[0] == pytest.approx(res.at("psi", 600.0), rel=1e-12)
    area = s.parameter_values[0]
    h = 1e-4 * area
    up, down = (shipsym.simulate(model, t_end=600.0, progress=False, parameters={"rudder.area": area + d})
                .at("psi", 600.0) for d in (h, -h))
    fd = (up - down) / (2 * h)
    assert s.derivatives[0, 0] == pytest.approx(fd, rel=1e-5)
    assert s.normalised[0, 0] == pytest.approx(0.2223, abs=1e-4)
    assert s.normalised[0, 0] == pytest.approx(fd * area / res.at("psi", 600.0), rel=1e-5)


def test_a_zigzag_s_sensitivities_say_where_they_come_from_and_what_the_run_gives(capsys):
    """`shipsym sensitivity kvlcc2_zigzag_10_stbd.yaml --of first_overshoot` said "forward AD through the RK4
    run" and printed 5.0065 deg, which comes from the batch integrator; `shipsym run` + `manoeuvre` give 5.027.
    Now the method is the batch's, and the run's value is printed beside it with the difference."""
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    s = sensitivities(sc, ["first_overshoot"], ["rudder.area"])
    assert s.method.startswith("forward AD through the batch integrator's DOPRI5")
    run = shipsym.manoeuvre_indices(shipsym.simulate(shipsym.ShipModel(sc), progress=False)).values
    assert s.values[0] == pytest.approx(5.0065, abs=1e-4) and run["first_overshoot"] == pytest.approx(5.027, abs=1e-3)
    (note,) = s.notes
    assert f"give {run['first_overshoot']:.4f} ({run['first_overshoot'] - s.values[0]:+.4f})" in note
    assert main(["sensitivity", str(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml"), "--of", "first_overshoot",
                 "--wrt", "rudder.area"]) == 0
    out = capsys.readouterr().out
    assert "by forward AD through the batch integrator's DOPRI5" in out and "RK4 run" not in out.splitlines()[0]
    assert "note: first_overshoot: 5.0065 from the batch's located reversals" in out
    turning = sensitivities(sc.replace(forces=shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
                                       .forces), ["u@100"], ["rudder.area"])
    assert turning.method.startswith("forward AD through the scenario's RK4 run") and turning.notes == ()


@pytest.mark.parametrize("wrt", ["rudder.command_angle", "rudder.max_angle"])
def test_a_derivative_at_the_rudder_limit_is_refused_as_a_kink(turn, wrt):
    """d(tactical diameter)/d(rudder.command_angle) at the 35 deg limit gave -1.448 per rad from AD, the mean of
    the one-sided -2.926 and 0: refused; inside the limit the derivative is the run's."""
    with pytest.raises(AnalysisError, match=r"rudder.command_angle = 35 deg is at the rudder's limit "
                                            r"rudder.max_angle = 35 deg"):
        sensitivities(turn, ["tactical_diameter"], [wrt])
    inside = sensitivities(turn, ["tactical_diameter"], ["rudder.command_angle"],
                           parameters={"rudder.command_angle": np.radians(30.0)})
    model = shipsym.ShipModel(turn.replace(simulation=turn.simulation.replace(solver="rk4")))
    h = 1e-5
    td = [shipsym.manoeuvre_indices(shipsym.simulate(model, progress=False, parameters={
        "rudder.command_angle": np.radians(30.0) + d})).values["tactical_diameter"] for d in (h, -h)]
    assert inside.derivatives[0, 0] == pytest.approx((td[0] - td[1]) / (2 * h), rel=1e-4)
    assert sensitivities(turn, ["tactical_diameter"], ["rudder.command_before"]).values.size == 1  # not at a kink
