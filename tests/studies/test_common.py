"""The studies' helpers: results looked up by time (never interpolated), angles as the report prints them."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from shipsym.studies.common import degrees_text, heading_deg, mean_over, paper_rudder_area, scenario, value_at


def _run() -> xr.Dataset:
    t = np.arange(0.0, 10.01, 0.5)
    return xr.Dataset({"psi": ("time", np.angle(np.exp(1j * np.radians(30.0) * t))), "u": ("time", 2.0 + 0.0 * t)},
                      coords={"time": t}, attrs={"scenario_name": "synthetic"})


def test_value_at_reads_outputs_and_refuses_a_time_between_them():
    ds = _run()
    assert value_at(ds, "u", 3.0) == 2.0
    with pytest.raises(KeyError, match="t = 3.2 s is not an output time of synthetic"):
        value_at(ds, "u", 3.2)


def test_heading_is_unwrapped_in_degrees_and_means_are_over_the_window():
    ds = _run()
    psi = heading_deg(ds)
    assert psi.attrs["units"] == "deg" and float(psi[-1]) == pytest.approx(300.0)  # past 180 deg: unwrapped
    assert np.all(np.diff(psi.values) > 0)
    assert mean_over(ds, "u", 2.0, 4.0) == 2.0


def test_degrees_text_uses_a_typographic_minus():
    assert degrees_text(-5.0) == "−5°" and degrees_text(12.345, 1) == "12.3°"


def test_the_paper_rudder_area_is_its_ratio_of_lpp_squared():
    sc = scenario("forced_heading_free")
    assert paper_rudder_area(sc) == pytest.approx(0.00133 * 320.0**2)
