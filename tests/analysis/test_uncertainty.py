"""Coefficient uncertainty propagated to turning indices: first order (J Sigma J^T with the exact
sensitivities) against Monte Carlo, seeded, with the comparison flagging nonlinearity."""
from __future__ import annotations

import re

import numpy as np
import pytest

import shipsym
from shipsym.analysis.uncertainty import covariance, propagate
from shipsym.errors import ScenarioError

from ..conftest import SCENARIOS

NAMES = ["mmg_hull.Y_v", "mmg_hull.N_v", "mmg_hull.N_r"]
CORRELATION = np.array([[1.0, 0.5, 0.3], [0.5, 1.0, -0.4], [0.3, -0.4, 1.0]])
OF = ("advance", "tactical_diameter", "time_to_90")


@pytest.fixture(scope="module")
def turn():
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    sc = sc.replace(simulation=sc.simulation.replace(solver="rk4", dt=0.5, output_every=1, t_end=400.0))
    model = shipsym.ShipModel(sc)
    return sc, model.parameter_values()[[model.parameters.index(n) for n in NAMES]]


def test_small_spread_first_order_equals_monte_carlo(turn):
    sc, mean = turn
    cov = covariance(0.01 * np.abs(mean), CORRELATION)
    p = propagate(sc, OF, NAMES, mean, cov, samples=400, seed=7)
    assert p.failed == 0 and p.samples.shape == (400, 3)
    # at 1 % the indices are linear in the coefficients: the two sigmas agree within the Monte Carlo's error
    rel = p.monte_carlo_std() / p.first_order_std - 1
    assert np.all(np.abs(rel) < 3 / np.sqrt(2 * 399)), rel
    fo, mc = p.first_order_interval(), p.monte_carlo_interval()
    assert np.all(fo[:, 0] < p.nominal) and np.all(mc[:, 1] > p.nominal)
    assert np.allclose(fo[:, 1] - fo[:, 0], 2 * 1.959964 * p.first_order_std)
    assert p.differences() == []
    # J Sigma J^T by hand, from the exact sensitivities
    J = p.sensitivities.derivatives
    assert np.allclose(p.first_order_std ** 2, np.diag(J @ cov @ J.T))
    again = propagate(sc, OF, NAMES, mean, cov, samples=400, seed=7)
    assert np.array_equal(again.samples, p.samples)  # seeded
    # the same samples by the batch integrator (DOPRI5, events on the dense output): the same turns, to a small
    # fraction of their spread (the runs' RK4 steps and output grid are 0.5 s)
    batch = propagate(sc, OF, NAMES, mean, cov, samples=400, seed=7, integrator="batch")
    assert np.all(np.abs(batch.samples - p.samples).max(axis=0) < 0.1 * p.first_order_std)
    with pytest.raises(ScenarioError, match="turning indices only, not u@300"):
        propagate(sc, ("advance", "u@300"), NAMES, mean, cov, samples=100, integrator="batch")


def test_large_spread_is_flagged_as_nonlinear(turn):
    sc, mean = turn
    sc = sc.replace(simulation=sc.simulation.replace(t_end=700.0))  # the widest turns reach 180 deg later
    cov = covariance(0.15 * np.abs(mean), CORRELATION)
    p = propagate(sc, OF, NAMES, mean, cov, samples=400, seed=7)
    flagged = p.differences()
    assert flagged and any("tactical_diameter" in line for line in flagged), flagged
    # skewed to wider turns: less yaw damping widens the turn more than as much more damping tightens it, so
    # the Monte Carlo interval sits above the symmetric first-order one and the mean above the nominal value
    fo, mc = p.first_order_interval()[1], p.monte_carlo_interval()[1]
    assert mc[0] > fo[0] and mc[1] > fo[1]
    assert np.nanmean(p.samples[:, 1]) > p.nominal[1]


def test_bad_covariances_are_refused(turn):
    sc, mean = turn
    with pytest.raises(ScenarioError, match="positive semi-definite"):
        propagate(sc, OF, NAMES, mean, -np.eye(3) * 1e-6)
    with pytest.raises(ScenarioError, match="3x3 covariance"):
        propagate(sc, OF, NAMES, mean, np.eye(2))
    with pytest.raises(ScenarioError, match="at least 100"):
        propagate(sc, OF, NAMES, mean, np.eye(3) * 1e-8, samples=10)


@pytest.mark.parametrize("change, message", [
    ({"cov": [["a", 0, 0], [0, 1, 0], [0, 0, 1]]}, "covariance: expected numbers (SI)"),
    ({"cov": np.diag([np.inf, 1e-8, 1e-8])}, "covariance: expected finite means and a finite covariance"),
    ({"samples": 10**12}, "samples: expected a whole number of Monte Carlo samples up to 1,000,000"),
    ({"samples": 200.5}, "samples: expected a whole number"),
    ({"seed": -3}, "seed: expected a whole number >= 0; got -3"),
])
def test_what_was_a_traceback_or_a_memory_error_is_one_line(turn, change, message):
    """A string in the covariance was a ValueError, 1e12 samples a MemoryError (7 TB), a negative seed numpy's."""
    sc, mean = turn
    args = {"cov": np.eye(3) * 1e-8, "samples": 100, "seed": 0} | change
    with pytest.raises(ScenarioError, match=re.escape(message)):
        propagate(sc, OF, NAMES, mean, args["cov"], samples=args["samples"], seed=args["seed"])
