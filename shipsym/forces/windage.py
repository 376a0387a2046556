"""Wind load on the hull and superstructure by Blendermann's (1994) method, in the apparent wind.

Blendermann (1994), "Parameter identification of wind loads on ships", J. Wind Eng. Ind. Aerodyn. 51:339-351,
in the form of Fossen (2021), Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Sec. 10.1.2.
With q = 1/2 rho_air |v_app|^2, gamma the angle from the bow to where the apparent wind comes from (positive
from starboard), A_F and A_L the frontal and lateral projected areas above the waterline:

    den(gamma) = 1 - delta/2 (1 - CD_l / CD_t) sin^2(2 gamma),    CD_l = CD_l_AF(gamma) A_F / A_L
    X = -q A_F CD_l_AF(gamma) cos(gamma) / den          (CD_l_AF: the bow value for |gamma| <= 90 deg, else the stern's)
    Y = -q A_L CD_t sin(gamma) / den
    K = kappa s_H Y                                      (s_H: height of A_L's centroid above the waterline)
    N = (s_L - 0.18 (|gamma| - pi/2) L_oa) Y             (s_L: x of A_L's centroid from the midship)

the centre of pressure moving towards the windward end as the wind comes ahead or astern. The forces act at
the body origin, which shipsym's vessel files place at the midship on the waterline. The apparent wind is the
wind model's true wind in body axes less the body origin's velocity. The five parameters come from the ship-type
table (shipsym/data/blendermann_1994.csv) or are given.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import cache
from importlib import resources

import casadi as ca

from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from .wind import apparent_wind_angle
from ..scenario.keys import Key, table

PARAMETERS = ("cd_t", "cd_l_af_bow", "cd_l_af_stern", "delta", "kappa")


@cache
def blendermann_table() -> dict[str, dict[str, float]]:
    """Ship type -> Blendermann's five parameters (shipsym/data/blendermann_1994.csv)."""
    text = resources.files("shipsym.data").joinpath("blendermann_1994.csv").read_text()
    rows = csv.DictReader(line for line in text.splitlines() if not line.startswith("#"))
    return {row["ship_type"]: {k: float(row[k]) for k in PARAMETERS} for row in rows}


@dataclass(frozen=True)
class WindageInputs:
    wind: str  #: name of the wind model
    air_density: float  #: kg/m^3
    frontal_area: float  #: A_F, m^2
    lateral_area: float  #: A_L, m^2
    length_overall: float  #: L_oa, m
    centre_x: float  #: s_L, x of A_L's centroid from the body origin (midship), m
    centre_height: float  #: s_H, height of A_L's centroid above the waterline, m
    ship_type: str  #: the table's row, or "given"
    coefficients: tuple[float, float, float, float, float]  #: CD_t, CD_l_AF bow, stern, delta, kappa


