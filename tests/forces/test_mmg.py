"""MMG hull, propeller and rudder against the MMG standard method written out independently."""
import numpy as np
import pytest
import yaml

from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_scenario, parse_scenario
from shipsym.loading.transforms import horizontal_only
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS

VESSEL = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())
HULL = VESSEL["models"]["mmg_hull"]
L, B, D_RAFT, X_G = 320.0, 58.0, 20.8, 11.2


def mmg_hull_force(u, v_m, r, rho, L, d, resistance=True, eps=0.0):
    """X_H, Y_H, N_H (midship) of Yasukawa & Yoshimura (2015); eps: the model's regularisation of U."""
    U = np.sqrt(u**2 + v_m**2 + eps**2)
    v, rp = v_m / U, r * L / U
    c = HULL
    X = (
        (-c["R_0"] if resistance else 0)
        + c["X_vv"] * v**2
        + c["X_vr"] * v * rp
        + c["X_rr"] * rp**2
        + c["X_vvvv"] * v**4
    )
    Y = (c["Y_v"] * v + c["Y_r"] * rp + c["Y_vvv"] * v**3 + c["Y_vvr"] * v**2 * rp + c["Y_vrr"] * v * rp**2
         + c["Y_rrr"] * rp**3)
    N = (c["N_v"] * v + c["N_r"] * rp + c["N_vvv"] * v**3 + c["N_vvr"] * v**2 * rp + c["N_vrr"] * v * rp**2
         + c["N_rrr"] * rp**3)
    q = 0.5 * rho * L * d * U**2
    return q * X, q * Y, q * L * N


def test_bare_hull_oblique_towing_extra_force_is_minus_mmg_hull_force_at_15_deg():
    model = ShipModel(load_scenario(SCENARIOS / "oblique_towing_bare_hull.yaml"))
    res = simulate(model, progress=False)
    names = [c.name for c in model.channels]
    lam, rho, U = 110.0, 1000.0, 0.763
    beta = np.radians(15)
    X, Y, N_mid = mmg_hull_force(U * np.cos(beta), -U * np.sin(beta), 0.0, rho, L / lam, D_RAFT / lam)
    N_G = N_mid - (X_G / lam) * Y
    got = {c: res.outputs[-1, names.index(f"extra_force_{c}")] for c in "XYN"}
    assert got["X"] == pytest.approx(-X, rel=1e-3)
    assert got["Y"] == pytest.approx(-Y, rel=1e-3)
    assert got["N"] == pytest.approx(-N_G, rel=1e-3)
    assert np.all(res.outputs[:, names.index("extra_force_Z")] == 0)
    assert np.all(res.outputs[:, names.index("extra_force_M")] == 0)


def _three_dof_hull_model():
    text = """
name: hull_only
vessel: {file: vessels/kvlcc2.yaml}
forces:
  - {model: gravity}
  - {model: linear_hydrostatics}
  - {model: mmg_hull, resistance: mmg}
initial: {u: 15 kn}
simulation: {t_end: 10 s, dt: 0.1 s}
"""
    return ShipModel(horizontal_only(parse_scenario(text, SCENARIOS / "hull_only.yaml")))


def test_three_dof_accelerations_equal_the_mmg_equations_of_motion():
    """(m + m_x) u_dot - (m + m_y) v_m r - x_G m r^2 = X_H, (m + m_y) v_m_dot + (m + m_x) u r + x_G m r_dot = Y_H,
    (I_zG + x_G^2 m + J_z) r_dot + x_G m (v_m_dot + u r) = N_H — with no Munk term added to N_H."""
    model = _three_dof_hull_model()
    p = model.parameter_values()
    rho = 1025.0
    m = VESSEL_MASS = 320415e3
    Izz = m * 80.0**2
    k = 0.5 * rho * L**2 * D_RAFT
    m_x, m_y, J_z = k * HULL["m_x"], k * HULL["m_y"], k * L**2 * HULL["J_z"]
    M = np.array([[m + m_x, 0, 0], [0, m + m_y, X_G * m], [0, X_G * m, Izz + X_G**2 * m + J_z]])
    rng = np.random.default_rng(5)
    for _ in range(10):
        u, v_m, r = 7.0 + rng.normal(), rng.normal() * 1.5, rng.normal() * 0.005
        s = model.initial_state(p)
        s[7:13] = [u, v_m + X_G * r, 0, 0, 0, r]  # V_u holds the velocity of G
        ds = model.rhs(0.0, s, p).full().ravel()
        u_dot, vG_dot, r_dot = ds[7], ds[8], ds[12]
        X, Y, N = mmg_hull_force(u, v_m, r, rho, L, D_RAFT, eps=1e-3 * np.sqrt(9.81 * L))
        rhs = np.array([X + (m + m_y) * v_m * r + X_G * m * r**2, Y - (m + m_x) * u * r, N - X_G * m * u * r])
        expected = np.linalg.solve(M, rhs)
        np.testing.assert_allclose([u_dot, vG_dot - X_G * r_dot, r_dot], expected, rtol=1e-9, atol=1e-15)
    assert VESSEL_MASS == pytest.approx(1025 * 312600, rel=1e-6)


def test_forces_stay_finite_at_rest_and_with_a_locked_propeller():
    sc = load_scenario(SCENARIOS / "oblique_towing.yaml")  # propeller at 0 rpm
    model = ShipModel(sc)
    p = model.parameter_values()
    s = model.initial_state(p)
    s[7:13] = 0.0
    assert np.all(np.isfinite(model.rhs(0.0, s, p).full()))
    assert np.all(np.isfinite(model.outputs(0.0, s, p).full()))


