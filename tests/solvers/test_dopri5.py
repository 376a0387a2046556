"""DOPRI5 with its step loop in compiled code: exact answers, dense output, breakpoints, errors."""
import casadi as ca
import numpy as np
import pytest

from shipsym.solvers.dopri5 import dense_output
from shipsym.errors import ScenarioError
from shipsym.core.kinematics import rotation_body_to_ned
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_scenario
from shipsym.loading.transforms import horizontal_only
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS, damped_oscillator, scenario_with



def test_heave_decay_matches_the_damped_oscillator_to_the_tolerance():
    model = scenario_with("floating_box.yaml", add={"simulation.solver": "dopri5", "simulation.rtol": 1e-9,
                                                    "simulation.atol": 1e-11}, remove=("initial.phi",))
    sc = model.scenario
    res = simulate(model, progress=False)
    hydro = next(f for f in sc.forces if f.kind == "linear_hydrostatics")
    damp = next(f for f in sc.forces if f.kind == "linear_damping")
    m = sc.vessel.mass + sc.vessel.added_mass[2, 2]
    exact = damped_oscillator(
        res.t, 0.05, m, damp.inputs.B[2, 2], sc.environment.rho * sc.environment.g * hydro.inputs.waterplane[0]
    )
    # outputs between the steps come from the continuous extension (2400 outputs, about 1000 steps)
    assert res.steps < len(res.t) / 2
    assert np.max(np.abs(res.states[:, 2] - exact)) <= 1e-8 * 0.05


def test_torque_free_body_conserves_angular_momentum_and_energy():
    model = scenario_with("torque_free_body.yaml", add={"simulation.solver": "dopri5", "simulation.rtol": 1e-11,
                                                        "simulation.atol": 1e-11})
    I = model.scenario.vessel.inertia
    res = simulate(model, progress=False)
    w, q = res.states[:, 10:13], res.states[:, 3:7]
    R = np.array([rotation_body_to_ned(ca.DM(qq / np.linalg.norm(qq))).full() for qq in q])
    H = np.einsum("nij,jk,nk->ni", R, I, w)
    E = 0.5 * np.einsum("ni,ij,nj->n", w, I, w)
    assert np.max(np.abs(E / E[0] - 1)) <= 1e-8
    assert np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0]) <= 1e-8
    # no |q| stabilisation with an adaptive solver: the error control alone keeps |q| = 1
    assert res.p[model.parameters.index("numerics.quaternion_gain")] == 0.0
    assert np.max(np.abs(np.linalg.norm(q, axis=1) - 1)) <= 1e-8


def test_dense_output_reproduces_a_quartic_and_the_step_ends():
    # one step from t = 2, h = 4, of the polynomial form the continuous extension uses
    ns = 2
    r = np.array([[1.0, -2.0], [0.5, 3.0], [0.25, -1.0], [2.0, 0.0], [-1.0, 4.0]])
    rec = np.concatenate([[1.0, 2.0, 4.0], r.ravel()])[None, :]
    t = np.array([2.0, 3.0, 6.0])
    th = (t - 2.0) / 4.0
    exact = r[0] + th[:, None] * (r[1] + (1 - th[:, None]) * (r[2] + th[:, None] * (r[3] + (1 - th[:, None]) * r[4])))
    np.testing.assert_allclose(dense_output(rec, ns, t), exact, rtol=1e-15)
    np.testing.assert_allclose(dense_output(rec, ns, t)[[0, 2]], [r[0], r[0] + r[1]], rtol=1e-15)


def test_turning_circle_agrees_with_cvodes_and_stops_at_the_rudder_breakpoints():
    model = ShipModel(horizontal_only(load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")))
    p = model.parameter_values()
    # the ideal actuator: the ramp starts at the command time and ends after 35 deg / 2.34 deg/s
    np.testing.assert_allclose(model.breakpoints(p).full().ravel(), [10.0, 10.0 + 35 / 2.34])
    a = simulate(model, solver="dopri5", progress=False)
    b = simulate(model, solver="cvodes", progress=False)
    assert a.steps < 150
    # two integrations at rtol = 1e-8: global errors of ~1e-4 m on a ~3 km track
    np.testing.assert_allclose(a.states[:, :2], b.states[:, :2], rtol=0, atol=5e-4)
    delta = a.outputs[:, [c.name for c in model.channels].index("rudder_delta")]
    exact = np.radians(np.clip(2.34 * (a.t - 10.0), 0.0, 35.0))
    np.testing.assert_allclose(delta, exact, rtol=0, atol=1e-12)


def test_zigzag_is_refused_by_the_adaptive_solver():
    model = ShipModel(load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml"))
    with pytest.raises(ValueError, match="switching logic"):
        simulate(model, solver="dopri5", progress=False)


def test_ideal_actuator_needs_a_time_based_command():
    with pytest.raises(ScenarioError, match=r"forces\[5\]\.servo_time_constant.*ideal actuator"):
        scenario_with("kvlcc2_turning_35_stbd.yaml",
                      set={"forces.rudder.command": {"type": "autopilot", "heading": "10 deg", "kp": 2}})


def test_a_non_finite_right_hand_side_stops_dopri5_with_its_cause(towed_box):
    """A NaN in the right-hand side is never accepted by the error test: the integration stops at once naming
    the first non-finite term (it used to reject steps forever at an unchanged step size)."""
    import time

    from shipsym.errors import DivergenceError
    from shipsym.solvers.dopri5 import integrate

    p = towed_box.parameter_values()
    s0 = towed_box.initial_state(p)
    s0[8] = np.nan  # sway velocity
    tic = time.perf_counter()
    with pytest.raises(DivergenceError, match="not finite at t = 0 s: the state v is not finite"):
        integrate(towed_box, s0, p, 0.0, np.array([1.0, 2.0]), 1e-8, 1e-8)
    assert time.perf_counter() - tic < 30


def test_a_step_count_limit_names_the_cause(towed_box):
    from shipsym.errors import DivergenceError
    from shipsym.solvers.dopri5 import integrate

    p = towed_box.parameter_values()
    with pytest.raises(DivergenceError, match="more than 50 steps"):
        integrate(towed_box, towed_box.initial_state(p), p, 0.0, np.linspace(1, 100, 100), 1e-12, 1e-12, max_steps=50)
