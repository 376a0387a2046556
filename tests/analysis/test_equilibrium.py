"""Steady states by Newton on the exact Jacobian, against long time-domain runs and the self-propulsion trim."""
import numpy as np
import pytest

import shipsym
from shipsym.analysis.equilibrium import (SteadyProblem, self_propulsion_point, self_propulsion_speed,
                                          solve_equilibrium)
from shipsym.errors import AnalysisError

from ..conftest import SCENARIOS

KN = 1852 / 3600


def test_forced_heading_equilibrium_is_the_settled_run():
    """The perfect-rudder forcing's steady mu equals the end of a 3000 s run to 1e-6 (residual <= 1e-9)."""
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_perfect_rudder.yaml"))
    eq = solve_equilibrium(model)
    assert eq.residual <= 1e-9
    run = shipsym.simulate(model, t_end=3000.0, progress=False)
    assert run["mu_psi"][-1] == pytest.approx(eq["mu_psi"], rel=1e-6)
    assert run["u"][-1] == pytest.approx(eq["u"], rel=1e-6)
    assert eq["r"] == pytest.approx(0.0, abs=1e-12)


def test_steady_turn_is_the_end_of_a_long_turning_run():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    eq = solve_equilibrium(model)  # at t_end: the rudder at 35 deg, no further unknown: a steady turn
    run = shipsym.simulate(model, t_end=3000.0, progress=False)
    for name in ("u", "v", "r"):
        assert run[name][-1] == pytest.approx(eq[name], rel=1e-6), name
    assert np.degrees(eq["phi"]) == pytest.approx(np.degrees(run["phi"][-1]), abs=1e-6)


def test_the_self_propulsion_trim_is_a_special_case():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    U = 15.5 * KN
    eq = solve_equilibrium(model, solve=("rpm",), speed=U, t=0.0)  # before the rudder step: a straight run
    assert eq["u"] == pytest.approx(U, rel=1e-12)
    # the trim holds heave and pitch at their calm-water values; the equilibrium lets them settle: 1e-6 apart
    assert eq.solved["propeller.speed"] == pytest.approx(self_propulsion_speed(model, U), rel=1e-6)


def test_self_propulsion_point_is_the_root_of_the_surge_force():
    """The straight run's propeller speed is the root a bracketing solver finds on the force models' surge force
    (an independent derivation), the ship held at its initial attitude, u at the speed, no other velocity."""
    from scipy.optimize import brentq

    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    U = 15.5 * KN
    point = self_propulsion_point(model, U)
    s0, p0 = model.initial_state(model.parameter_values()), model.parameter_values()
    i_n = model.parameters.index(model.first_force("propeller").parameter("speed"))

    def surge(n: float) -> float:
        s, p = s0.copy(), p0.copy()
        s[model.states.velocity.indices] = [U, 0, 0, 0, 0, 0]
        p[i_n] = n
        return float(model.force_sum(0.0, s, p)[0])

    n_root = brentq(surge, 2 * np.pi * 0.5, 2 * np.pi * 3.0, xtol=1e-13, rtol=1e-14)
    assert point.solved["propeller.speed"] == pytest.approx(n_root, rel=1e-12)
    assert point.solved["propeller.speed"] * 30 / np.pi == pytest.approx(105.017, abs=5e-4)  # vessel check's
    assert point.residual < 1e-12
    assert [point[k] for k in ("u", "v", "w", "p", "q", "r")] == pytest.approx([U, 0, 0, 0, 0, 0], abs=0)
    for k in ("z", "phi", "theta"):
        assert point[k] == pytest.approx(model.outputs(0.0, s0, p0).full().ravel()[model.channel_index(k)]
                                         if k != "z" else s0[model.states.index_of("z")], abs=1e-15), k
    # the held DOFs need not balance: the hull's resistance, below G, trims the ship (a steady state frees trim)
    assert abs(sum(tau[4] for tau in point.force_table().values())) > 1e6  # N m


def test_straight_run_speed_at_a_propeller_speed_inverts_the_self_propulsion_point():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    U = 13.0 * KN
    n = self_propulsion_speed(model, U)
    p = model.parameter_values({model.first_force("propeller").parameter("speed"): n})
    run = SteadyProblem(model, ("speed",), t=model.simulation.t_start, straight_run=True).solve(p)
    assert run["u"] == pytest.approx(U, rel=1e-10)