def test_turning_circle_six_and_three_dof_agree():
    from shipsym.analysis.manoeuvres import turning_indices
    from shipsym.io.results import simulation_dataset

    sc = load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    six = turning_indices(simulation_dataset(simulate(ShipModel(sc), progress=False)), L)
    three = turning_indices(simulation_dataset(simulate(ShipModel(horizontal_only(sc)), progress=False)), L)
    for key in ("advance", "transfer", "tactical_diameter"):
        assert six.values[key] == pytest.approx(three.values[key], rel=1e-2)
    # published MMG predictions for KVLCC2 (Yasukawa & Yoshimura 2015): advance ~3.1 L, tactical diameter ~3.1-3.3 L
    assert 2.8 < six.values["advance"] < 3.5
    assert 2.8 < six.values["tactical_diameter"] < 3.6
    assert all(ok for _, _, ok in six.criteria.values())


def test_turning_scenarios_run_at_the_self_propulsion_rpm():
    from shipsym.analysis.equilibrium import self_propulsion_speed

    for name in ("kvlcc2_turning_35_stbd", "kvlcc2_turning_35_port", "kvlcc2_zigzag_10_stbd", "kvlcc2_zigzag_20_stbd"):
        model = ShipModel(load_scenario(SCENARIOS / f"{name}.yaml"))
        n = self_propulsion_speed(model, 15.5 * 1852 / 3600)
        assert model.parameter_values()[model.parameters.index("propeller.speed")] == pytest.approx(n, rel=5e-4)
    # the public note for the 7 m model: about 11.85 rps at 1.179 m/s, i.e. this rpm Froude-scaled
    assert n / (2 * np.pi) * np.sqrt(320 / 7) == pytest.approx(11.85, rel=5e-3)


def test_zigzag_switches_the_rudder_at_the_heading_threshold():
    from shipsym.io.results import simulation_dataset

    ds = simulation_dataset(
        simulate(ShipModel(load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")), progress=False)
    )
    cmd = np.sign(ds["rudder_delta_command"].values)
    psi = np.degrees(ds["psi"].values)
    switches = np.nonzero(np.diff(cmd) != 0)[0][1:]  # the first change is the execute from 0
    assert len(switches) >= 3
    for i in switches:
        assert abs(psi[i]) < 10.0 <= abs(psi[i + 1])  # the heading change crossed +-10 deg in that output step


@pytest.mark.parametrize("coriolis, induced, expected", [(True, False, (-7.6, -51.7)), (False, False, (-6.4, -36.0)),
                                                        (True, True, (-9.0, -59.0))])
def test_coriolis_and_induced_drag_switches_reproduce_the_independent_check(coriolis, induced, expected):
    """The §3.3 free-heading drift at 300 s and 600 s against an independent 3-DOF MMG, Holtrop-Mennen and sail
    implementation (issue 11): -7.6/-51.7 deg as the MMG standard without induced drag, -6.4/-36 deg without the
    added-mass Coriolis terms, -9.0/-59 deg with the ORC induced drag (h_eff 50 m)."""
    import shipsym
    from shipsym.studies.common import heading_deg, value_at

    sc = shipsym.load_scenario(SCENARIOS / "forced_heading_free.yaml", overrides={
        "forces.mmg_hull.added_mass_coriolis": coriolis, "forces.sails.induced_drag": induced,
        "simulation.t_end": "600 s"})
    psi = heading_deg(shipsym.simulate(shipsym.ShipModel(sc), progress=False).to_dataset()).to_dataset(name="psi")
    assert value_at(psi, "psi", 300.0) == pytest.approx(expected[0], abs=2.0)
    assert value_at(psi, "psi", 600.0) == pytest.approx(expected[1], abs=2.0)


def test_the_paper_setup_scenario_reproduces_the_independent_check():
    """No Coriolis terms, the Table 1 rudder, R'_0 and the table's sail drag: -4.7/-19 deg at 300/600 s."""
    import shipsym
    from shipsym.studies.common import heading_deg, value_at

    sc = shipsym.load_scenario(
        SCENARIOS / "forced_heading_free_paper_setup.yaml", overrides={"simulation.t_end": "600 s"}
    )
    assert sc.force("rudder").inputs.geom["area"] == pytest.approx(0.00133 * 320**2, rel=1e-3)
    psi = heading_deg(shipsym.simulate(shipsym.ShipModel(sc), progress=False).to_dataset()).to_dataset(name="psi")
    assert value_at(psi, "psi", 300.0) == pytest.approx(-4.7, abs=2.0)
    assert value_at(psi, "psi", 600.0) == pytest.approx(-19.0, abs=2.0)


def test_model_scale_turning_matches_the_independent_run_at_the_same_propeller_speed():
    """The YY2015 model (7 m, 10.4 rps): +35 deg advance 3.23 L, tactical diameter 3.22 L (an independent run)."""
    import shipsym
    from shipsym.analysis.manoeuvres import turning_indices

    sc = shipsym.load_scenario(SCENARIOS / "yy2015" / "kvlcc2_turning_35_stbd.yaml")
    assert sc.vessel.particular("lpp", "vessel") == pytest.approx(7.0, rel=1e-4)
    ds = shipsym.simulate(shipsym.ShipModel(sc), progress=False).to_dataset()
    ind = turning_indices(ds, 7.0).values
    assert ind["advance"] == pytest.approx(3.23, rel=0.01)
    assert ind["tactical_diameter"] == pytest.approx(3.22, rel=0.01)
