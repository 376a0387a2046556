"""Nonlinear hydrostatics on a mesh: a box at large heel (closed form) and small motions (linear stiffness)."""
import casadi as ca
import numpy as np
import pytest

from shipsym.hydro.hull import HullForm, Mesh, box_mesh, hull_mesh, mesh_hydrostatics
from shipsym.core.kinematics import quaternion_from_euler
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import parse_scenario

L, B, D, FREEBOARD = 100.0, 20.0, 8.0, 8.0


def _model(tmp_path, mesh: Mesh, mass_t: float, cog_z: float, extra: str = "") -> ShipModel:
    mesh.write(tmp_path / "hull.stl")
    text = f"""
name: nl
vessel:
  mass: {mass_t!r} t
  centre_of_gravity: {{x: 0 m, y: 0 m, z: {cog_z!r} m}}
  radii_of_gyration: {{kxx: 7 m, kyy: 25 m, kzz: 25 m}}
forces:
  - model: nonlinear_hydrostatics
    mesh: {{file: hull.stl}}
{extra}
simulation: {{t_end: 1 s, dt: 0.1 s}}
"""
    return ShipModel(parse_scenario(text, tmp_path / "nl.yaml"))


def _force_at_origin(model, xi):
    """Force (body axes) and moment about the body origin of the hydrostatic model at DOFs xi."""
    p = model.parameter_values()
    s = model.initial_state(p)
    s[0:3] = xi[0:3]
    s[3:7] = ca.DM(quaternion_from_euler(*xi[3:6])).full().ravel()
    tau = model.force_sum(0.0, s, p).full().ravel()
    rG = model.scenario.vessel.cog
    return tau[:3], tau[3:] + np.cross(rG, tau[:3])  # back from G to the origin


@pytest.mark.parametrize("phi_deg", [10.0, 20.0, 30.0])
def test_box_buoyancy_at_large_heel_matches_the_wall_sided_formula(tmp_path, phi_deg):
    model = _model(tmp_path, box_mesh(L, B, D, FREEBOARD), 1000.0, 0.0)
    rho, g = 1025.0, 9.81
    phi = np.radians(phi_deg)
    assert B / 2 * np.tan(phi) < min(D, FREEBOARD)  # neither deck edge nor bilge crosses the waterline
    F, M = _force_at_origin(model, np.array([0, 0, 0, phi, 0, 0]))
    V, BM = L * B * D, B**2 / (12 * D)
    r_B = np.array([0.0, BM * np.tan(phi), D / 2 - BM / 2 * np.tan(phi) ** 2])  # body axes, from the origin
    R = np.array([[1, 0, 0], [0, np.cos(phi), -np.sin(phi)], [0, np.sin(phi), np.cos(phi)]])
    F_exact = R.T @ np.array([0, 0, -rho * g * V])
    np.testing.assert_allclose(F, F_exact, rtol=1e-9, atol=1e-6 * rho * g * V)
    np.testing.assert_allclose(M, np.cross(r_B, F_exact), rtol=1e-9, atol=1e-6 * rho * g * V)


