import casadi as ca
import numpy as np
import pytest

from shipsym.errors import ForcingError
from shipsym.core.forcing import (
    ForcingLayout,
    dof_acceleration_terms_autodiff,
    dof_acceleration_terms_closed_form,
    forcing_matrix,
    forcing_rhs,
    solve_forcing,
    solve_forcing_reduced,
)
from shipsym.core.kinematics import normalised
from shipsym.solvers.simulate import simulate

from ..conftest import scenario_with


def test_closed_form_lambda_sigma_equals_automatic_differentiation():
    X, V, rG = ca.SX.sym("X", 7), ca.SX.sym("V", 6), ca.SX.sym("r", 3)
    A1, B1 = dof_acceleration_terms_closed_form(normalised(X[3:7]), V, rG)
    A2, B2 = dof_acceleration_terms_autodiff(X, V, rG)
    f = ca.Function("f", [X, V, rG], [A1, B1, A2, B2])
    rng = np.random.default_rng(42)
    for _ in range(200):
        q = rng.normal(size=4)
        q *= rng.uniform(0.9, 1.1) / np.linalg.norm(q)  # not exactly unit: both normalise
        x = np.r_[rng.normal(size=3) * 100, q]
        a1, b1, a2, b2 = (m.full() for m in f(x, rng.normal(size=6), rng.normal(size=3) * 10))
        assert np.max(np.abs(a1 - a2)) <= 1e-10 * max(1, np.abs(a1).max())
        assert np.max(np.abs(b1 - b2)) <= 1e-10 * max(1, np.abs(b1).max())


def test_reduced_solve_equals_full_eq31():
    rng = np.random.default_rng(1)
    layout = ForcingLayout((0, 1, 3, 5))
    A, Minv = rng.normal(size=(6, 6)), np.linalg.inv(rng.normal(size=(6, 6)) + 5 * np.eye(6))
    T = rng.normal(size=(6, 4))
    V_dot, B, target = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
    target[[2, 4]] = 0
    c = 0.93
    rhs = forcing_rhs(ca.DM(target), c, ca.DM(A), ca.DM(V_dot), ca.DM(B))
    W = forcing_matrix(ca.DM(A), ca.DM(Minv), ca.DM(T), layout.T_Xi_lambda(), c)
    lam, mu_full = solve_forcing(W, rhs, 2)
    mu_red = solve_forcing_reduced(ca.DM(A), ca.DM(Minv), ca.DM(T), rhs, layout)
    np.testing.assert_allclose(mu_red.full(), mu_full.full(), rtol=1e-12, atol=1e-12)


def test_paper_literal_eq39_is_refused_naming_dof_and_column():
    # Eq. 39 as printed: columns along X, Y, K and M; nothing along N, so yaw cannot be forced
    model = scenario_with("towed_box.yaml", set={"forcing.extra_force": ["force_x", "force_y", "moment_k", "moment_m"]})
    with pytest.raises(ForcingError) as err:
        simulate(model, progress=False)
    msg = str(err.value)
    assert "forced DOF(s) psi cannot" in msg and "column 4 (moment_m) acts along the free DOF theta" in msg


def test_forced_dofs_start_on_prescription(towed_box):
    s0 = towed_box.initial_state()
    xi_dot = towed_box.dof_rate_map(s0, towed_box.parameter_values()).full() @ s0[7:13]
    np.testing.assert_allclose(xi_dot[[0, 1, 3, 5]], [1.5 * 1852 / 3600, 0, 0, 0], atol=1e-14)
    assert s0[2] == 0.1  # free heave from the scenario


@pytest.mark.parametrize("stabilised", [False, True])
def test_forced_dofs_follow_prescription_over_10000_steps(stabilised):
    # harmonic sway and yaw plus a ramp in x: the forced DOFs must stay on the prescription
    model = scenario_with(
        "towed_box.yaml",
        set={"forcing.dofs.y": {"motion": "harmonic", "amplitude": "2 m", "period": "30 s"},
             "forcing.dofs.psi": {"motion": "harmonic", "mean": "15 deg", "amplitude": "5 deg", "period": "40 s"},
             "simulation.output_step": "0.02 s"},
        add={"forcing.stabilisation": {"natural_period": "5 s", "damping_ratio": 1}} if stabilised else None)
    res = simulate(model, progress=False)
    assert res.steps == 10000
    names = [c.name for c in model.channels]
    for dof in ("x", "y", "phi", "psi"):
        sim = res.outputs[:, names.index(dof)] if dof in ("phi", "psi") else res.states[:, "xyz".index(dof)]
        err = np.max(np.abs(sim - res.outputs[:, names.index(f"{dof}_prescribed")]))
        assert err <= 1e-9, (dof, err)


def test_autodiff_and_closed_form_runs_agree():
    a = simulate(scenario_with("towed_box.yaml"), progress=False)
    b = simulate(scenario_with("towed_box.yaml", set={"forcing.derivation": "autodiff"}), progress=False)
    np.testing.assert_allclose(a.states, b.states, rtol=0, atol=1e-9)


def test_input_motion_is_value_rate_and_acceleration_held_to_second_order():
    """`motion: input` (a co-simulation input): psi(t) = value + rate t + acceleration t^2 / 2 from t = 0, its
    three numbers parameters an FMU sets while it runs."""
    model = scenario_with(
        "towed_box.yaml",
        set={"forcing.dofs.psi": {"motion": "input", "value": "15 deg", "rate": "0.5 deg/s",
                                  "acceleration": "-0.02 deg/s^2"}})
    names = model.parameters.names
    assert {"forcing.psi.value", "forcing.psi.rate", "forcing.psi.acceleration",
            "forcing.psi.reference_time"} <= set(names)
    res = simulate(model, progress=False)
    t = res.t
    expected = np.radians(15 + 0.5 * t - 0.01 * t**2)
    assert np.abs(res["psi_prescribed"] - expected).max() < 1e-12
    assert np.abs(np.unwrap(res["psi"]) - expected).max() < 1e-9
    later = simulate(model, progress=False, parameters={"forcing.psi.reference_time": 5.0})
    assert later["psi_prescribed"][0] == pytest.approx(np.radians(15 - 2.5 - 0.01 * 25))
