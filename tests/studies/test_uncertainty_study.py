"""The noisy captive programme: the noise is what is stated, seeded, and the identified coefficients' standard
errors and the propagated intervals shrink as the programme is repeated."""
from __future__ import annotations

import numpy as np
import pytest

import shipsym
from shipsym.studies.uncertainty import NOISE, STEADY, noisy_programme, uncertainty_study

from ..conftest import SCENARIOS


@pytest.fixture(scope="module")
def clean():
    return shipsym.run_captive(shipsym.load_captive_spec(SCENARIOS / "kvlcc2_captive.yaml"), workers=2)


def test_noise_is_the_stated_level_and_seeded(clean):
    noisy = noisy_programme(clean, 4, seed=1)
    assert noisy.sizes["test"] == 4 * clean.sizes["test"]
    steady = np.isin(clean["type"].values, STEADY)
    added = noisy["Y"].values.reshape(4, -1) - clean["Y"].values
    rms = np.sqrt(np.mean(clean["Y"].values[steady] ** 2))
    assert np.std(added[:, steady]) == pytest.approx(NOISE * rms, rel=0.1)
    assert np.all(added[:, ~steady] == 0)  # the PMM harmonics are left as they are
    assert np.array_equal(noisy_programme(clean, 4, seed=1)["N"].values, noisy["N"].values)
    L, d, rho = clean.attrs["lpp"], clean.attrs["draught"], clean.attrs["water_density"]
    q = 0.5 * rho * L * d * noisy["speed"].values ** 2
    assert np.allclose(noisy["Y'"].values, noisy["Y"].values / q)  # the non-dimensional copy follows


def test_intervals_shrink_as_the_programme_adds_tests():
    steps = uncertainty_study(repeats=(1, 4), samples=200)
    (one, four) = steps
    assert (one.tests, four.tests) == (100, 400)
    ratio = one.propagation.first_order_std / four.propagation.first_order_std
    assert np.all((ratio > 1.5) & (ratio < 2.6)), ratio  # about sqrt(4) = 2
    se = one.identification.hull["N_r"].std_error / four.identification.hull["N_r"].std_error
    assert 1.5 < se < 2.6
    for s in steps:  # small spread: first order and Monte Carlo agree within the Monte Carlo's error
        rel = s.propagation.monte_carlo_std() / s.propagation.first_order_std - 1
        assert np.all(np.abs(rel) < 3 / np.sqrt(2 * 199)), rel
        assert s.propagation.nominal[1] == pytest.approx(3.11, abs=0.05)  # the turn's tactical diameter, Lpp
