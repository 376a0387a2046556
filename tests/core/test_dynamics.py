"""Torque-free rigid body and floating-box decay against exact answers."""
import casadi as ca
import numpy as np
import pytest


from shipsym.core.kinematics import rotation_body_to_ned
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_scenario
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS, damped_oscillator, scenario_with


def test_torque_free_body_conserves_angular_momentum_and_energy():
    model = ShipModel(load_scenario(SCENARIOS / "torque_free_body.yaml"))
    I = model.scenario.vessel.inertia
    assert np.count_nonzero(I - np.diag(np.diag(I))) == 6  # products of inertia present
    res = simulate(model, progress=False)
    w = res.states[:, 10:13]
    period = 2 * np.pi / np.linalg.norm(w[0])
    assert res.t[-1] >= 1000 * period
    q = res.states[:, 3:7]
    R = np.array([rotation_body_to_ned(ca.DM(qq / np.linalg.norm(qq))).full() for qq in q])
    H = np.einsum("nij,jk,nk->ni", R, I, w)
    E = 0.5 * np.einsum("ni,ij,nj->n", w, I, w)
    assert np.max(np.abs(E / E[0] - 1)) <= 1e-9
    assert np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0]) <= 1e-9
    # and the linear momentum: G moves in a straight line at constant speed
    v_G_ned = np.einsum("nij,nj->ni", R, res.states[:, 7:10])
    assert np.max(np.abs(v_G_ned - v_G_ned[0])) <= 1e-7 * np.linalg.norm(v_G_ned[0])




@pytest.mark.parametrize("dof", ["heave", "roll"])
def test_floating_box_decay_matches_damped_oscillator(dof):
    # one DOF displaced at a time: together, heel and heave couple at second order (phi^2 ~ 3e-4)
    model = scenario_with("floating_box.yaml", remove=("initial.phi" if dof == "heave" else "initial.z",))
    sc = model.scenario
    res = simulate(model, progress=False)
    rho, g = sc.environment.rho, sc.environment.g
    hydro = next(f for f in sc.forces if f.kind == "linear_hydrostatics")
    damp = next(f for f in sc.forces if f.kind == "linear_damping")
    awp, gmt, _, _ = hydro.inputs.waterplane
    A, m = sc.vessel.added_mass, sc.vessel.mass
    if dof == "heave":
        sim, x0 = res.states[:, 2], sc.initial.dofs["z"]
        exact = damped_oscillator(res.t, x0, m + A[2, 2], damp.inputs.B[2, 2], rho * g * awp)
    else:
        sim = res.outputs[:, [c.name for c in model.channels].index("phi")]
        x0 = sc.initial.dofs["phi"]
        exact = damped_oscillator(
            res.t, x0, sc.vessel.inertia[0, 0] + A[3, 3], damp.inputs.B[3, 3], rho * g * (m / rho) * gmt
        )
    assert np.max(np.abs(sim - exact)) <= 1e-6 * abs(x0)
    assert abs(sim[-1]) < 0.05 * abs(x0)  # it does decay over the run
