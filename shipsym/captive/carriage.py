"""The carriage: the prescribed motion of the model's midship point and heading in a captive test.

One motion serves every test type, its numbers parameters of the model (`captive.*`), so that one compiled
time loop runs a whole programme. The midship point moves along a base path at speed U with course angle
chi = r t (a straight line for r = 0, a circle of radius U/r otherwise: the rotating arm), plus the planar
motion mechanism's oscillations x0 sin(w t) along and y0 sin(w t) across the carriage track (r = 0 only); the
heading is psi = chi + beta (the drift angle, MMG convention beta = atan(-v_m/u)), plus, for pure yaw, the
angle of the oscillating track atan(y0 w cos(w t) / U), which keeps beta = 0 at midship.

The forcing holds x, y, psi (and roll unless it is free) with the carriage forces along body x, y and the yaw
moment (roll moment) at G; heave and pitch are free unless the programme forces them too (the 3-DOF ship).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from ..names import DOF_NAMES, parameter_name
from ..core.parameters import Parameters
from ..forces.rudder import ConstantCommand
from ..scenario.motions import Constant, Motion
from ..scenario.spec import ForcingSpec, InitialSpec, Scenario
from ..loading.transforms import FORCE_SHORTHANDS

#: the carriage's parameters (SI): name -> unit
CARRIAGE_PARAMETERS = {
    "speed": "m/s", "drift_angle": "rad", "yaw_rate": "rad/s", "surge_amplitude": "m", "sway_amplitude": "m",
    "frequency": "rad/s", "yaw_follows_track": "1",
}
#: below this |r| (rad/s) the base path is a straight line (its closed form divides by r)
STRAIGHT = 1e-12
#: the carriage's default force for each DOF it holds: along or about that DOF's body axis, at G
RIG_SHORTHANDS = {0: "force_x", 1: "force_y", 2: "force_z", 3: "moment_k", 4: "moment_m", 5: "moment_n"}


#: the owner of the carriage's parameters ('captive.speed', …)
CARRIAGE = "captive"


def carriage_symbols(params: Parameters) -> dict[str, ca.SX]:
    """The carriage's parameter symbols, added to the model once (the three motions share them)."""
    out = {}
    for name, unit in CARRIAGE_PARAMETERS.items():
        full = parameter_name(CARRIAGE, name)
        # a carriage at rest would divide by zero in the pure-yaw track angle: 1 m/s until a test sets it
        default = 1.0 if name == "speed" else 0.0
        out[name] = params.symbol(full) if full in params.names else params.add(
            full, default, unit, source="the captive programme's tests (set by each test)")
    return out


def carriage_path(t: ca.SX, c: dict[str, ca.SX]) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(x, y, psi) of midship in the carriage's frame (NED with the track along north at t = 0)."""
    U, r, w = c["speed"], c["yaw_rate"], c["frequency"]
    turning = ca.fabs(r) > STRAIGHT
    safe_r = ca.if_else(turning, r, 1.0)
    x = ca.if_else(turning, U * ca.sin(r * t) / safe_r, U * t) + c["surge_amplitude"] * ca.sin(w * t)
    y = ca.if_else(turning, U * (1 - ca.cos(r * t)) / safe_r, 0.0) + c["sway_amplitude"] * ca.sin(w * t)
    track = ca.atan(c["sway_amplitude"] * w * ca.cos(w * t) / U)
    psi = r * t + c["drift_angle"] + c["yaw_follows_track"] * track
    return x, y, psi


@dataclass(frozen=True)
class CarriageMotion(Motion):
    """One component (x, y or psi) of the carriage path."""

    kind: ClassVar[str] = "carriage"
    component: int  #: 0 x, 1 y, 2 psi

    def expression(self, t, params, owner, unit):
        return carriage_path(t, carriage_symbols(params))[self.component]


def captive_scenario(ship: Scenario, free: tuple[str, ...], rig: tuple[tuple[list[float], str], ...] | None = None
                     ) -> Scenario:
    """The ship on the carriage: x, y, psi by the carriage path, the DOFs of heave, roll, pitch not in `free`
    held at zero, the rudder at a constant (parameter) angle, the propeller at its constant (parameter) speed.
    `rig`: the carriage's force directions for x, y, psi (T_tau_mu columns and labels; default the body-axis
    forces and the yaw moment at G)."""
    rudder = ship.find_force("rudder")
    forces = ship.forces
    if rudder is not None:
        forces = tuple(rudder.with_command(ConstantCommand(0.0)) if f is rudder else f for f in forces)
    motions: dict[int, Motion] = {0: CarriageMotion(0), 1: CarriageMotion(1), 5: CarriageMotion(2)}
    for dof in (2, 3, 4):
        if DOF_NAMES[dof] not in free:
            motions[dof] = Constant(0.0)
    dofs = sorted(motions)
    columns = {d: (FORCE_SHORTHANDS[RIG_SHORTHANDS[d]], RIG_SHORTHANDS[d]) for d in dofs}
    if rig is not None:
        columns.update({0: rig[0], 1: rig[1], 5: rig[2]})
    T = np.column_stack([columns[d][0] for d in dofs]).astype(float)
    forcing = ForcingSpec(motions, T, [columns[d][1] for d in dofs])
    initial = InitialSpec({}, None, {})
    return ship.replace(forces=forces, forcing=forcing, initial=initial, name=f"{ship.name}_captive")
