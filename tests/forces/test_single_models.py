"""Force models alone, in the small context of conftest: exact answers without a whole ship."""
import numpy as np
import pytest

from .conftest import evaluate_force, make_force, small_vessel


def test_gravity_alone_is_the_weight_in_body_axes_at_any_heel():
    vessel = small_vessel()
    tau, _ = evaluate_force(make_force("gravity", {}), euler=(np.radians(30), 0, 0), vessel=vessel)
    W = vessel.mass * vessel.g
    np.testing.assert_allclose(tau, [0, W * np.sin(np.radians(30)), W * np.cos(np.radians(30)), 0, 0, 0], atol=1e-6)


def test_constant_force_at_a_point_is_moved_to_G():
    f = make_force("constant_force", {"force": {"Y": "1000 N"}, "point": {"x": "-10 m", "z": "2 m"}})
    tau, _ = evaluate_force(f)
    # r x F with r = (-10, 0, 2) m, F = (0, 1000, 0) N: K = -2000 N m, N = -10000 N m
    np.testing.assert_allclose(tau, [0, 1000, 0, -2000, 0, -10000], atol=1e-9)


def test_linear_damping_alone_opposes_the_velocity():
    f = make_force("linear_damping", {"diagonal": {"surge": "2e4 N*s/m", "roll": "1.5e6 N*m*s"}})
    tau, _ = evaluate_force(f, velocity=(2.0, 0, 0, 0.1, 0, 0))
    np.testing.assert_allclose(tau, [-4e4, 0, 0, -1.5e5, 0, 0])


def test_wind_and_sails_alone_give_the_table_force_head_to_wind():
    """Apparent wind from dead ahead (AWA 0): the sail force is pure drag q A C_d(0) aft, at the sail's height."""
    from shipsym.forces.wind import orc_soft_sail_table

    wind = make_force("wind", {"speed": "10 m/s", "direction": "180 deg"})  # blowing towards South: from ahead
    sails = make_force("sails", {"sails": [{"area": "100 m^2", "x": "0 m", "y": "0 m", "z": "-20 m"}],
                                 "effective_height": "30 m"})  # no lift at AWA 0: no induced drag either
    tau, out = evaluate_force(sails, before=(wind,))
    awa, cl, cd = orc_soft_sail_table()
    drag = 0.5 * 1.225 * 10.0**2 * 100.0 * np.interp(0.0, awa, cd)
    assert out["sail1_awa"] == pytest.approx(0.0, abs=1e-9)
    assert tau[0] == pytest.approx(-drag, rel=1e-3)  # the spline and the table agree at a knot
    assert tau[4] == pytest.approx(20.0 * drag, rel=1e-3)  # drag aft 20 m above G pitches the bow up (M > 0)


def test_a_force_model_is_immutable_and_replace_returns_a_new_one():
    f = make_force("wind", {"speed": "10 m/s", "direction": "0 deg"})
    with pytest.raises(AttributeError):
        f.speed = 5.0
    with pytest.raises(AttributeError):
        f.inputs.speed = 5.0
    g = f.replace(speed=5.0)
    assert (f.inputs.speed, g.inputs.speed, g.name) == (10.0, 5.0, "wind")