def test_straight_run_solves_one_control_and_names_the_propeller():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    with pytest.raises(AnalysisError, match="a straight run solves for one of"):
        SteadyProblem(model, ("rudder",), straight_run=True)
    with pytest.raises(shipsym.ScenarioError, match=r"forces\.rudder: .*a propeller model named 'rudder'"):
        self_propulsion_point(model, 7.0, propeller="rudder")
    assert self_propulsion_speed(model, 7.0, propeller="propeller") == self_propulsion_speed(model, 7.0)


def test_the_rudder_that_holds_the_heading_holds_it():
    """The free §3.3 ship with the solved rudder angle, started in its equilibrium, keeps its heading."""
    free = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml"))
    eq = solve_equilibrium(free, solve=("rudder",))
    delta = eq.solved["rudder.command_angle"]
    assert 0 < np.degrees(delta) < 5  # a small starboard angle against the wind's yaw moment
    sc = shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml", overrides={
        "forces.rudder.command": {"type": "constant", "angle": f"{delta!r} rad"},
        "forces.rudder.initial_angle": f"{delta!r} rad", "simulation.t_end": "200 s"})
    model = shipsym.ShipModel(sc)
    velocity = {k: f"{eq[k]!r} {'m/s' if k in 'uvw' else 'rad/s'}" for k in ("u", "v", "w", "p", "q", "r")}
    initial = {**velocity, "z": f"{eq['z']!r} m", "phi": f"{eq['phi']!r} rad", "theta": f"{eq['theta']!r} rad"}
    run = shipsym.simulate(model, initial=initial, progress=False)
    assert np.max(np.abs(np.degrees(run["psi"]))) < 1e-3  # an unstable ship: only round-off grows
    assert run["u"][-1] == pytest.approx(eq["u"], rel=1e-6)


def test_no_equilibrium_within_the_controls_is_a_clear_error():
    sc = shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml", overrides={"forces.rudder.area": "0.5 m^2"})
    with pytest.raises(AnalysisError, match="no steady state found"):
        solve_equilibrium(shipsym.ShipModel(sc), solve=("rudder",))
    with pytest.raises(AnalysisError, match="cannot solve for 'flaps'"):
        solve_equilibrium(shipsym.ShipModel(sc), solve=("flaps",))


def test_heading_forced_by_option_is_the_yaw_moment_scenario():
    """`--heading-forced` on the free §3.3 ship gives the steady mu of forced_heading_yaw_moment.yaml."""
    from shipsym.analysis.equilibrium import with_heading_forced

    free = shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml")
    forced = solve_equilibrium(shipsym.ShipModel(with_heading_forced(free)))
    committed = solve_equilibrium(
        shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_yaw_moment.yaml"))
    )
    assert forced["mu_psi"] == pytest.approx(committed["mu_psi"], rel=1e-9)
    assert abs(forced["mu_psi"]) > 1e6  # N m: the sails' unbalanced yaw moment
    with pytest.raises(AnalysisError, match="not both"):
        solve_equilibrium(shipsym.ShipModel(free), solve=("rpm", "speed"), speed=8.0)
    assert solve_equilibrium(shipsym.ShipModel(free), solve=("rudder", "speed"))["u"] == pytest.approx(
        solve_equilibrium(shipsym.ShipModel(free), solve=("rudder",))["u"], rel=1e-12)


def _servo_turn_3dof(angle: str):
    """The full-scale KVLCC2 with the default 0.5 s servo, heave, roll and pitch forced (3 DOF), a constant
    rudder command and the 15.5 kn self-propulsion speed."""
    from shipsym.loading.transforms import horizontal_only

    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml", overrides={
        "forces.rudder.servo_time_constant": "0.5 s", "forces.rudder.command": {"type": "constant", "angle": angle}})
    return shipsym.ShipModel(horizontal_only(sc))