def test_small_motions_match_the_linear_stiffness_of_the_mesh(tmp_path):
    form = HullForm.kvlcc2().solved()
    mesh = hull_mesh(form, 24, 6, freeboard=4.0)
    h = mesh_hydrostatics(mesh, form.draught)
    rho, g = 1025.0, 9.81
    zG = 2.2  # KG = 18.6 m: a stable hull (GM about 4 m), so the check is not on a small difference
    model = _model(tmp_path, mesh, float(rho * h.volume / 1000), zG, extra="  - model: gravity")
    sc = model.scenario
    model = ShipModel(sc.replace(vessel=sc.vessel.replace(cog=[h.lcb, *sc.vessel.cog[1:]])))

    def gen_force(xi):  # generalised restoring force about the origin: (Z, K, M)
        F, M = _force_at_origin(model, xi)
        return np.array([F[2], M[0], M[1]])

    eps = np.array([1e-3, 1e-4, 1e-5])
    K = np.zeros((3, 3))
    for j, (dof, e) in enumerate(zip((2, 3, 4), eps)):
        xp, xm = np.zeros(6), np.zeros(6)
        xp[dof], xm[dof] = e, -e
        K[:, j] = -(gen_force(xp) - gen_force(xm)) / (2 * e)
    KB, KG = h.kb, form.draught - zG
    awp, xf = h.waterplane_area, h.lcf
    K33 = rho * g * awp
    K44 = rho * g * h.volume * (KB + h.bm_t - KG)
    K55 = rho * g * h.volume * (KB + h.bm_l - KG) + rho * g * awp * xf**2
    K35 = -rho * g * awp * xf
    assert K[0, 0] == pytest.approx(K33, rel=1e-3)
    assert K[1, 1] == pytest.approx(K44, rel=2e-3)
    assert K[2, 2] == pytest.approx(K55, rel=2e-3)
    assert K[0, 2] == pytest.approx(K35, rel=5e-3)
    assert K[2, 0] == pytest.approx(K35, rel=5e-3)


def test_froude_krylov_heave_force_of_a_box_in_a_long_wave(tmp_path):
    """Long wave (kL << 1): the wave part of the vertical force is the bottom pressure
    rho g a e^{-k d} L B cos(theta)."""
    Lb, Bb, d = 20.0, 10.0, 4.0
    extra = "environment:\n  waves: {type: regular, height: 1 m, period: 30 s, direction: 0 deg}\n"
    mesh = box_mesh(Lb, Bb, d, 3.0, n=4)
    mesh.write(tmp_path / "hull.stl")
    text = f"""
name: fk
vessel:
  mass: 820 t
  radii_of_gyration: {{kxx: 3 m, kyy: 6 m, kzz: 6 m}}
{extra}forces:
  - model: nonlinear_hydrostatics
    mesh: {{file: hull.stl}}
simulation: {{t_end: 1 s, dt: 0.1 s}}
"""
    model = ShipModel(parse_scenario(text, tmp_path / "fk.yaml"))
    p = model.parameter_values()
    s = model.initial_state(p)
    rho, g, a = 1025.0, 9.81, 0.5
    w = 2 * np.pi / 30
    k = w**2 / g
    static = -rho * g * Lb * Bb * d
    for t in (0.0, 7.5, 12.0):
        Fz = model.force_sum(t, s, p).full().ravel()[2]
        expected = static - rho * g * a * np.exp(-k * d) * Lb * Bb * np.cos(-w * t)
        assert Fz == pytest.approx(expected, abs=0.01 * rho * g * a * Lb * Bb)


def test_linear_hydrostatics_takes_its_waterplane_volume_and_gm_from_a_mesh(tmp_path):
    """`linear_hydrostatics: {mesh: …}`: A_wp, V and GM of a box mesh against the closed form."""
    mesh = box_mesh(L, B, D, FREEBOARD)
    mesh.write(tmp_path / "hull.stl")
    text = """
name: lin_from_mesh
vessel:
  mass: 13120 t
  centre_of_gravity: {x: 0 m, y: 0 m, z: -1 m}
  radii_of_gyration: {kxx: 7 m, kyy: 25 m, kzz: 25 m}
forces:
  - model: linear_hydrostatics
    mesh: {file: hull.stl}
simulation: {t_end: 1 s, dt: 0.1 s}
"""
    model = ShipModel(parse_scenario(text, tmp_path / "lin.yaml"))
    hydro = model.forces[0]
    V, BM, KG = L * B * D, B**2 / (12 * D), D + 1.0
    assert hydro.inputs.volume == pytest.approx(V, rel=1e-12)
    awp, gmt, gml, xf = hydro.inputs.waterplane
    assert awp == pytest.approx(L * B, rel=1e-12)
    assert gmt == pytest.approx(D / 2 + BM - KG, rel=1e-9)
    assert gml == pytest.approx(D / 2 + L**2 / (12 * D) - KG, rel=1e-9)
    assert xf == pytest.approx(0.0, abs=1e-9)


