"""The turning-circle indices defined once (`analysis.indices.turning_values`), checked on an exact circle:
values and derivatives against the closed form, on an uneven output grid."""
from __future__ import annotations

import numpy as np
import pytest

from shipsym.analysis.indices import (TURNING_INDICES, Dual, across, along, crossing, execute_index,
                                      turning_values)

R, U, T0, LPP = 1000.0, 5.0, 10.0, 320.0  # m, m/s, s (execute), m


def _circle(t: np.ndarray):
    """Straight north at U until T0, then a starboard circle of radius R at yaw rate r = U / R; with the
    derivatives of x, y, psi with respect to (R, r) (the rate held: R and r independent)."""
    r = U / R
    tau = np.clip(t - T0, 0, None)
    x = U * np.minimum(t, T0) + R * np.sin(r * tau)
    y = R * (1 - np.cos(r * tau))
    psi = r * tau
    on = (t >= T0).astype(float)
    dx = np.stack([np.sin(r * tau), R * tau * np.cos(r * tau)], axis=-1) * on[:, None]
    dy = np.stack([1 - np.cos(r * tau), R * tau * np.sin(r * tau)], axis=-1) * on[:, None]
    dpsi = np.stack([np.zeros_like(t), tau], axis=-1)
    zero = np.zeros((len(t), 2))
    command = np.where(t >= T0, np.radians(35), 0.0)
    return Dual(x, dx), Dual(y, dy), Dual(psi, dpsi), Dual(np.full_like(t, U), zero), Dual(np.zeros_like(t), zero), \
        command


def test_an_exact_circle_gives_its_closed_form_on_an_uneven_grid():
    """Advance and transfer R, tactical diameter 2 R, times (pi/2) / r and pi / r; derivatives d/dR 1, 1, 2 (in
    Lpp per m), d t90 / dr = -(pi/2) / r^2 and d advance / dr = 0 (the event moves along the circle: the
    interpolated index's derivative differs from it by the slope error of the interpolant, O(dt), here < 1e-3 of
    R per unit relative change of r). The times are exact only with the real spacing of the grid (the earlier
    derivative path took the first step's for all)."""
    rng = np.random.default_rng(7)
    t = np.concatenate([[0.0, T0], np.sort(rng.uniform(0, 800, 4000))])
    t = np.unique(t)
    x, y, psi, u, v, command = _circle(t)
    found = turning_values(t, x, y, psi, u, v, command, LPP)
    assert tuple(found) == TURNING_INDICES
    r = U / R
    closed = {"advance": R / LPP, "transfer": R / LPP, "tactical_diameter": 2 * R / LPP,
              "time_to_90": np.pi / 2 / r, "time_to_180": np.pi / r, "speed_ratio": 1.0}
    for name, value in closed.items():
        assert float(found[name].value) == pytest.approx(value, rel=2e-5), name
    assert found["advance"].grad[0] == pytest.approx(1 / LPP, rel=1e-6)
    assert abs(found["advance"].grad[1] * r * LPP / R) < 1e-3
    np.testing.assert_allclose(found["tactical_diameter"].grad[0], 2 / LPP, rtol=1e-4)
    np.testing.assert_allclose(found["time_to_90"].grad, [0.0, -np.pi / 2 / r**2], rtol=1e-4, atol=1e-6)


def test_the_frame_is_along_and_across_the_heading_at_execute_for_numbers_and_duals():
    assert along(3.0, 4.0, 0.0, 1.0) == 4.0 and across(3.0, 4.0, 0.0, 1.0, 1.0) == -3.0  # heading east
    assert across(3.0, 4.0, 1.0, 0.0, -1.0) == -4.0  # heading north, a port turn: starboard is negative
    d = Dual(np.array([3.0]), np.array([[1.0]]))
    one, zero = Dual(np.array([1.0]), np.zeros((1, 1))), Dual(np.array([0.0]), np.zeros((1, 1)))
    assert along(d, d, one, zero).grad.tolist() == [[1.0]] and across(d, d, one, zero, -1.0).grad.tolist() == [[-1.0]]


def test_execute_and_a_flat_crossing():
    assert execute_index(np.array([0.0, 0.0, 1e-12, 0.1])) == 3
    i, w = crossing(np.arange(4.0), Dual.constant([0.0, 1.0, 1.0, 2.0]), 1.0)
    assert (i, float(w.value)) == (0, 1.0)
    i, w = crossing(np.arange(3.0), Dual.constant([1.0, 1.0, 2.0]), 1.0)  # at the level over a whole interval
    assert (i, float(w.value)) == (0, 0.0)
