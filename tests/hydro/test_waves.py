"""Airy waves against closed forms; spectrum discretisation recovers Hs."""
import casadi as ca
import numpy as np
import pytest

from shipsym.hydro.waves import Waves, jonswap, pierson_moskowitz, wave_number


def test_regular_wave_elevation_is_the_closed_form():
    w = Waves.regular(height=2.0, period=8.0, direction=np.radians(120))
    k = (2 * np.pi / 8) ** 2 / 9.81
    x, y, t = np.array([0.0, 35.0, -120.0]), np.array([0.0, 10.0, 80.0]), np.array([0.0, 3.3, 17.0])
    gam = np.radians(120)
    exact = 1.0 * np.cos(k * (x * np.cos(gam) + y * np.sin(gam)) - 2 * np.pi / 8 * t)
    np.testing.assert_allclose(w.elevation(x, y, t), exact, atol=1e-14)
    # the same expression evaluated symbolically
    X = ca.SX.sym("x")
    f = ca.Function("eta", [X], [w.elevation(X, 10.0, 3.3)])
    assert float(f(35.0)) == pytest.approx(exact[1], abs=1e-14)


@pytest.mark.parametrize("depth", [np.inf, 30.0])
def test_dispersion_pressure_and_kinematic_conditions(depth):
    T, H = 8.0, 2.0
    w = Waves.regular(H, T, 0.3, depth=depth)
    omega, k = 2 * np.pi / T, w.k[0]
    assert omega**2 == pytest.approx(9.81 * k * np.tanh(k * depth if np.isfinite(depth) else 1e9), rel=1e-12)
    x, y, t = 12.0, -4.0, np.linspace(0, 8, 17)
    # at the mean free surface the dynamic pressure is rho g eta, and w_up = d eta / dt
    np.testing.assert_allclose(
        w.dynamic_pressure(x, y, 0.0, t, rho=1025.0), 1025 * 9.81 * w.elevation(x, y, t), rtol=1e-12
    )
    h = 1e-6
    deta = (w.elevation(x, y, t + h) - w.elevation(x, y, t - h)) / (2 * h)
    np.testing.assert_allclose(-w.velocity(x, y, 0.0, t)[2], deta, atol=1e-7)
    # continuity: du_h/ds + dw_down/dz = 0 (s along the propagation direction)
    z, s = 5.0, 1e-4
    g = 0.3
    uh = lambda xx, yy, zz: np.cos(g) * w.velocity(xx, yy, zz, 1.0)[0] + np.sin(g) * w.velocity(xx, yy, zz, 1.0)[1]  # noqa: E731
    dudx = (uh(x + s * np.cos(g), y + s * np.sin(g), z) - uh(x - s * np.cos(g), y - s * np.sin(g), z)) / (2 * s)
    dwdz = (w.velocity(x, y, z + s, 1.0)[2] - w.velocity(x, y, z - s, 1.0)[2]) / (2 * s)
    assert dudx + dwdz == pytest.approx(0.0, abs=1e-8)


@pytest.mark.parametrize("spectrum", ["jonswap", "pierson_moskowitz"])
def test_spectrum_discretisation_recovers_hs(spectrum):
    waves = Waves.irregular(spectrum, hs=3.0, tp=10.0, direction=0.0, n_frequencies=100, seed=3)
    assert waves.hs_of_components == pytest.approx(3.0, rel=0.02)
    spread = Waves.irregular(spectrum, hs=3.0, tp=10.0, direction=0.5, n_frequencies=60, spreading_s=8,
                             n_directions=9, seed=3)
    assert spread.hs_of_components == pytest.approx(3.0, rel=0.02)
    assert len(spread.amplitude) == 60 * 9


def test_spectra_integrate_to_hs_and_are_reproducible():
    w = np.linspace(0.01, 6, 200001)
    for S in (pierson_moskowitz(w, 2.5, 9.0), jonswap(w, 2.5, 9.0, 3.3)):
        m0 = np.trapezoid(S, w)
        assert 4 * np.sqrt(m0) == pytest.approx(2.5, rel=0.01)
    a = Waves.irregular("jonswap", 2.0, 8.0, 0.0, seed=42)
    b = Waves.irregular("jonswap", 2.0, 8.0, 0.0, seed=42)
    np.testing.assert_array_equal(a.phase, b.phase)
    assert not np.array_equal(a.phase, Waves.irregular("jonswap", 2.0, 8.0, 0.0, seed=43).phase)


def test_encounter_frequency_head_and_following_seas():
    w = Waves.regular(2.0, 8.0, direction=np.pi)  # travelling towards South
    omega, k = 2 * np.pi / 8, wave_number(2 * np.pi / 8)
    assert w.encounter_frequency(5.0, 0.0)[0] == pytest.approx(omega + k * 5.0)  # ship heading North: head seas
    assert w.encounter_frequency(-5.0, 0.0)[0] == pytest.approx(omega - k * 5.0)
