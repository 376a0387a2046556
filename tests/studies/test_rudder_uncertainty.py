"""Rudder area under coefficient uncertainty: the area the 95 % bound asks for is at least the nominal one, and
grows with the spread; the criteria's crossing is found between the areas studied."""
from __future__ import annotations

import numpy as np
import pytest

from shipsym.studies.rudder_uncertainty import CRITERIA, _crossing_area, rudder_design_study


def test_crossing_area_interpolates_and_says_when_none_passes():
    areas = np.array([30.0, 40.0, 50.0])
    assert _crossing_area(areas, np.array([-0.4, -0.1, 0.1])) == pytest.approx(45.0)
    assert _crossing_area(areas, np.array([0.1, 0.2, 0.3])) == 30.0
    assert np.isnan(_crossing_area(areas, np.array([-0.3, -0.2, -0.1])))


def test_uncertainty_asks_for_a_larger_rudder():
    captive, early = rudder_design_study(samples=100, areas=(35.0, 45.0, 55.0))
    for case in (captive, early):
        nominal = case.smallest_area("nominal")
        assert 35.0 < nominal < 45.0  # advance 4.5 L is crossed near 39 m² (the KVLCC2 has 112.5 m²)
        assert case.smallest_area("first_order") >= nominal
        for c in case.cases:
            assert tuple(c.propagation.of) == tuple(CRITERIA)
    # captive tests pin the coefficients down: within a few m² of the nominal area; a 10 % spread does not
    assert captive.smallest_area("first_order") - captive.smallest_area("nominal") < 3.0
    assert early.smallest_area("first_order") - early.smallest_area("nominal") > 5.0
    assert early.smallest_area("monte_carlo") > early.smallest_area("nominal") + 5.0
