"""Sails in a beam wind, propeller thrust and rudder normal force against their formulas."""
import numpy as np
import pytest

from shipsym.forces.propeller import wageningen_kt_kq
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import parse_scenario

from ..conftest import SCENARIOS

BASE = """
name: parts
vessel: {{file: vessels/kvlcc2.yaml}}
forces:
  - {{model: propeller, speed: 99 rpm{prop}}}
  - {{model: rudder, command: {{type: constant, angle: 10 deg}}, initial_angle: 10 deg}}
  - {{model: wind, speed: 10 m/s, direction: 90 deg}}
  - {{model: sails{sails}}}
initial: {{u: {u} m/s}}
simulation: {{t_end: 1 s, dt: 0.1 s}}
"""


def _outputs(u=0.0, prop="", sails=""):
    model = ShipModel(parse_scenario(BASE.format(u=u, prop=prop, sails=sails), SCENARIOS / "parts.yaml"))
    p = model.parameter_values()
    s = model.initial_state(p)
    y = model.outputs(0.0, s, p).full().ravel()
    return {c.name: v for c, v in zip(model.channels, y)}


@pytest.mark.parametrize("induced", [True, False])
def test_sails_in_a_beam_wind_from_port_give_lift_forward_and_drag_to_starboard(induced):
    """At AWA 90 deg (a table knot): lift q A C_l forward, drag q A (C_d + C_E C_l^2) to leeward, with the ORC
    induced drag C_E = K_PP + A / (pi h_eff^2) = 0 + 1000 / (pi 50^2) = 0.1273 (h_eff 50 m, the vessel file's)."""
    out = _outputs(u=0.0, sails="" if induced else ", induced_drag: false")  # at rest, heading North, wind from port
    q = 0.5 * 1.225 * 10.0**2 * 1000.0
    C_E = 1000.0 / (np.pi * 50.0**2) if induced else 0.0
    C_D = 0.383 + C_E * 1.125**2  # C_d(90 deg) = 0.383, C_l(90 deg) = 1.125: 0.544 with the induced drag
    for k in (1, 2, 3):
        assert out[f"sails_sail{k}_awa"] == pytest.approx(-np.pi / 2)
        assert out[f"sails_sail{k}_X"] == pytest.approx(q * 1.125, rel=1e-9)
        assert out[f"sails_sail{k}_Y"] == pytest.approx(q * C_D, rel=1e-9)
    assert out["sails_X"] == pytest.approx(3 * q * 1.125, rel=1e-9)
    # the side force acts 40 m above the waterline, 42.2 m above G: it heels the ship to starboard
    assert out["sails_K"] == pytest.approx((40.0 + 2.2) * 3 * q * C_D, rel=1e-9)


def test_propeller_thrust_and_rudder_normal_force_follow_mmg():
    u = 7.5
    out = _outputs(u=u)
    rho, D, n = 1025.0, 9.86, 99 / 60
    uP = (1 - 0.40) * u  # straight run: no wake change
    J = uP / (n * D)
    KT = 0.2931 - 0.2753 * J - 0.1385 * J**2
    assert out["propeller_thrust"] == pytest.approx(rho * n**2 * D**4 * KT, rel=1e-9)
    assert out["propeller_X"] == pytest.approx((1 - 0.22) * rho * n**2 * D**4 * KT, rel=1e-9)
    eta = D / 15.80
    kt_j2 = (n * D) ** 2 * KT / (uP**2 + (1e-3 * np.sqrt(9.81 * 320)) ** 2)  # K_T / J^2, regularised as the model
    uR = 1.09 * uP * np.sqrt(eta * (1 + 0.5 * (np.sqrt(1 + 8 * kt_j2 / np.pi) - 1)) ** 2 + (1 - eta))
    FN = 0.5 * rho * 112.5 * uR**2 * 2.747 * np.sin(np.radians(10))
    assert out["rudder_normal_force"] == pytest.approx(FN, rel=1e-9)
    assert out["rudder_Y_R"] == pytest.approx(-(1 + 0.312) * FN * np.cos(np.radians(10)), rel=1e-9)
    assert out["rudder_N_R_midship"] == pytest.approx(
        -(-0.5 + 0.312 * -0.464) * 320 * FN * np.cos(np.radians(10)), rel=1e-9
    )


def test_wageningen_series_thrust_is_close_to_the_mmg_quadratic_at_self_propulsion():
    """Same geometry (Z 4, P/D 0.721, AE/A0 0.431): the two K_T curves agree within 15 % near the self-propulsion J."""
    J = np.linspace(0.25, 0.45, 5)  # self-propulsion: J = 0.6 u / (n D) = 0.28
    kt_b, kq_b = wageningen_kt_kq(J, 0.721, 0.431, 4)
    kt_mmg = 0.2931 - 0.2753 * J - 0.1385 * J**2
    np.testing.assert_allclose(kt_b, kt_mmg, rtol=0.15)
    assert np.all(np.diff(kt_b) < 0) and np.all(kq_b > 0)
    out = _outputs(u=7.5, prop=", kt_model: wageningen")
    assert out["propeller_torque"] > 0 and out["propeller_thrust"] > 0
