"""Integrators: CVODES against RK4; a forcing that becomes singular during the run is stopped."""
import numpy as np
import pytest

from shipsym.errors import ForcingError
from shipsym.solvers.simulate import simulate

from ..conftest import scenario_with


def test_cvodes_matches_rk4_on_the_towed_box(towed_box):
    a = simulate(towed_box, t_end=30.0, progress=False)
    b = simulate(towed_box, t_end=30.0, solver="cvodes", progress=False)
    np.testing.assert_allclose(b.t, a.t)
    np.testing.assert_allclose(b.states, a.states, rtol=0, atol=1e-6)


def test_forcing_that_becomes_singular_during_the_run_is_stopped():
    # pitch forced up to 90 deg: cos(theta) -> 0 and the Eq. 31 matrix loses rank on the way
    model = scenario_with(
        "towed_box.yaml", set={"forcing.extra_force": ["force_x", "force_y", "moment_m"]},
        add={"forcing.dofs.theta": {"motion": "smooth_step", "from": "0 deg", "to": "90 deg", "start": "1 s",
                                    "duration": "10 s"}},
        remove=("forcing.dofs.phi", "forcing.dofs.psi"))
    with pytest.raises(
        ForcingError, match=r"forcing became singular at t = [0-9.]+ s: the motion of forced DOF\(s\) theta"
    ):
        simulate(model, progress=False)


@pytest.mark.slow
def test_wave_case_time_step_is_converged():
    # the paper's §3.3 in waves with the heading forced by the perfect rudder: the scenario's RK4 step
    # (0.25 s, 32 steps per wave period) against a 5x smaller one
    from shipsym.core.model import ShipModel
    from shipsym.loading.scenario_file import load_scenario

    from ..conftest import SCENARIOS

    model = ShipModel(load_scenario(SCENARIOS / "forced_heading_waves_perfect_rudder.yaml"))
    sim = model.simulation
    assert sim.dt == 0.25
    coarse = simulate(model, t_end=120.0, progress=False)
    fine = simulate(model, t_end=120.0, dt=0.05, progress=False)
    np.testing.assert_allclose(coarse.t, fine.t)
    names = [c.name for c in model.channels]
    assert np.ptp(coarse.states[60:, 2]) > 0.01  # it does heave (a 100 m wave under a 320 m hull: a few cm)
    np.testing.assert_allclose(coarse.states[:, 2], fine.states[:, 2], rtol=0, atol=2e-3)  # heave, m
    for dof in ("phi", "theta"):
        col = names.index(dof)
        np.testing.assert_allclose(coarse.outputs[:, col], fine.outputs[:, col], rtol=0, atol=np.radians(2e-3))
    # the always-wet and always-dry zones of the scenario hold, with margin
    assert np.max(coarse.outputs[:, names.index("nonlinear_hydrostatics_envelope_violation")]) < -0.5
    mu = names.index("mu_psi")
    assert np.max(np.abs(coarse.outputs[:, mu] - fine.outputs[:, mu])) <= 5e-3 * np.max(np.abs(fine.outputs[:, mu]))


def test_tangents_through_the_prepared_run_are_the_runs_derivatives(towed_box):
    """`PreparedRun.tangents`: forward AD through the prepared RK4 loop; the heave and the forcing force of the
    towed box against central differences of two runs of the same loop (its values are the run's); another
    solver, or a compiled loop, is refused by name."""
    import pytest

    from shipsym.errors import SolverError
    from shipsym.solvers.simulate import prepare

    run = prepare(towed_box, solver="rk4", t_end=5.0, compiled=False)
    name, area = "hydrostatics.waterplane_area", 200.0
    Z, dZ = run.tangents([name], ["z", "mu_x"])
    base = run.run()
    np.testing.assert_allclose(Z[0], base["z"], rtol=0, atol=1e-12)
    h = 1e-3 * area
    up, down = (run.run(parameters={name: area + d}) for d in (h, -h))
    for k, var in enumerate(("z", "mu_x")):
        central = (up[var] - down[var]) / (2 * h)
        np.testing.assert_allclose(dZ[k, :, 0], central, rtol=1e-5, atol=1e-6 * np.max(np.abs(central)))
    assert np.max(np.abs(dZ[0, :, 0])) > 0  # the heave does move with the waterplane
    with pytest.raises(SolverError, match="fixed-step RK4"):
        prepare(towed_box, solver="dopri5", t_end=2.0, compiled=False).tangents([name], ["z"])
    with pytest.raises(SolverError, match="interpreted loop"):
        prepare(towed_box, solver="rk4", t_end=2.0).tangents([name], ["z"])
