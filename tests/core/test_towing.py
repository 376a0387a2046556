"""The towed box: forced DOFs exact, tau_hat outside span(T_tau_mu) zero, steady tau_hat = -sum of forces."""
import numpy as np

from shipsym.solvers.simulate import simulate


def test_towed_box_steady_extra_force_balances_other_forces(towed_box):
    res = simulate(towed_box, progress=False)
    names = [c.name for c in towed_box.channels]
    col = lambda n: res.outputs[:, names.index(n)]  # noqa: E731
    comps = "XYZKMN"
    tau_hat = np.column_stack([col(f"extra_force_{c}") for c in comps])
    # Z and M are outside the span of T_tau_mu (X, Y, K, N): exactly zero, at every step
    assert np.all(tau_hat[:, 2] == 0.0) and np.all(tau_hat[:, 4] == 0.0)
    assert np.max(np.abs(res.states[:, 1])) <= 1e-9  # y forced to 0
    assert np.max(np.abs(col("psi") - np.radians(15))) <= 1e-9
    assert np.max(np.abs(col("phi"))) <= 1e-9
    U = 1.5 * 1852 / 3600
    assert np.max(np.abs(res.states[:, 0] - U * res.t)) <= 1e-9
    # steady state (no acceleration, no rotation): tau_hat = -(sum of the other forces)
    models = [f.name for f in towed_box.forces]
    others = sum(np.column_stack([col(f"{m}_{c}") for c in comps]) for m in models)
    scale = np.abs(tau_hat[-1]).max()
    np.testing.assert_allclose(tau_hat[-1], -others[-1], atol=1e-6 * scale)
    # the towing force balances damping, drag and the wind load at U (body axes, psi = 15 deg);
    # the steady trim (~5e-4 rad) tilts the hydrostatic force, hence rtol 1e-4
    B_lin = towed_box.forces[2].inputs.B
    B_quad = towed_box.forces[3].inputs.B
    u, v = U * np.cos(np.radians(15)), -U * np.sin(np.radians(15))
    np.testing.assert_allclose(tau_hat[-1, 0], B_lin[0, 0] * u + B_quad[0, 0] * abs(u) * u + 5e3, rtol=1e-4)
    np.testing.assert_allclose(tau_hat[-1, 1], B_lin[1, 1] * v + B_quad[1, 1] * abs(v) * v - 20e3, rtol=1e-4)
