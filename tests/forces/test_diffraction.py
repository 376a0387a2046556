"""Diffraction (Eq. 36) from the database: the force of a regular wave at grid points and with encounter."""
import numpy as np
import pytest

from shipsym.hydro.hydrodb import read_database
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import parse_scenario

from ..conftest import SCENARIOS

DB = read_database(SCENARIOS / "hydrodb" / "kvlcc2.nc")


def _outputs(direction_deg: float, psi_deg: float, speed: float, t: float, x: float = 0.0):
    text = f"""
name: dif
vessel: {{file: vessels/kvlcc2.yaml}}
environment:
  waves: {{type: regular, height: 2 m, period: {2 * np.pi / 0.6!r} s, direction: {direction_deg!r} deg}}
forces:
  - model: diffraction
    database: hydrodb/kvlcc2.nc
    forward_speed: {speed!r} m/s
initial: {{psi: {psi_deg!r} deg, x: {x!r} m}}
simulation: {{t_end: 1 s, dt: 0.1 s}}
"""
    model = ShipModel(parse_scenario(text, SCENARIOS / "x.yaml"))
    p = model.parameter_values()
    s = model.initial_state(p)
    y = model.outputs(t, s, p).full().ravel()
    return {c.name: v for c, v in zip(model.channels, y)}


@pytest.mark.parametrize("rel_deg", [30.0, -30.0, 150.0])
def test_regular_wave_diffraction_force_is_the_database_coefficient(rel_deg):
    w = 0.6
    iw = int(np.argmin(np.abs(DB.omega - w)))
    ib = int(np.argmin(np.abs(DB.heading - np.radians(abs(rel_deg)))))
    assert DB.omega[iw] == pytest.approx(w) and DB.heading[ib] == pytest.approx(np.radians(abs(rel_deg)))
    psi = 20.0
    t = 3.7
    out = _outputs(psi + rel_deg, psi, 0.0, t)
    F = DB.diffraction[iw, ib] * (np.array([1, -1, 1, -1, 1, -1]) if rel_deg < 0 else 1.0)
    expected = np.real(F * 1.0 * np.exp(-1j * w * t))
    for k, c in enumerate("XYZKMN"):
        assert out[f"diffraction_at_origin_{c}"] == pytest.approx(expected[k], abs=1e-9 * np.abs(F).max())


def test_encounter_frequency_selects_the_coefficient_and_position_sets_the_phase():
    w, U = 0.6, 5.0
    k = w**2 / 9.81
    out = _outputs(180.0, 0.0, U, 0.0, x=100.0)  # head seas, ship heading North at 5 m/s
    we = w + k * U
    coef = np.array(
        [
            np.interp(we, DB.omega, DB.diffraction[:, int(np.argmin(np.abs(DB.heading - np.pi))), i].real)
            + 1j * np.interp(we, DB.omega, DB.diffraction[:, int(np.argmin(np.abs(DB.heading - np.pi))), i].imag)
            for i in range(6)
        ]
    )
    expected = np.real(coef * np.exp(1j * k * 100.0 * np.cos(np.pi)))
    assert out["diffraction_at_origin_Z"] == pytest.approx(expected[2], rel=1e-9)
    assert out["diffraction_at_origin_X"] == pytest.approx(expected[0], rel=1e-9)
