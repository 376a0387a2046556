"""The heading OCP: dynamics and constraints satisfied, re-simulation, and agreement with the forcing force."""
from dataclasses import replace

import numpy as np
import pytest
import yaml

from ocp import HeadingOCP, load_ocp_spec
from ocp.compare import compare_with_forcing
from shipsym.cli import main
from shipsym.scenario.edit import edit_mapping
from shipsym.solvers.compiled import wait_for_background_builds
from shipsym.loading.scenario_file import load_scenario
from shipsym.scenario.yamlfile import read_yaml
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS, scenario_with

DEG = np.pi / 180


@pytest.fixture(scope="module")
def solved():
    spec = replace(load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml"), horizon=120.0)
    problem = HeadingOCP(load_scenario(spec.ship), spec)
    return problem, problem.solve()


def test_the_threaded_interval_map_and_its_jacobian_are_the_serial_ones_bit_for_bit(solved):
    """IPOPT's callbacks evaluate the interval map on MAP_THREADS threads: the same numbers as one thread."""
    import casadi as ca

    problem, res = solved
    N, p = problem.N, res.p
    d = problem.model.derived(p).full()
    args = (res.states[:-1].T, res.rate[None, :], res.t[None, :-1], p, d)
    x, u = ca.MX.sym("x", *args[0].shape), ca.MX.sym("u", 1, N)
    for threads in (2, 3):
        serial, threaded = problem.F.map(N), problem.F.map(N, "thread", threads)
        jac = [ca.Function("J", [x, u], [ca.jacobian(m(x, u, *args[2:]), ca.vertcat(ca.vec(x), ca.vec(u)))])
               for m in (serial, threaded)]
        np.testing.assert_array_equal(threaded(*args).full(), serial(*args).full())
        np.testing.assert_array_equal(jac[1](*args[:2]).full(), jac[0](*args[:2]).full())


def test_a_warm_ocp_loads_its_interval_library_without_generating_it(monkeypatch):
    """Once its library is built, the OCP finds it by the model's structure, the substeps and the interval: no
    Jacobian of the interval map and no C are generated (generation would raise here); the same map."""
    from shipsym.solvers import compiled

    spec = replace(load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml"), horizon=60.0)
    first = HeadingOCP(load_scenario(spec.ship), spec)
    wait_for_background_builds()
    HeadingOCP(load_scenario(spec.ship), spec)  # takes the library from the cache and records it

    def no_generation(*args, **kwargs):
        raise AssertionError("the interval map's C was generated again")

    monkeypatch.setattr(compiled, "generate_source", no_generation)
    warm = HeadingOCP(load_scenario(spec.ship), spec)
    assert warm.code == "C -O1 (cached)"
    p = warm.model.parameter_values()
    args = (warm.model.initial_state(p), 0.01, 0.0, p, warm.model.derived(p))
    np.testing.assert_allclose(warm.F(*args).full(), first.F(*args).full(), rtol=1e-14, atol=1e-14)
    # ocp's own code is in the record's key (shipsym's digest covers shipsym's sources only): an interval map
    # built by other code does not find this library
    import ocp.heading

    monkeypatch.setattr(ocp.heading, "INTERVAL_CODE", "0" * 16)
    with pytest.raises(AssertionError, match="generated again"):
        HeadingOCP(load_scenario(spec.ship), spec)


def test_solution_satisfies_dynamics_and_constraints(solved):
    problem, res = solved
    assert res.success and res.iterations < 50
    p, d = res.p, problem.model.derived(res.p)
    x = res.states[0]
    for k in range(problem.N):  # integrate the shooting intervals from x0 with the optimal controls
        x = problem.F(x, res.rate[k], res.t[k], p, d).full().ravel()
        np.testing.assert_allclose(x / problem.scale, res.states[k + 1] / problem.scale, atol=1e-6)
    assert np.all(np.abs(res.rate) <= problem.rudder.inputs.rate * (1 + 1e-6))
    assert np.all(np.abs(res.states[:, problem.i_delta]) <= problem.rudder.inputs.max_angle * (1 + 1e-6))
    assert np.max(np.abs(res.psi())) < 0.05 * DEG


def test_resimulating_the_optimal_rudder_reproduces_the_states(solved, tmp_path):
    problem, res = solved
    delta = res.states[:, problem.i_delta]
    (tmp_path / "delta.csv").write_text("time,delta\n" + "".join(f"{t:.6f},{d:.17g}\n" for t, d in zip(res.t, delta)))
    model = scenario_with(
        "forced_heading_free.yaml",
        set={
            "forces.rudder.command": {"type": "table", "angle": {"file": f"{tmp_path}/delta.csv", "value_unit": "rad"}}
        },
        add={"forces.rudder.servo_time_constant": "0.005 s"},
    )
    sim = simulate(model, t_end=res.t[-1], solver="cvodes", rtol=1e-9, atol=1e-9, progress=False)
    idx = np.searchsorted(sim.t, res.t)
    names = [c.name for c in model.channels]
    psi_sim = sim.outputs[idx, names.index("psi")]
    np.testing.assert_allclose(psi_sim, res.psi(), atol=2e-3 * DEG)  # the servo lags by T * rate ≈ 0.01 deg
    np.testing.assert_allclose(sim.states[idx, 0], res.states[:, 0], rtol=1e-5)
    np.testing.assert_allclose(sim.states[idx, 1], res.states[:, 1], atol=0.05)


def test_optimal_rudder_force_converges_to_the_perfect_rudder_forcing_force():
    """Constant disturbance (wind on the sails, calm water): the optimal rudder's side force and yaw moment
    settle on the perfect-rudder forcing's. Tolerances: 3 % on the side force; 3 % on the yaw moment, whose
    residual comes from the real rudder's effective lever arm about G, [(x_R + a_H x_H) L - x_G (1 + a_H)] /
    (1 + a_H) = -168 m, and its drag, versus the forcing's chi_rd = -170 m (about 1 %)."""
    spec = load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml")
    c = compare_with_forcing(spec, horizon=300.0)
    run = c.forced_by(side_force=True)
    assert run is c.forced["forced_heading_perfect_rudder"] and not c.forced_by(side_force=False).side_force
    w = (c.ocp.t > 150) & (c.ocp.t < 250)
    Y_opt = (c.ocp_rudder("Y") - run.rudder_Y)[w].mean()
    N_opt = (c.ocp_rudder("N") - run.rudder_N)[w].mean()
    assert Y_opt == pytest.approx(run.mu[w].mean(), rel=0.03)
    assert N_opt == pytest.approx(run.extra_force_N[w].mean(), rel=0.03)
    assert abs(N_opt) > 1e6  # a real disturbance: tens of MN m


def test_failed_solve_names_the_binding_constraint(tmp_path, capsys):
    data = edit_mapping(
        read_yaml((SCENARIOS / "forced_heading_free.yaml").read_text()),
        {"vessel.file": str(SCENARIOS / "vessels" / "kvlcc2.yaml"), "forces.rudder.area": "0.2 m^2"},
        add=True,
    )
    (tmp_path / "ship.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    (tmp_path / "ocp.yaml").write_text(f"""
name: too_small_rudder
ship: {tmp_path}/ship.yaml
ocp: {{horizon: 120 s, interval: 1 s, heading_tolerance: 1 deg, max_iterations: 100}}
""")
    code = main(["ocp", str(tmp_path / "ocp.yaml"), "-o", str(tmp_path / "o.nc")])
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert "the OCP failed" in err and "rudder angle limit ±35° binds" in err
    assert not (tmp_path / "o.nc").exists()


def test_gauss_newton_and_exact_hessian_reach_the_same_optimum():
    spec = replace(load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml"), horizon=60.0)
    gn = HeadingOCP(load_scenario(spec.ship), spec)
    a = gn.solve()
    wait_for_background_builds()  # a cold cache: the optimised interval map was compiled in the background
    assert HeadingOCP(load_scenario(spec.ship), spec).F.class_name() == "External"  # generated C, cached
    spec_exact = replace(spec, hessian="exact")
    b = HeadingOCP(load_scenario(spec.ship), spec_exact).solve()
    assert a.success and b.success
    np.testing.assert_allclose(a.rate, b.rate, atol=1e-7)  # rad/s
    assert a.objective == pytest.approx(b.objective, rel=1e-5)


def test_a_heading_of_360_deg_is_north(solved):
    """Headings are angles: `heading: 360 deg` holds north like 0 deg (it turned the ship 17.5 deg away and
    reported 'max |psi - psi_ref| = 360 deg'), and the errors reported are wrapped."""
    from ocp.heading import heading_error

    problem, res = solved
    spec = replace(problem.spec, heading=2 * np.pi)
    turned = HeadingOCP(load_scenario(spec.ship), spec).solve()
    assert turned.success
    np.testing.assert_allclose(turned.psi(), res.psi(), atol=1e-6 * DEG)
    assert np.max(np.abs(heading_error(turned.psi(), spec.heading))) < 0.05 * DEG
    assert heading_error(np.radians(359.0), 0.0) == pytest.approx(np.radians(-1.0))


def test_a_rudder_named_otherwise_is_found_by_its_kind(tmp_path):
    """The OCP and the rudder-design study address the rudder through the model (`first_force("rudder")` and
    its names), so a ship whose rudder is called `main_rudder` works as the committed one does: the same optimum
    for a 60 s horizon, and the required angle by the forcing for one area."""
    from ocp.design import required_angle_from_forcing

    renaming = {"vessel.file": str(SCENARIOS / "vessels" / "kvlcc2.yaml"), "forces.rudder.name": "main_rudder"}
    data = edit_mapping(read_yaml((SCENARIOS / "forced_heading_free.yaml").read_text()), renaming, add=True)
    (tmp_path / "ship.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    spec = replace(load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml"), horizon=60.0)
    renamed = HeadingOCP(load_scenario(tmp_path / "ship.yaml"), spec).solve()
    committed = HeadingOCP(load_scenario(spec.ship), spec).solve()
    assert renamed.model.first_force("rudder").name == "main_rudder"
    np.testing.assert_allclose(renamed.rate, committed.rate, atol=1e-9)
    np.testing.assert_allclose(renamed.rudder_angle(), committed.rudder_angle(), atol=1e-9)
    perfect = read_yaml((SCENARIOS / "forced_heading_perfect_rudder.yaml").read_text())
    perfect = edit_mapping(perfect, renaming, add=True)
    (tmp_path / "perfect.yaml").write_text(yaml.safe_dump(perfect, sort_keys=False))
    a = required_angle_from_forcing(tmp_path / "perfect.yaml", 60.0, 60.0)
    b = required_angle_from_forcing(SCENARIOS / "forced_heading_perfect_rudder.yaml", 60.0, 60.0)
    np.testing.assert_allclose(a, b, atol=1e-12)


def test_an_ocp_result_converts_to_a_dataset_as_the_others_do():
    """`OCPResult.to_dataset()` gives what `shipsym ocp` writes: states, outputs, the rudder rate, the result
    attributes (title, version, the OCP file), and its summary is a few lines."""
    spec = replace(load_ocp_spec(SCENARIOS / "ocp_heading_wind.yaml"), horizon=20.0)
    res = HeadingOCP(load_scenario(spec.ship), spec).solve()
    ds = res.to_dataset()
    assert ds.attrs["title"] == f"shipsym OCP: {spec.name}" and ds.attrs["scenario"] == spec.text
    assert ds.sizes["time"] == len(res.t) and "rudder_rate" in ds and "psi" in ds
    np.testing.assert_array_equal(ds["x"].values, res.states[:, 0])
    assert len(repr(res).splitlines()) <= 10
