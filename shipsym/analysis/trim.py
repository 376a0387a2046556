"""Steady states from the same symbolic model: the self-propulsion propeller speed for a given speed."""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..errors import AnalysisError, ScenarioError
from ..core.model import ShipModel
from ..core.names import parameter_name


def self_propulsion_speed(model: ShipModel, speed: float, propeller: str = "propeller",
                          p: np.ndarray | None = None) -> float:
    """The propeller speed [rad/s] at which the surge force vanishes in a straight run at `speed` [m/s].

    Straight, upright run at the calm-water equilibrium: u = speed, every other velocity zero; the
    unknown is the propeller-speed parameter, solved by Newton's method on the symbolic surge force.
    """
    name = parameter_name(propeller, "speed")
    if name not in model.parameters.names:
        raise ScenarioError(f"forces.{name}", "trim needs a propeller with a constant speed parameter")
    p = model.parameter_values() if p is None else np.asarray(p, float)
    k = model.parameters.index(name)
    s = straight_run_state(model, speed, p)
    n = ca.SX.sym("n")
    P = ca.vertcat(ca.DM(p[:k]), n, ca.DM(p[k + 1:]))
    X = model.force_sum(model.simulation.t_start, ca.DM(s), P)[0]
    solver = ca.rootfinder("self_propulsion", "newton", ca.Function("g", [n], [X]), {"abstol": 1e-6 * 1e-3})
    guess = p[k] if p[k] > 0 else 2 * np.pi
    n_sol = float(solver(guess))
    residual = float(ca.Function("g", [n], [X])(n_sol))
    if not np.isfinite(n_sol) or abs(residual) > 1e-3 * max(1.0, abs(float(ca.Function("g", [n], [X])(0.0)))):
        raise AnalysisError(
            f"no self-propulsion point found near {guess * 30 / np.pi:.1f} rpm (residual {residual:.3g} N)"
        )
    return n_sol


def self_propulsion_warnings(model: ShipModel, speed: float, omega: float, propeller: str = "propeller",
                             p: np.ndarray | None = None) -> list[str]:
    """The force models' quantities outside their validity at the self-propulsion point (one line each)."""
    p = model.parameter_values() if p is None else np.array(p, float)
    p[model.parameters.index(parameter_name(propeller, "speed"))] = omega
    return model.validity_warnings(model.simulation.t_start, straight_run_state(model, speed, p), p)


def straight_run_state(model: ShipModel, speed: float, p: np.ndarray) -> np.ndarray:
    """The trim's state: the scenario's initial position and attitude, u = speed, every other velocity zero."""
    s = model.initial_state(p)
    s[model.states.velocity.indices] = [speed, 0, 0, 0, 0, 0]
    return s