def test_a_saturated_servo_is_not_a_steady_state():
    """The 20 deg steady turn with the rate-limited servo equals the end of a 3000 s run to 1e-6: the rudder at
    its command, not moving at its rate limit (it was reported at 2.37 deg, r 0.188 deg/s)."""
    model = _servo_turn_3dof("20 deg")
    eq = solve_equilibrium(model)
    assert np.degrees(eq["rudder_delta"]) == pytest.approx(20.0, abs=1e-9)
    run = shipsym.simulate(model, t_end=3000.0, progress=False)
    for name in ("u", "v", "r"):
        assert run[name][-1] == pytest.approx(eq[name], rel=1e-6), name
    assert np.degrees(eq["r"]) == pytest.approx(0.4057, abs=1e-4)
    assert eq["z"] == pytest.approx(0.0, abs=1e-12)  # forced heave at its prescription (mu_z is then unique)


def test_every_turn_from_straight_to_hard_over_is_found():
    """Every constant rudder command from -35 to 35 deg in 1 deg steps has its steady turn (continuation where
    Newton does not reach it from the straight course): every rate zero, the rudder at its command, the turn
    tighter as the rudder goes over and slower."""
    from shipsym.analysis.equilibrium import SteadyProblem

    model = _servo_turn_3dof("0 deg")
    problem = SteadyProblem(model)
    k = model.parameters.index("rudder.command_angle")
    turns = {}
    for angle in range(-35, 36):
        p = model.parameter_values()
        p[k] = np.radians(angle)
        eq = problem.solve(p)
        s_dot = model.rhs(model.simulation.t_end, eq.s, eq.p).full().ravel()
        assert np.max(np.abs(s_dot[13:])) < 1e-12, angle  # the rudder does not move
        assert np.degrees(eq["rudder_delta"]) == pytest.approx(angle, abs=1e-9)
        turns[angle] = (np.degrees(eq["r"]), eq["u"])
    for side in (1, -1):
        rates = [side * turns[side * a][0] for a in range(1, 36)]
        speeds = [turns[side * a][1] for a in range(1, 36)]
        assert np.all(np.diff(rates) > 0) and rates[0] > 0, side
        assert np.all(np.diff(speeds) < 0), side
    # a port hard-over turn against its run
    run = shipsym.simulate(_servo_turn_3dof("-35 deg"), t_end=3000.0, progress=False)
    assert np.degrees(run["r"][-1]) == pytest.approx(turns[-35][0], rel=1e-6)


def test_trim_and_equilibrium_beyond_the_models_validity_warn(capsys):
    """`trim` and `equilibrium` at 100 kn: the root is printed with a one-line warning naming the hull's Froude
    number range; at 15.5 kn nothing is said."""
    from shipsym.cli import main

    stbd = str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    assert main(["trim", stbd, "--speed", "100 kn"]) == 0
    err = capsys.readouterr().err
    assert "warning: mmg_hull: Froude number U/sqrt(g Lpp) = 0.9182 is outside its range of validity [0, 0.25]" in err
    assert main(["equilibrium", stbd, "--solve", "rudder,rpm", "--speed", "100 kn"]) == 0
    assert "Froude number" in capsys.readouterr().err
    assert main(["trim", stbd]) == 0
    assert "warning" not in capsys.readouterr().err


def test_summaries_are_short_and_datasets_carry_the_result_attributes():
    """repr of an Equilibrium and a Linearisation: at most 10 lines; to_dataset() has the state, the solved
    control with its unit, and the attributes every result file carries."""
    from shipsym.analysis.stability import linearisations

    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml"))
    eq = solve_equilibrium(model, solve=("rudder",))
    assert 2 <= len(repr(eq).splitlines()) <= 10
    ds = eq.to_dataset()
    assert float(ds["u"]) == pytest.approx(eq["u"]) and ds["u"].attrs["units"] == "m/s"
    assert float(ds["solved_rudder.command_angle"]) == eq.solved["rudder.command_angle"]
    assert ds["solved_rudder.command_angle"].attrs["units"] == "rad"
    for key in ("title", "software", "shipsym_version", "scenario", "conventions"):
        assert key in ds.attrs, key
    for lin in linearisations(eq):
        assert len(repr(lin).splitlines()) <= 10
        lds = lin.to_dataset()
        np.testing.assert_array_equal(lds["A"].values, lin.A)
        assert list(lds["state"].values) == list(lin.states) and lds.attrs["side"] == lin.side
