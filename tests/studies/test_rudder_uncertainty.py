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
    captive, early = rudder_design_study(samples=100, areas=(50.0, 60.0, 80.0))
    for case in (captive, early):
        nominal = case.smallest_area("nominal")
        # the 10/10 zig-zag's second overshoot (40 deg) binds near 58 m² (the turn's advance near 39 m²)
        assert 50.0 < nominal < 60.0
        assert case.smallest_area("first_order") >= nominal
        for c in case.cases:
            assert tuple(c.propagation.of) == tuple(CRITERIA)
            assert c.zigzag_ok.shape == (100, 2)
            assert c.monte_carlo_compliance() <= c.monte_carlo_compliance(zigzags=False)
    # a wider spread of the coefficients asks for more area to meet the criteria with 95 % confidence
    wide = early.smallest_area("monte_carlo")  # NaN: not even the largest area studied is 95 % sure
    assert captive.smallest_area("monte_carlo") > captive.smallest_area("nominal")
    assert np.isnan(wide) or wide > captive.smallest_area("monte_carlo")
    assert early.cases[-1].monte_carlo_compliance() < captive.cases[-1].monte_carlo_compliance()