class Windage(ForceModel):
    kind = "windage"
    Inputs = WindageInputs
    inputs: WindageInputs  #: the model's inputs, typed
    KEYS = table(
        "windage", "Wind load on the hull and superstructure in the apparent wind, Blendermann (1994).",
        wind=Key("name of the wind model", "string", required=False, default="wind",
                 why_default="the wind model's own name"),
        air_density=Key("density of air", "density", required=False, default=1.225, positive=True,
                        why_default="ISA sea level"),
        frontal_area=Key("frontal projected area above the waterline A_F", "area", positive=True),
        lateral_area=Key("lateral projected area above the waterline A_L", "area", positive=True),
        length_overall=Key("length overall L_oa", "length", positive=True),
        centre_x=Key("x of the centroid of A_L (body axes, from the midship; forward positive)", "length"),
        centre_height=Key("height of the centroid of A_L above the waterline", "length", positive=True),
        ship_type=Key("row of Blendermann's table (Fossen 2021, Sec. 10.1.2)", "string",
                      condition="one of ship_type or coefficients", choices=tuple(blendermann_table())),
        coefficients=Key("Blendermann's parameters, given", "mapping",
                         condition="one of ship_type or coefficients", keys=table(
                             "coefficients",
                             cd_t=Key("transverse drag coefficient CD_t (on A_L)", positive=True),
                             cd_l_af_bow=Key("longitudinal drag coefficient on A_F, head wind", positive=True),
                             cd_l_af_stern=Key("longitudinal drag coefficient on A_F, stern wind", positive=True),
                             delta=Key("cross-force parameter delta", between=(0.0, 1.0)),
                             kappa=Key("rolling-moment factor kappa", positive=True))),
    )

    @classmethod
    def parse(cls, node, vessel) -> WindageInputs:
        wind = node.read("wind")
        air_density = node.read("air_density")
        q = node.quantity
        areas = (q("frontal_area", "area", positive=True), q("lateral_area", "area", positive=True))
        l_oa = q("length_overall", "length", positive=True)
        centre = (q("centre_x", "length"), q("centre_height", "length", positive=True))
        if node.one_of("ship_type", "coefficients") == "ship_type":
            ship_type = node.string("ship_type", choices=tuple(blendermann_table()))
            row = blendermann_table()[ship_type]
            coefficients = tuple(row[k] for k in PARAMETERS)
        else:
            ship_type = "given"
            c = node.node("coefficients")
            coefficients = tuple(c.read(k) for k in PARAMETERS)
            c.finish()
        node.finish()
        return WindageInputs(wind, air_density, *areas, l_oa, *centre, ship_type, coefficients)

    def dependencies(self) -> dict[str, tuple[str, tuple[str, ...]]]:
        return {"wind": (self.inputs.wind, ("wind",))}

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        i = self.inputs
        rho_air = scope.scalar("air_density", i.air_density)
        A_F = scope.scalar("frontal_area", i.frontal_area)
        A_L = scope.scalar("lateral_area", i.lateral_area)
        L_oa = scope.scalar("length_overall", i.length_overall)
        s_L = scope.scalar("centre_x", i.centre_x)
        s_H = scope.scalar("centre_height", i.centre_height)
        CD_t, CD_bow, CD_stern, delta, kappa = (scope.scalar(k, v) for k, v in zip(PARAMETERS, i.coefficients))
        wind_ned = ca.vertcat(ctx.output_of(i.wind, "north"), ctx.output_of(i.wind, "east"), 0)
        origin = ca.SX.zeros(3)
        a = ca.mtimes(ctx.R.T, wind_ned) - ctx.velocity_at(origin)
        speed2 = a[0] ** 2 + a[1] ** 2
        gamma = apparent_wind_angle(a[0], a[1])
        X, Y, K, N = blendermann_loads(gamma, 0.5 * rho_air * speed2, A_F, A_L, L_oa, s_L, s_H,
                                       CD_t, CD_bow, CD_stern, delta, kappa)
        tau = ctx.at_G(ca.vertcat(X, Y, 0), origin, ca.vertcat(K, 0, N))
        # X and Y are the model's windage_X, windage_Y (a force is the same at G); the moments at G are windage_K,
        # windage_N, and Blendermann's own, about the body origin, are named as such (they were windage_K and
        # windage_N too: two channels of one name)
        outputs = {"awa": (gamma, "rad"), "aws": (ca.sqrt(speed2), "m/s"), "K_midship": (K, "N*m"),
                   "N_midship": (N, "N*m")}
        return ForceResult(tau, outputs)


def blendermann_loads(gamma, q, A_F, A_L, L_oa, s_L, s_H, CD_t, CD_bow, CD_stern, delta, kappa):
    """Blendermann (1994): X, Y (N) and K, N (N m) about the body origin at the waterline, for the apparent
    wind angle gamma (rad, from starboard positive) and dynamic pressure q (Pa)."""
    CD_l_AF = ca.if_else(ca.fabs(gamma) <= ca.pi / 2, CD_bow, CD_stern)
    CD_l = CD_l_AF * A_F / A_L
    den = 1 - 0.5 * delta * (1 - CD_l / CD_t) * ca.sin(2 * gamma) ** 2
    X = -q * A_F * CD_l_AF * ca.cos(gamma) / den
    Y = -q * A_L * CD_t * ca.sin(gamma) / den
    return X, Y, kappa * s_H * Y, (s_L - 0.18 * (ca.fabs(gamma) - ca.pi / 2) * L_oa) * Y
