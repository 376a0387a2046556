"""Uniform true wind, and N soft sails with lift and drag from a C_l, C_d(AWA) table.

`wind`: speed and the direction it blows towards (NED, 0 = towards North, 90 deg = towards East). It
exerts no force itself; its outputs (the true wind in NED) feed the sails, which compute the apparent
wind at their own centre of effort: v_app = R^T v_wind - (velocity of the point).

`sails`: each sail of area A at a body point P (centre of effort) gets drag D = q A C_d(|AWA|) along the
apparent wind and lift L = q A C_l(|AWA|) perpendicular to it in the horizontal body plane, on the side
that drives the ship forward (C_l is taken odd in AWA), q = 1/2 rho_air |v_app|^2. AWA is the angle
from the bow to the direction the apparent wind comes from (positive from starboard). The table is
interpolated by a cubic B-spline (smooth, symbolic). Forces and moments are moved to G.

The table's C_d is the 2-D (profile) drag; the finite sail adds the induced drag of the ORC VPP
(ORC VPP Documentation, aerodynamic model after Hazen 1980): C_D = C_d + C_E C_l^2 with
C_E = K_PP + A / (pi h_eff^2), h_eff the sail's effective height (span, including the reflection at the deck)
and K_PP a quadratic parasitic-drag factor (default 0: pure elliptic induced drag). `induced_drag: false`
leaves it out (the table alone, as the paper's authors' sail model most likely did). `flat` (ORC's
flattening, 0–1, default 1) scales the lift, and with it the induced drag by flat^2.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..names import key_path
from ..scenario.keys import Key, table

#: m/s: moves the apparent wind's origin off atan2's singular point, so that still air relative to the ship
#: has a finite derivative (the loads' q is zero there); the angle moves by 1e-14 rad at 1 m/s of apparent wind
STILL_AIR = 1e-14


def apparent_wind_angle(a_x, a_y):
    """The angle from the bow to where the apparent wind (air velocity a relative to the ship) comes from,
    positive from starboard; 0 in still air, with finite derivatives there (a ship at rest without wind
    linearises without NaN)."""
    return ca.atan2(-a_y, -a_x + STILL_AIR)


def orc_soft_sail_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """AWA [rad], C_l, C_d of the ORC soft-sail table shipped with shipsym."""
    text = resources.files("shipsym.data").joinpath("orc_soft_sail.csv").read_text()
    rows = list(csv.reader(line for line in text.splitlines() if not line.startswith("#")))[1:]
    data = np.array(rows, dtype=float)
    return np.radians(data[:, 0]), data[:, 1], data[:, 2]


@dataclass(frozen=True)
class WindInputs:
    speed: float  #: true wind speed, m/s
    direction: float  #: the direction it blows towards, rad from North


class Wind(ForceModel):
    kind = "wind"
    Inputs = WindInputs
    inputs: WindInputs  #: the model's inputs, typed
    KEYS = table(
        "wind", "A uniform true wind (speed and the direction it blows towards) that other models (sails, "
        "windage) read.",
        speed=Key("true wind speed", "speed", nonnegative=True),
        direction=Key("direction the wind blows towards (NED, clockwise from north: 90 deg blows towards the "
                      "East, i.e. comes from the West)", "angle"),
    )

    @classmethod
    def parse(cls, node, vessel) -> WindInputs:
        inputs = WindInputs(node.read("speed"), node.read("direction"))
        node.finish()
        return inputs

    def controls(self) -> dict[str, tuple[str, str]]:
        return {
            "speed": ("m/s", "true wind speed"),
            "direction": ("rad", "direction the true wind blows towards, from north"),
        }

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        V = scope.scalar("speed", self.inputs.speed)
        beta = scope.scalar("direction", self.inputs.direction)
        outputs = {"north": (V * ca.cos(beta), "m/s"), "east": (V * ca.sin(beta), "m/s")}
        return ForceResult(ca.SX.zeros(6), outputs)


@dataclass(frozen=True)
class Sail:
    area: float  #: m^2
    position: tuple[float, float, float]  #: centre of effort, m, body axes from the body origin
    effective_height: float | None = None  #: h_eff, m (None: the sails' common one)


@dataclass(frozen=True)
class SailsInputs:
    wind: str  #: name of the wind model
    air_density: float  #: kg/m^3
    sails: tuple[Sail, ...]
    table: tuple[np.ndarray, np.ndarray, np.ndarray]  #: AWA [rad], C_l, C_d
    induced_drag: bool = True  #: the ORC induced drag C_E C_l^2
    effective_height: float | None = None  #: h_eff of every sail that does not give its own, m
    parasitic_drag_factor: float = 0.0  #: K_PP of C_E
    flat: float = 1.0  #: the ORC flattening factor of the lift (1: full power), C_l -> flat C_l


class Sails(ForceModel):
    kind = "sails"
    Inputs = SailsInputs
    inputs: SailsInputs  #: the model's inputs, typed
    KEYS = table(
        "sails", "Soft sails trimmed for the apparent wind, with the ORC VPP soft-sail lift and drag "
        "coefficients and induced drag.",
        wind=Key("name of the wind model", "string", required=False, default="wind",
                 why_default="the wind model's own name"),
        air_density=Key("density of air", "density", required=False, default=1.225, positive=True,
                        why_default="ISA sea level"),
        sails=Key("the sails, each {area, x, y, z, effective_height}", "list", keys=table(
            "sails[k]",
            area=Key("sail area", "area", positive=True),
            x=Key("x of the centre of effort (body axes from O_b)", "length"),
            y=Key("y of the centre of effort", "length"),
            z=Key("z of the centre of effort (negative: above the waterline)", "length"),
            effective_height=Key("effective height of this sail", "length", required=False, positive=True,
                                 default_varies=True, why_default="the sails' common effective_height"))),
        induced_drag=Key("add the ORC induced drag C_L^2 (K_PP + A / (pi h_eff^2))", "boolean", required=False,
                         default=True, why_default="the ORC VPP's drag model"),
        effective_height=Key("effective height h_eff of all sails (induced drag)", "length", required=False,
                             positive=True, condition="required with induced_drag unless each sail gives it"),
        parasitic_drag_factor=Key("ORC parasitic drag factor K_PP", required=False, default=0.0,
                                  nonnegative=True, why_default="no parasitic drag beyond the table's"),
        flat=Key("ORC flattening factor (1: full power)", required=False, default=1.0, between=(0.0, 1.0),
                 why_default="sails at full power"),
        coefficients=Key("the lift and drag table", "string", required=False, default="orc_soft_sail",
                         choices=("orc_soft_sail",), why_default="the only table shipped (ORC VPP 2013)"),
    )

    @classmethod
    def parse(cls, node, vessel) -> SailsInputs:
        wind = node.read("wind")
        air_density = node.read("air_density")
        items = node.list("sails")
        if not items:
            raise ScenarioError(node.sub("sails"), "expected at least one sail")
        induced = node.read("induced_drag")
        h_eff = node.quantity("effective_height", "length", None, positive=True)
        k_pp = node.read("parasitic_drag_factor")
        flat = node.read("flat")
        sails = []
        for k, item in enumerate(items):
            s = node.item_node("sails", k, item)
            sail = Sail(
                s.read("area"),
                tuple(s.quantity(c, "length") for c in ("x", "y", "z")),
                s.quantity("effective_height", "length", None, positive=True),
            )
            if induced and sail.effective_height is None and h_eff is None:
                raise ScenarioError(
                    node.sub("effective_height"),
                    "the ORC induced drag needs the sails' effective height "
                    "h_eff (here or per sail); give it, or induced_drag: false for the table's drag alone",
                )
            sails.append(sail)
            s.finish()
        node.read("coefficients")
        node.finish()
        return SailsInputs(wind, air_density, tuple(sails), orc_soft_sail_table(), induced, h_eff, k_pp, flat)

    def dependencies(self) -> dict[str, tuple[str, tuple[str, ...]]]:
        return {"wind": (self.inputs.wind, ("wind",))}

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        awa_grid, cl, cd = self.inputs.table
        Cl = ca.interpolant(f"{scope.prefix}_cl", "bspline", [awa_grid], cl)
        Cd = ca.interpolant(f"{scope.prefix}_cd", "bspline", [awa_grid], cd)
        rho_air = scope.scalar("air_density", self.inputs.air_density)
        wind_ned = ca.vertcat(ctx.output_of(self.inputs.wind, "north"), ctx.output_of(self.inputs.wind, "east"), 0)
        wind_body = ca.mtimes(ctx.R.T, wind_ned)
        tau = ca.SX.zeros(6)
        outputs = {}
        K_PP = (
            scope.scalar("parasitic_drag_factor", self.inputs.parasitic_drag_factor)
            if self.inputs.induced_drag
            else 0.0
        )
        flat = scope.scalar("flat", self.inputs.flat)
        for k, sail in enumerate(self.inputs.sails, start=1):
            area_v, point_v = sail.area, list(sail.position)
            item = scope.item("sails", k - 1)
            A = scope.scalar(f"sail{k}.area", area_v, "m^2", source=key_path(item, "area") if item else None)
            P = scope.vector(f"sail{k}.position", point_v, "m",
                             sources=[key_path(item, c) for c in "xyz"] if item else None)
            a = wind_body - ctx.velocity_at(P)
            a_x, a_y = a[0], a[1]
            speed2 = a_x**2 + a_y**2 + 1e-12
            awa = apparent_wind_angle(a_x, a_y)
            side = ca.if_else(awa >= 0, 1, -1)
            q = 0.5 * rho_air * speed2
            inv = 1 / ca.sqrt(speed2)
            drag_dir = ca.vertcat(a_x * inv, a_y * inv)
            lift_dir = side * ca.vertcat(-a_y * inv, a_x * inv)
            abs_awa = ca.fabs(awa)
            C_l, C_d = flat * Cl(abs_awa), Cd(abs_awa)
            if self.inputs.induced_drag:
                given = sail.effective_height is not None and item
                h = scope.scalar(
                    f"sail{k}.effective_height", sail.effective_height or self.inputs.effective_height, "m",
                    source=key_path(item, "effective_height") if given else scope.source("effective_height")
                )
                C_E = K_PP + A / (ca.pi * h**2)
                C_d = C_d + C_E * C_l**2
                outputs[f"sail{k}_induced_drag_coefficient"] = (C_E * C_l**2, "1")
            F2 = q * A * (C_d * drag_dir + C_l * lift_dir)
            tau += ctx.at_G(ca.vertcat(F2, 0), P)
            outputs[f"sail{k}_awa"] = (awa, "rad")
            outputs[f"sail{k}_aws"] = (ca.sqrt(speed2), "m/s")
            outputs[f"sail{k}_X"] = (F2[0], "N")
            outputs[f"sail{k}_Y"] = (F2[1], "N")
        return ForceResult(tau, outputs)
