"""Froude similarity of the vessel file at model scale (scale: 110)."""
import numpy as np
import pytest

from shipsym.core.model import ShipModel
from shipsym.io.results import simulation_dataset
from shipsym.loading.scenario_file import parse_scenario
from shipsym.solvers.simulate import simulate

from ..conftest import SCENARIOS

LAM = 110.0


def _turn(scale: float, rho: float) -> str:
    s = float(np.sqrt(scale))
    return f"""
name: turn_scale_{scale:g}
vessel: {{file: vessels/kvlcc2.yaml, scale: {scale:g}}}
environment: {{water_density: {rho:g} kg/m^3}}
forces:
  - {{model: gravity}}
  - {{model: linear_hydrostatics}}
  - {{model: linear_damping}}
  - {{model: mmg_hull, resistance: mmg}}
  - {{model: propeller, speed: {105.02 * s!r} rpm}}
  - model: rudder
    command: {{type: step, angle: 35 deg, time: {10.05 / s!r} s}}  # between steps: no round-off tie
initial: {{u: {7.973888888888889 / s!r} m/s}}
simulation: {{t_end: {200 / s!r} s, dt: {0.1 / s!r} s, output_step: {1 / s!r} s}}
"""


def test_scaled_vessel_quantities_follow_froude_similarity():
    full = parse_scenario(_turn(1, 1025), SCENARIOS / "x.yaml")
    model = parse_scenario(_turn(LAM, 1000), SCENARIOS / "x.yaml")
    r = 1000 / 1025
    assert model.vessel.mass == pytest.approx(full.vessel.mass * r / LAM**3, rel=1e-12)
    np.testing.assert_allclose(model.vessel.inertia, full.vessel.inertia * r / LAM**5, rtol=1e-12)
    factors = r * np.array([LAM**-3] * 3 + [LAM**-5] * 3)  # masses and inertias
    np.testing.assert_allclose(np.diag(model.vessel.added_mass), np.diag(full.vessel.added_mass) * factors, rtol=1e-12)
    assert model.vessel.particulars["lpp"] == pytest.approx(320 / LAM)
    rud_f, rud_m = full.forces[-1], model.forces[-1]
    assert rud_m.inputs.rate == pytest.approx(rud_f.inputs.rate * np.sqrt(LAM))
    assert rud_m.inputs.geom["area"] == pytest.approx(rud_f.inputs.geom["area"] / LAM**2)
    assert model.forces[-2].inputs.D == pytest.approx(9.86 / LAM)
    assert rud_m.inputs.max_angle == rud_f.inputs.max_angle


def test_model_scale_turn_is_the_full_scale_turn_scaled():
    """Same density: positions scale by lambda at times scaled by sqrt(lambda), angles are equal."""
    full = simulation_dataset(simulate(ShipModel(parse_scenario(_turn(1, 1025), SCENARIOS / "x.yaml")), progress=False))
    small = simulation_dataset(
        simulate(ShipModel(parse_scenario(_turn(LAM, 1025), SCENARIOS / "x.yaml")), progress=False)
    )
    np.testing.assert_allclose(small.time.values * np.sqrt(LAM), full.time.values, rtol=1e-12)
    np.testing.assert_allclose(small.psi.values, full.psi.values, atol=1e-9)
    np.testing.assert_allclose(small.x.values * LAM, full.x.values, atol=1e-8 * 1000)
    np.testing.assert_allclose(small.y.values * LAM, full.y.values, atol=1e-8 * 1000)
