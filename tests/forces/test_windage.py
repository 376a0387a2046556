"""Blendermann's (1994) wind load against hand computations: head, beam, stern and oblique winds, the ship's own
speed as apparent wind, the symmetry of the loads and the parse errors."""
import math

import numpy as np
import pytest

from shipsym.errors import ScenarioError
from shipsym.forces.windage import blendermann_table

from .conftest import evaluate_force, make_force

# a loaded tanker's windage, as a KVLCC2-sized ship might have: A_F 1000 m^2, A_L 3000 m^2, L_oa 330 m, the lateral
# area's centroid 20 m aft of the midship and 15 m above the waterline; air 1.225 kg/m^3
SHIP = {"frontal_area": "1000 m^2", "lateral_area": "3000 m^2", "length_overall": "330 m", "centre_x": "-20 m",
        "centre_height": "15 m", "ship_type": "tanker_loaded"}
TANKER = blendermann_table()["tanker_loaded"]  # CD_t 0.70, CD_l_AF 0.90 (bow) and 0.55 (stern), delta 0.4, kappa 3.1


def loads(direction_deg: float, speed: float = 20.0, u: float = 0.0, **change) -> tuple[np.ndarray, dict]:
    """tau at G (G at the body origin) and the outputs, heading North, for a wind blowing towards `direction`."""
    wind = make_force("wind", {"speed": f"{speed} m/s", "direction": f"{direction_deg} deg"})
    model = make_force("windage", SHIP | change)
    return evaluate_force(model, before=(wind,), velocity=(u, 0, 0, 0, 0, 0))


def test_the_table_is_blendermanns_as_tabled_by_fossen():
    assert len(blendermann_table()) == 17
    assert TANKER == {"cd_t": 0.70, "cd_l_af_bow": 0.90, "cd_l_af_stern": 0.55, "delta": 0.40, "kappa": 3.1}
    assert blendermann_table()["container_loaded"] == {"cd_t": 0.90, "cd_l_af_bow": 0.55, "cd_l_af_stern": 0.55,
                                                      "delta": 0.40, "kappa": 1.4}


def test_a_head_wind_is_a_drag_on_the_frontal_area():
    tau, out = loads(180.0)  # blowing towards the South: from ahead
    q = 0.5 * 1.225 * 20.0**2  # 245 Pa
    assert out["awa"] == pytest.approx(0.0, abs=1e-12)
    assert tau[0] == pytest.approx(-q * 1000 * 0.90, rel=1e-12)  # -220.5 kN
    assert np.allclose(tau[1:], 0.0, atol=1e-6)


def test_a_stern_wind_pushes_with_the_stern_coefficient():
    tau, out = loads(0.0)  # towards the North: from astern
    assert abs(out["awa"]) == pytest.approx(math.pi)
    assert tau[0] == pytest.approx(245.0 * 1000 * 0.55, rel=1e-12)
    assert np.allclose(tau[1:], 0.0, atol=1e-6)


def test_a_beam_wind_from_starboard_pushes_to_port_and_heels_to_port():
    """gamma = 90 deg: den = 1; Y = -q A_L CD_t, N = s_L Y (the centroid's own arm), K = kappa s_H Y."""
    tau, out = loads(270.0)  # towards the West: from the East, the starboard side of a ship heading North
    Y = -245.0 * 3000 * 0.70  # -514.5 kN
    assert out["awa"] == pytest.approx(math.pi / 2)
    assert tau[0] == pytest.approx(0.0, abs=1e-6)
    assert tau[1] == pytest.approx(Y, rel=1e-12)
    assert tau[3] == pytest.approx(3.1 * 15 * Y, rel=1e-12)  # heels to port (negative roll moment)
    assert tau[5] == pytest.approx(-20 * Y, rel=1e-12)  # the stern is pushed to port: the bow turns to starboard


