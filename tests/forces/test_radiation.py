"""Radiation: state-space memory force against direct convolution; heave decay shows the database damping."""
import numpy as np
import pytest

from shipsym.hydro.hydrodb import read_database
from shipsym.core.model import ShipModel
from shipsym.hydro.state_space import convolution_force, retardation_function
from shipsym.loading.scenario_file import parse_scenario
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS

DB = SCENARIOS / "hydrodb" / "kvlcc2.nc"


def _model(extra: str, initial: str = "") -> ShipModel:
    text = f"""
name: radiation_test
vessel: {{file: vessels/kvlcc2.yaml}}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: radiation
    database: hydrodb/kvlcc2.nc
    dofs: [heave, pitch]
{extra}
initial: {{{initial}}}
simulation: {{t_end: 200 s, dt: 0.05 s, output_step: 0.25 s}}
"""
    return ShipModel(parse_scenario(text, SCENARIOS / "x.yaml"))


def test_state_space_fit_quality_meets_the_target():
    model = _model("")
    fits = next(f for f in model.forces if f.kind == "radiation").fit_quality
    assert set(fits) >= {(2, 2), (4, 4), (2, 4), (4, 2)}
    for (i, j), (r2_a, r2_b) in fits.items():
        assert r2_a >= 0.99 and r2_b >= 0.99, (i, j, r2_a, r2_b)


def test_state_space_memory_force_equals_the_convolution_on_a_prescribed_heave():
    forcing = """forcing:
  dofs:
    z: {motion: harmonic, amplitude: 0.5 m, period: 11 s}
    theta: {motion: constant, value: 0 deg}
  extra_force: [force_z, moment_m]"""
    model = _model(forcing)
    res = simulate(model, progress=False)
    names = [c.name for c in model.channels]
    F_ss = res.outputs[:, names.index("radiation_memory_Z")]
    db = read_database(DB)
    dt = res.t[1] - res.t[0]
    K = retardation_function(db, np.arange(0, 120, dt))
    V = np.zeros((len(res.t), 6))
    V[:, 2] = res.states[:, 9]  # heave velocity (pitch forced to 0: the origin moves like G)
    F_conv = convolution_force(K, dt, V)[:, 2]
    # the radiation force, -A_inf z_ddot + memory, with the prescribed z = 0.5 sin(omega t)
    omega = 2 * np.pi / 11
    inertia = -db.added_mass_inf[2, 2] * (-0.5 * omega**2 * np.sin(omega * res.t))
    late = res.t > 120  # once the convolution's 120 s memory is filled
    total_ss, total_conv = inertia + F_ss, inertia + F_conv
    amp = np.max(np.abs(total_conv[late]))
    assert np.max(np.abs(total_ss[late] - total_conv[late])) <= 0.02 * amp
    # the memory parts alone agree within 5 % (the cosine transform misses B beyond the 1.6 rad/s band)
    assert np.max(np.abs(F_ss[late] - F_conv[late])) <= 0.05 * np.max(np.abs(F_conv[late]))
    assert np.max(np.abs(F_conv[late])) > 1e7  # a real force: ~ B33 omega a


def test_heave_decay_of_the_hull_shows_the_database_damping():
    from scipy.signal import find_peaks

    # pitch held (forcing) so that the heave decays alone, as the single-DOF estimate assumes
    model = _model("""forcing:
  dofs:
    theta: {motion: constant, value: 0 deg}
  extra_force: [moment_m]""", initial="z: 0.5 m")
    res = simulate(model, progress=False)
    z = res.states[:, 2]
    peaks, _ = find_peaks(z)
    t_pk, z_pk = res.t[peaks][:4], z[peaks][:4]
    period = np.mean(np.diff(t_pk))
    zeta_sim = np.log(z_pk[0] / z_pk[1]) / (2 * np.pi)
    db = read_database(DB)
    m = model.scenario.vessel.mass
    K33 = 1025 * 9.81 * 16160
    # natural frequency with the frequency-dependent added mass, and the damping ratio it implies
    w = np.linspace(0.3, 0.8, 2001)
    A = np.interp(w, db.omega, db.added_mass[:, 2, 2])
    wn = w[np.argmin(np.abs(w**2 * (m + A) - K33))]
    B = np.interp(wn, db.omega, db.damping[:, 2, 2])
    zeta_db = B / (2 * (m + np.interp(wn, db.omega, db.added_mass[:, 2, 2])) * wn)
    assert period == pytest.approx(2 * np.pi / wn, rel=0.03)
    assert zeta_sim == pytest.approx(zeta_db, rel=0.15)


def test_forward_speed_memory_kernel_is_the_integral_of_the_zero_speed_kernel():
    """K_A(t) = 2/pi int (A - A_inf) cos(omega t) d omega equals int_0^t K_B: the state space realises it as H(s)/s."""
    from shipsym.hydro.state_space import fit_state_space
    from scipy.linalg import expm

    db = read_database(DB)
    ss = fit_state_space(db.omega, db.added_mass[:, 2, 2], db.damping[:, 2, 2], db.added_mass_inf[2, 2], 4)
    C_A = np.append(ss.C.ravel()[1:], 0.0)
    t = np.linspace(0.5, 40, 80)
    K_A_ss = np.array([C_A @ expm(ss.A * tt) @ ss.B.ravel() for tt in t])
    w0 = np.concatenate([[0.0], db.omega])
    A0 = np.concatenate([[db.added_mass[0, 2, 2]], db.added_mass[:, 2, 2]]) - db.added_mass_inf[2, 2]
    w = np.linspace(0, w0[-1], 4000)
    K_A_num = 2 / np.pi * np.trapezoid(np.interp(w, w0, A0)[None, :] * np.cos(np.outer(t, w)), w, axis=1)
    scale = np.max(np.abs(K_A_num))
    # the band ends at 1.6 rad/s: the truncated transform ripples; compare where K_A is significant
    assert np.max(np.abs(K_A_ss - K_A_num)) <= 0.1 * scale


def test_forward_speed_terms_vanish_at_zero_mean_velocity_and_act_with_it():
    zero = _model("")
    moving = _model("    mean_velocity: {u: 7 m/s, v: 0 m/s}")
    assert len(moving.state_names) > len(zero.state_names)
    p0, p1 = zero.parameter_values(), moving.parameter_values()
    s0, s1 = zero.initial_state(p0), moving.initial_state(p1)
    s0[11] = s1[11] = 0.01  # pitch rate q
    names0, names1 = [c.name for c in zero.channels], [c.name for c in moving.channels]
    f0 = zero.outputs(0.0, s0, p0).full().ravel()[names0.index("radiation_Z")]
    f1 = moving.outputs(0.0, s1, p1).full().ravel()[names1.index("radiation_Z")]
    assert f0 == pytest.approx(0.0, abs=1e-6)  # memory states at rest: no force at zero speed
    # (A_inf L_S V)_3 = -A_inf,33 u_bar q: the pitch rate at forward speed gives a heave force
    db = read_database(DB)
    assert f1 == pytest.approx(db.added_mass_inf[2, 2] * (-7.0 * 0.01), rel=1e-6)
