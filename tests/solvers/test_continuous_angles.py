"""Angles in results: the heading (and the heel) continuous in time, the wrapped values by an explicit name."""
from __future__ import annotations

import numpy as np
import pytest

import shipsym
from shipsym.solvers.base import continuous_angles

from ..conftest import SCENARIOS


@pytest.fixture(scope="module")
def turn():
    model = shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))
    return shipsym.simulate(model, t_end=1000.0, progress=False)


def test_a_turning_ships_heading_is_continuous_and_its_wrapped_value_named(turn):
    psi, wrapped = turn["psi"], turn["psi_wrapped"]
    assert psi[-1] > 2 * np.pi  # more than one full turn in 1000 s: 360 deg more, not a jump back
    assert np.max(np.abs(np.diff(psi))) < 0.05  # no 2 pi jumps (0.5 s outputs)
    assert np.all((wrapped > -np.pi) & (wrapped <= np.pi))
    np.testing.assert_allclose(np.angle(np.exp(1j * psi)), wrapped, rtol=0, atol=1e-12)
    assert turn.at("psi", 600.0) == pytest.approx(5.1777, abs=1e-4)
    assert turn.at("psi_wrapped", 600.0) == pytest.approx(5.1777 - 2 * np.pi, abs=1e-4)


def test_the_dataset_and_the_file_carry_both(turn, tmp_path):
    ds = turn.to_dataset()
    np.testing.assert_array_equal(ds["psi"].values, turn["psi"])
    np.testing.assert_array_equal(ds["psi_wrapped"].values, turn["psi_wrapped"])
    assert "continuous" in ds["psi"].attrs["long_name"] and "wrapped" in ds["psi_wrapped"].attrs["long_name"]
    path = tmp_path / "turn.nc"
    ds.to_netcdf(path)
    import xarray as xr

    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back["psi"].values, turn["psi"])


def test_unwrapping_is_exact_and_idempotent(turn):
    model = turn.model
    raw = np.array(turn.outputs, copy=True)
    k = model.channel_index("psi")
    raw[:, k] = raw[:, model.channel_index("psi_wrapped")]
    again = continuous_angles(model, raw)
    np.testing.assert_array_equal(again, turn.outputs)
    np.testing.assert_array_equal(continuous_angles(model, again), again)
    # what is not a continuous angle is untouched: the rudder angle, the drift angle
    others = [j for j, ch in enumerate(model.channels) if not ch.continuous]
    np.testing.assert_array_equal(again[:, others], raw[:, others])


def test_the_models_heading_of_states_is_the_results_psi(turn):
    """`model.heading`: the one public heading of states (the optimal-control layer's nodes and its result),
    numpy rows continuous as the result's psi, CasADi columns the wrapped values."""
    import casadi as ca

    model = turn.model
    np.testing.assert_allclose(model.heading(turn.states), turn["psi"], rtol=0, atol=1e-12)
    columns = ca.DM(turn.states[::200].T)
    np.testing.assert_allclose(np.asarray(model.heading(columns)).ravel(), turn["psi_wrapped"][::200], atol=1e-12)


def test_rk4_steps_are_the_augmented_steps_with_the_counter_inside(towed_box):
    import casadi as ca

    from shipsym.extend import rk4_step, rk4_steps

    p = towed_box.parameter_values()
    d = towed_box.derived(p)
    s = towed_box.initial_state(p)
    step, sa = rk4_step(towed_box), ca.DM(np.append(s, 0.0))
    for _ in range(4):
        sa = step(sa, 1.0, 0.25, p, d)
    np.testing.assert_array_equal(np.asarray(rk4_steps(towed_box, 4)(s, 1.0, 1.0, p, d)).ravel(),
                                  np.asarray(sa[:-1]).ravel())
    assert float(sa[-1]) == 4.0
