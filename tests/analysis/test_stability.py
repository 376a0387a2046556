"""Exact linearisation, course stability and spiral tests, against finite differences, time-domain runs and
each other (issue 13)."""
import casadi as ca
import numpy as np
import pytest

import shipsym
from shipsym.analysis.equilibrium import solve_equilibrium
from shipsym.analysis.stability import (
    LinearModel,
    analyse_stability,
    exponential_growth_rate,
    linear_response,
    linearisations,
    modal_amplitude,
    reverse_spiral,
    with_fixed_rudder,
)
from shipsym.core.forcing import dof_rates
from shipsym.core.kinematics import quaternion_from_euler
from shipsym.errors import AnalysisError
from shipsym.solvers.base import TimeGrid
from shipsym.solvers.compiled import compile_functions
from shipsym.solvers.rk4 import RK4

from ..conftest import SCENARIOS, edited_scenario


@pytest.fixture(scope="module")
def sailing():
    """The free §3.3 ship (wind and sails) in its straight-course steady state, rudder solved."""
    model = shipsym.ShipModel(with_fixed_rudder(shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml")))
    return solve_equilibrium(model, solve=("rudder",))


def calm_kvlcc2(rudder_area_factor: float = 1.0) -> shipsym.ShipModel:
    """The full-scale KVLCC2 in calm water at 15.5 kn (the turning-circle scenario), rudder held."""
    sc = with_fixed_rudder(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    rudder = sc.force("rudder")
    return shipsym.ShipModel(
        sc.with_force(
            rudder.replace(geom={**rudder.inputs.geom, "area": rudder.inputs.geom["area"] * rudder_area_factor})
        )
    )


def test_jacobian_equals_central_differences_of_the_compiled_rhs(sailing):
    model = sailing.model
    linear = LinearModel(model)
    e0 = linear.state_of(sailing)
    A, _ = linear.jacobians(e0, sailing.p)
    rhs = compile_functions([model.rhs], "test_stability_rhs")["rhs"]
    cog = sailing.p[[model.parameters.index(f"vessel.cog[{i}]") for i in range(3)]]

    def e_dot(e: np.ndarray) -> np.ndarray:
        q = ca.DM(quaternion_from_euler(*e[1:4])).full().ravel()
        s = np.concatenate([[0.0, 0.0, e[0]], q, e[4:]])
        sd = rhs(0.0, s, sailing.p).full().ravel()
        rates = ca.DM(dof_rates(ca.DM(q), ca.DM(e[4:10]), ca.DM(cog))).full().ravel()
        return np.concatenate([[sd[2]], rates[3:6], sd[7:]])

    U, L = sailing["u"], 320.0
    scale = np.array([L, 1, 1, 1, U, U, U, U / L, U / L, U / L] + [1.0] * (len(e0) - 10))
    h = 1e-6 * scale
    fd = np.column_stack([(e_dot(e0 + h[j] * np.eye(len(e0))[j]) - e_dot(e0 - h[j] * np.eye(len(e0))[j])) / (2 * h[j])
                          for j in range(len(e0))])
    # compared column by column in the state scales, relative to the largest entry
    err = np.abs(fd - A) * scale[None, :] / scale[:, None]
    assert np.max(err) <= 1e-6 * np.max(np.abs(A) * scale[None, :] / scale[:, None])


def test_the_linearisation_predicts_the_free_heading_drift(sailing):
    """§3.3 ship started at its settled speed with the rudder at 0: the linear response (all modes) follows the
    nonlinear run's heading, the growth rate fitted over the first 300 s agrees within 10 %, and the run's
    course-mode amplitude grows at the eigenvalue's rate within 10 %."""
    (lin,) = linearisations(sailing)  # leeway and rudder angle: away from the kink
    assert lin.modes[0].name == "sway-yaw" and lin.modes[0].growth_rate > 0
    assert lin.course is not None and not lin.course.stable
    model = sailing.model
    p = sailing.p.copy()
    p[model.parameters.index("rudder.command_angle")] = 0.0
    p[model.parameters.index("numerics.quaternion_gain")] = 1.0
    grid = TimeGrid.between(0.0, 300.0, 1.0)
    out = RK4(dt=0.1).prepare(model, grid, True, None)(sailing.s, p, lambda n: None)
    t = grid.times
    psi = np.r_[sailing["psi"], out.outputs[:, model.channel_index("psi")]] - sailing["psi"]
    du = [-sailing.solved["rudder.command_angle"], 0.0]
    psi_lin = linear_response(lin, du, t)[:, lin.states.index("psi")]
    assert abs(np.degrees(psi[-1])) > 10  # a drift well beyond round-off
    assert psi_lin[-1] == pytest.approx(psi[-1], rel=0.03)
    assert exponential_growth_rate(t, psi_lin) == pytest.approx(exponential_growth_rate(t, psi), rel=0.10)
    # the eigenvalue itself: the run's departure projected on the course mode grows at its rate
    S = np.vstack([sailing.s[None, :], out.states])
    Y = np.vstack([model.outputs(0.0, sailing.s, p).full().ravel()[None, :], out.outputs])
    course = lin.modes[0]
    linear = LinearModel(model)
    amplitude = modal_amplitude(lin, course, linear.states_of(S, Y) - linear.state_of(sailing))
    assert exponential_growth_rate(t, amplitude) == pytest.approx(course.growth_rate, rel=0.10)


def test_course_stability_criterion_agrees_with_the_spiral_loop():
    """KVLCC2 at 15.5 kn is course-unstable to port (C' < 0 on that side): a hysteresis loop; with twice the
    rudder area it is stable on both sides and the loop closes."""
    for factor, unstable in ((1.0, True), (2.0, False)):
        analysis = analyse_stability(calm_kvlcc2(factor).scenario, spiral=True, hold=3600.0)
        sides = {lin.side: lin for lin in analysis.linearisations}
        assert set(sides) == {"starboard", "port"}  # the straight course sits on the gamma_R kink
        criterion_unstable = any(not lin.course.stable for lin in sides.values())
        assert criterion_unstable == unstable
        assert any(not lin.stable for lin in sides.values()) == unstable  # the eigenvalues say the same
        if unstable:
            assert sides["starboard"].course.stable and not sides["port"].course.stable
            assert np.degrees(analysis.reverse.loop_width) > 0.3
            assert np.degrees(analysis.dieudonne.loop_width) > 0.3
        else:
            assert analysis.reverse.loop_width == 0.0
            assert np.degrees(analysis.dieudonne.loop_width) < 0.01


def test_nomoto_gain_is_the_slope_of_the_reverse_spiral():
    """For the course-stable ship, K (first order) = d(psi_dot)/d(delta) of small steady turns, per side."""
    model = calm_kvlcc2(2.0)
    eq = solve_equilibrium(model, solve=("rudder",))
    sides = {lin.side: lin for lin in linearisations(eq)}
    small = reverse_spiral(model, np.array([-2e-3, 2e-3]))
    for k, side in enumerate(("port", "starboard")):
        slope = small.course_rate[k] / (small.rudder[k] - eq.solved["rudder.command_angle"])
        assert sides[side].course.K == pytest.approx(slope, rel=0.02)
        assert sides[side].course.K > 0 and sides[side].course.T > 0


def test_a_forced_ship_is_refused():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "forced_heading_perfect_rudder.yaml"))
    eq = solve_equilibrium(model)
    with pytest.raises(AnalysisError, match="forces psi"):
        linearisations(eq)


def test_a_turn_in_wind_is_not_a_steady_state():
    sc = edited_scenario("forced_heading_free.yaml", set={"forces.rudder.command.angle": "10 deg"})
    with pytest.raises(AnalysisError, match="depend on the heading"):
        solve_equilibrium(shipsym.ShipModel(sc))