def test_always_wet_triangles_integrated_linearly_give_the_clipped_result(tmp_path):
    """`always_wet_below`: triangles deeper than the splash zone skip clipping; the force is unchanged."""
    mesh = box_mesh(L, B, D, FREEBOARD)
    a = _model(tmp_path, mesh, 1000.0, 0.0)
    b = _model(tmp_path, mesh, 1000.0, 0.0, extra="")
    b = ShipModel(b.scenario.with_force(b.forces[0].replace(always_wet_below=3.0)))
    for xi in (np.array([0, 0, 0.5, np.radians(12), np.radians(2), 0.3]), np.zeros(6)):
        Fa, Ma = _force_at_origin(a, xi)
        Fb, Mb = _force_at_origin(b, xi)
        np.testing.assert_allclose(Fb, Fa, rtol=1e-10, atol=1e-6)
        np.testing.assert_allclose(Mb, Ma, rtol=1e-10, atol=1e-5)


def test_always_dry_triangles_are_skipped_and_both_zones_are_watched(tmp_path):
    """`always_dry_above`: triangles above the splash zone are skipped; while every zone assumption holds the
    force is unchanged, and the output envelope_violation measures the margin (< 0) or the breach (> 0)."""
    from shipsym.forces.froude_krylov import NonlinearHydrostatics

    mesh = box_mesh(L, B, D, FREEBOARD)
    a = _model(tmp_path, mesh, 1000.0, 0.0)
    b = _model(tmp_path, mesh, 1000.0, 0.0)
    fk = b.forces[0]
    assert isinstance(fk, NonlinearHydrostatics)
    b = ShipModel(b.scenario.with_force(fk.replace(always_wet_below=3.0, always_dry_above=-3.0)))
    names = [c.name for c in b.channels]
    k = names.index("nonlinear_hydrostatics_envelope_violation")
    p = b.parameter_values()
    for xi, margin in ((np.array([0, 0, 0.5, np.radians(5), np.radians(1), 0.3]), True), (np.zeros(6), True),
                       (np.array([0, 0, -6.0, 0, 0, 0]), False)):  # lifted 6 m: the 'always wet' rows (z >= 5.33 m) dry
        s = b.initial_state(p)
        s[0:3] = xi[0:3]
        s[3:7] = ca.DM(quaternion_from_euler(*xi[3:6])).full().ravel()
        v = float(b.outputs(0.0, s, p).full().ravel()[k])
        if margin:
            assert v < 0
            Fa, Ma = _force_at_origin(a, xi)
            Fb, Mb = _force_at_origin(b, xi)
            np.testing.assert_allclose(Fb, Fa, rtol=1e-10, atol=1e-6)
            np.testing.assert_allclose(Mb, Ma, rtol=1e-10, atol=1e-5)
        else:
            assert v == pytest.approx(6.0 - 16 / 3, abs=1e-9)
    # box_mesh levels every 8/3 m: the zones' nearest vertices are at +-16/3 m; 0.5 m of heave leaves 16/3 - 0.5
    s = b.initial_state(p)
    s[2] = 0.5
    assert float(b.outputs(0.0, s, p).full().ravel()[k]) == pytest.approx(0.5 - 16 / 3, abs=1e-9)


def test_a_run_that_leaves_the_envelope_warns(tmp_path):
    from shipsym.solvers.simulate import simulate

    mesh = box_mesh(L, B, D, FREEBOARD)
    # a 1000 t box (0.49 m draught) released at 0 m: it shoots up and its 'always wet' bottom leaves the water
    model = _model(tmp_path, mesh, 1000.0, 0.0, extra="    always_wet_below: 6 m")
    with pytest.warns(
        RuntimeWarning, match=r"nonlinear_hydrostatics: from t = [0-9.]+ s a vertex is on the wrong side"
    ):
        simulate(model, t_end=3.0, progress=False)