def test_an_oblique_wind_by_hand():
    """From 30 deg on the port bow: CD_l = 0.9 * 1000 / 3000 = 0.3, den = 1 - 0.2 (1 - 0.3/0.7) sin^2(60 deg)
    = 0.9142857; X = -245 * 1000 * 0.9 cos 30 / den = -208.86 kN, Y = +245 * 3000 * 0.7 * 0.5 / den = +281.37 kN,
    N = (-20 + 0.18 (pi/3) 330) Y = 42.2035 m * Y: the centre of pressure moved forward of the midship."""
    tau, out = loads(150.0)  # blowing towards 150 deg: from 330 deg, 30 deg on the port bow of a ship heading North
    den = 1 - 0.2 * (1 - 0.3 / 0.7) * 0.75
    assert den == pytest.approx(0.9142857, rel=1e-7)
    assert out["awa"] == pytest.approx(-math.pi / 6)
    assert tau[0] == pytest.approx(-245 * 1000 * 0.9 * math.cos(math.pi / 6) / den, rel=1e-12)
    assert tau[0] == pytest.approx(-208_860, rel=1e-5)
    assert tau[1] == pytest.approx(281_367, rel=1e-5)
    assert tau[5] == pytest.approx((-20 + 0.18 * math.pi / 3 * 330) * tau[1], rel=1e-12)
    assert tau[5] == pytest.approx(42.2035 * 281_367, rel=1e-5)


def test_loads_are_symmetric_in_the_wind_angle():
    for angle in (20.0, 65.0, 110.0, 160.0):  # towards angle and towards -angle: mirror images
        a, _ = loads(180.0 + angle)
        b, _ = loads(180.0 - angle)
        assert a[0] == pytest.approx(b[0], rel=1e-12)
        assert a[[1, 3, 5]] == pytest.approx(-b[[1, 3, 5]], rel=1e-12)


def test_the_ships_own_speed_is_an_apparent_head_wind():
    tau, out = loads(0.0, speed=0.0, u=10.0)  # still air, 10 m/s ahead
    assert out["aws"] == pytest.approx(10.0)
    assert out["awa"] == pytest.approx(0.0, abs=1e-12)
    assert tau[0] == pytest.approx(-0.5 * 1.225 * 100 * 1000 * 0.90, rel=1e-12)


def test_given_coefficients_replace_the_table():
    given = {"cd_t": 0.9, "cd_l_af_bow": 0.55, "cd_l_af_stern": 0.55, "delta": 0.4, "kappa": 1.4}
    SHIP_GIVEN = {k: v for k, v in SHIP.items() if k != "ship_type"} | {"coefficients": given}
    wind = make_force("wind", {"speed": "20 m/s", "direction": "270 deg"})
    tau, _ = evaluate_force(make_force("windage", SHIP_GIVEN), before=(wind,))
    assert tau[1] == pytest.approx(-245.0 * 3000 * 0.9, rel=1e-12)


@pytest.mark.parametrize("change, message", [
    ({"ship_type": "tanker"}, "expected one of"),
    ({"coefficients": {"cd_t": 0.9}}, "ship_type"),
    ({"lateral_area": "3000 m"}, "wrong unit"),
])
def test_bad_windage_is_refused_with_its_key(change, message):
    with pytest.raises(ScenarioError, match=message):
        make_force("windage", SHIP | change)


@pytest.mark.parametrize("kind, node", [
    ("windage", SHIP),
    ("sails", {"sails": [{"area": "100 m^2", "x": "0 m", "y": "0 m", "z": "-20 m"}], "effective_height": "30 m"}),
])
def test_still_air_has_finite_derivatives(kind, node):
    """At rest without wind the loads are zero (to 1e-9 N) and their derivatives finite, not NaN (atan2(0, 0)):
    a linearisation or an equilibrium of a ship at rest stays finite, with windage and with sails."""
    import casadi as ca

    from shipsym.core.force_model import ForceContext, Scope
    from shipsym.core.kinematics import euler_angles, euler_trig, normalised, rotation_body_to_ned
    from shipsym.core.parameters import Parameters

    wind = make_force("wind", {"speed": "0 m/s", "direction": "0 deg"})
    model = make_force(kind, node)
    V = ca.SX.sym("V", 6)
    X = ca.DM([0, 0, 0, 1, 0, 0, 0])
    q = normalised(X[3:7])
    ctx = ForceContext(t=ca.DM(0), X=X, V=V, q=q, R=rotation_body_to_ned(q), euler=euler_angles(q),
                       trig=euler_trig(q), r_G=ca.DM.zeros(3), mass=ca.DM(1e6), rho=ca.DM(1025), g=ca.DM(9.81))
    p = Parameters()
    ctx.results["wind"] = wind.build(ctx, Scope(p, "wind"), ca.DM(wind.initial_states()))
    tau = model.build(ctx, Scope(p, kind), ca.DM(model.initial_states())).tau
    J = ca.Function("J", [V, p.vector], [tau, ca.jacobian(tau, V)])
    value, jac = (np.array(v) for v in J(np.zeros(6), np.array(p.values, dtype=float)))
    assert np.all(np.abs(value) < 1e-9) and np.all(np.isfinite(jac))
