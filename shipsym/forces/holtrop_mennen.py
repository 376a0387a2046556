"""Calm-water resistance by Holtrop & Mennen (1982), "An approximate power prediction method",
International Shipbuilding Progress 29 (335), 166–170 — all components:

    R_T = R_F (1 + k1) + R_APP + R_W + R_B + R_TR + R_A

friction (ITTC 1957 line) with the form factor 1 + k1, appendages, wave (Fn < 0.4 branch), bulb, transom
and model-ship correlation allowance. The force on the ship is X = -R_T(V) along the body x axis, with
V = sqrt(u^2 + U_eps^2) (U_eps = 1e-3 sqrt(g L)) so it is smooth and finite at rest.
Geometry-only coefficients are numbers; everything that depends on speed is symbolic.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope, Validity
from ..scenario.keys import Key, table


@dataclass(frozen=True)
class HoltropMennenHull:
    L: float  #: waterline length L_wl [m]
    B: float
    T: float  #: mean draught
    T_F: float  #: draught at the forward perpendicular
    volume: float  #: displacement volume
    lcb: float  #: LCB in % of L forward of 0.5 L (negative aft)
    A_BT: float  #: transverse bulb area
    h_B: float  #: height of the bulb's centre above the keel
    C_M: float
    C_WP: float
    A_T: float  #: immersed transom area
    S: float  #: wetted surface of the bare hull
    S_app: float = 0.0
    k2_app: float = 1.5  #: 1 + k2 of the appendages
    C_stern: float = 0.0
    #: model-ship correlation allowance; None: Holtrop & Mennen's formula (a full-scale ship's)
    C_A: float | None = None

    @property
    def C_P(self) -> float:
        return self.volume / (self.L * self.B * self.T * self.C_M)

    @property
    def C_B(self) -> float:
        return self.volume / (self.L * self.B * self.T)

    def geometry_coefficients(self) -> dict[str, float]:
        """The speed-independent coefficients of the method."""
        L, B, T, Cp, lcb = self.L, self.B, self.T, self.C_P, self.lcb
        LR = L * (1 - Cp + 0.06 * Cp * lcb / (4 * Cp - 1))
        tl = T / L
        c12 = tl**0.2228446 if tl > 0.05 else (48.20 * (tl - 0.02) ** 2.078 + 0.479948 if tl > 0.02 else 0.479948)
        c13 = 1 + 0.003 * self.C_stern
        k1 = c13 * (0.93 + c12 * (B / LR) ** 0.92497 * (0.95 - Cp) ** -0.521448 * (1 - Cp + 0.0225 * lcb) ** 0.6906)
        bl = B / L
        c7 = 0.229577 * bl**0.33333 if bl < 0.11 else (bl if bl < 0.25 else 0.5 - 0.0625 * L / B)
        iE = 1 + 89 * np.exp(-((L / B) ** 0.80856) * (1 - self.C_WP) ** 0.30484 * (1 - Cp - 0.0225 * lcb) ** 0.6367
                             * (LR / B) ** 0.34574 * (100 * self.volume / L**3) ** 0.16302)
        c1 = 2223105 * c7**3.78613 * (T / B) ** 1.07961 * (90 - iE) ** -1.37565
        c3 = (
            0.56 * self.A_BT**1.5 / (B * T * (0.31 * np.sqrt(self.A_BT) + self.T_F - self.h_B))
            if self.A_BT > 0
            else 0.0
        )
        c2 = np.exp(-1.89 * np.sqrt(c3))
        c5 = 1 - 0.8 * self.A_T / (B * T * self.C_M)
        c16 = 8.07981 * Cp - 13.8673 * Cp**2 + 6.984388 * Cp**3 if Cp < 0.8 else 1.73014 - 0.7067 * Cp
        m1 = 0.0140407 * L / T - 1.75254 * self.volume ** (1 / 3) / L - 4.79323 * B / L - c16
        L3V = L**3 / self.volume
        c15 = -1.69385 if L3V < 512 else (-1.69385 + (L / self.volume ** (1 / 3) - 8) / 2.36 if L3V < 1727 else 0.0)
        lam = 1.446 * Cp - 0.03 * L / B if L / B < 12 else 1.446 * Cp - 0.36
        PB = 0.56 * np.sqrt(self.A_BT) / (self.T_F - 1.5 * self.h_B) if self.A_BT > 0 else 0.0
        c4 = min(self.T_F / L, 0.04)
        CA = (0.006 * (L + 100) ** -0.16 - 0.00205 + 0.003 * np.sqrt(L / 7.5) * self.C_B**4 * c2 * (0.04 - c4)
              if self.C_A is None else self.C_A)
        return dict(L_R=LR, c12=c12, c13=c13, k1=k1, c7=c7, i_E=iE, c1=c1, c2=c2, c3=c3, c5=c5, c16=c16, m1=m1,
                    c15=c15, lam=lam, P_B=PB, c4=c4, C_A=CA)


def holtrop_mennen_components(hull: HoltropMennenHull, V, rho: float, nu: float, g: float = 9.81) -> dict:
    """R_F, 1+k1, R_APP, R_W, R_B, R_TR, R_A and R_T [N] at speed V (float or CasADi symbol)."""
    c = hull.geometry_coefficients()
    L, B = hull.L, hull.B
    Fn = V / ca.sqrt(g * L)
    Re = V * L / nu
    CF = 0.075 / (ca.log10(Re) - 2) ** 2
    q = 0.5 * rho * V**2
    R_F = q * hull.S * CF
    R_APP = q * hull.S_app * hull.k2_app * CF
    m2 = c["c15"] * hull.C_P**2 * ca.exp(-0.1 * Fn**-2)
    R_W = (
        c["c1"]
        * c["c2"]
        * c["c5"]
        * hull.volume
        * rho
        * g
        * ca.exp(c["m1"] * Fn**-0.9 + m2 * ca.cos(c["lam"] * Fn**-2))
    )
    if hull.A_BT > 0:
        Fni = V / ca.sqrt(g * (hull.T_F - hull.h_B - 0.25 * np.sqrt(hull.A_BT)) + 0.15 * V**2)
        R_B = 0.11 * ca.exp(-3 * c["P_B"] ** -2) * Fni**3 * hull.A_BT**1.5 * rho * g / (1 + Fni**2)
    else:
        Fni, R_B = 0 * V, 0 * V
    if hull.A_T > 0:
        FnT = V / ca.sqrt(2 * g * hull.A_T / (B + B * hull.C_WP))
        R_TR = q * hull.A_T * ca.if_else(FnT < 5, 0.2 * (1 - 0.2 * FnT), 0)
    else:
        FnT, R_TR = 0 * V, 0 * V
    # on the wetted surface including appendages: this reproduces the paper's example (221.98 kN)
    R_A = q * (hull.S + hull.S_app) * c["C_A"]
    R_T = R_F * c["k1"] + R_APP + R_W + R_B + R_TR + R_A
    return dict(Fn=Fn, C_F=CF, R_F=R_F, k1=c["k1"], R_APP=R_APP, m2=m2, R_W=R_W, F_ni=Fni, R_B=R_B, F_nT=FnT,
                R_TR=R_TR, R_A=R_A, R_T=R_T, **{f"coef_{k}": v for k, v in c.items()})


@dataclass(frozen=True)
class HoltropMennenInputs:
    hull: HoltropMennenHull
    nu: float | None  #: kinematic viscosity, m^2/s (None: 1.18831e-6, sea water at 15 °C, ITTC 7.5-02-01-03)


def _correlation_allowance(node, vessel) -> float | None:
    """`correlation_allowance: auto` (default): Holtrop & Mennen's C_A for a full-scale ship, 0 for a Froude-scaled
    model (a model's own resistance has no model-ship correlation); or a number."""
    value = node.raw("correlation_allowance", "auto")
    if value == "auto":
        model_scale = vessel.scaling is not None and vessel.scaling.scale > 1.0
        return 0.0 if model_scale else None
    return node.number("correlation_allowance", between=(-0.001, 0.002))


#: the largest Froude number of the wave-resistance branch implemented (Holtrop & Mennen 1982)
HOLTROP_FROUDE_LIMIT = 0.4  # 1


class HoltropMennen(ForceModel):
    kind = "holtrop_mennen"
    Inputs = HoltropMennenInputs
    inputs: HoltropMennenInputs  #: the model's inputs, typed
    KEYS = table(
        "holtrop_mennen", "Calm-water resistance by Holtrop & Mennen (1982), as -R(u) in surge.",
        waterline_length=Key("length on the waterline L_wl", "length", positive=True),
        beam=Key("moulded beam B", "length", positive=True),
        draught=Key("mean draught T", "length", positive=True),
        draught_forward=Key("draught at the forward perpendicular T_F", "length", required=False, positive=True,
                            default_varies=True, why_default="the mean draught (even keel)"),
        displacement_volume=Key("displaced volume", "volume", positive=True),
        lcb_percent=Key("LCB forward of 0.5 L_wl, % of L_wl", between=(-10.0, 10.0)),
        bulb_area=Key("transverse bulb area A_BT at the forward perpendicular", "area", required=False,
                      default=0.0, nonnegative=True, why_default="no bulb"),
        bulb_height=Key("height h_B of the bulb area's centre above the keel", "length", required=False,
                        default=0.0, nonnegative=True, why_default="no bulb"),
        midship_coefficient=Key("midship section coefficient C_M", between=(0.5, 1.0)),
        waterplane_coefficient=Key("waterplane coefficient C_WP", between=(0.5, 1.0)),
        transom_area=Key("immersed transom area A_T", "area", required=False, default=0.0, nonnegative=True,
                         why_default="no immersed transom"),
        wetted_surface=Key("wetted surface of the bare hull S", "area", positive=True),
        appendage_area=Key("wetted area of the appendages S_app", "area", required=False, default=0.0,
                           nonnegative=True, why_default="bare hull"),
        appendage_form_factor=Key("appendage form factor 1 + k_2", required=False, default=1.5,
                                  between=(1.0, 4.0), why_default="rudder behind skeg (Holtrop & Mennen 1982)"),
        stern_coefficient=Key("afterbody form C_stern (-10 V, 0 normal, 10 U-shaped)", required=False,
                              default=0.0, between=(-25.0, 10.0), why_default="normal section shape"),
        correlation_allowance=Key("model-ship correlation allowance C_A", between=(-0.001, 0.002),
                                  condition="'auto' (default: Holtrop & Mennen's formula at full scale, 0 for a "
                                  "Froude-scaled model) or a number"),
        kinematic_viscosity=Key("kinematic viscosity of the water", "kinematic_viscosity", required=False,
                                positive=True, default_varies=True,
                                why_default="sea water at 15 deg C (ITTC 7.5-02-01-03), by the water density"),
    )

    @classmethod
    def parse(cls, node, vessel) -> HoltropMennenInputs:
        q = node.quantity
        hull = HoltropMennenHull(
            L=q("waterline_length", "length", positive=True), B=q("beam", "length", positive=True),
            T=q("draught", "length", positive=True),
            T_F=q("draught_forward", "length", None, positive=True) or q("draught", "length", positive=True),
            volume=q("displacement_volume", "volume", positive=True),
            lcb=node.read("lcb_percent"), A_BT=q("bulb_area", "area", 0.0, nonnegative=True),
            h_B=q("bulb_height", "length", 0.0, nonnegative=True),
            C_M=node.read("midship_coefficient"),
            C_WP=node.read("waterplane_coefficient"),
            A_T=q("transom_area", "area", 0.0, nonnegative=True), S=q("wetted_surface", "area", positive=True),
            S_app=q("appendage_area", "area", 0.0, nonnegative=True),
            k2_app=node.read("appendage_form_factor"),
            C_stern=node.read("stern_coefficient"),
            C_A=_correlation_allowance(node, vessel),
        )
        nu = node.quantity("kinematic_viscosity", "kinematic_viscosity", None, positive=True)
        node.finish()
        return HoltropMennenInputs(hull, nu)

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        nu = 1.18831e-6 if self.inputs.nu is None else self.inputs.nu
        u = ctx.V[0]
        V = ca.sqrt(u**2 + (1e-3 * ca.sqrt(ctx.g * self.inputs.hull.L)) ** 2)
        # rho and g as numbers: the method's coefficients are fitted, not a parameter sweep target
        comp = holtrop_mennen_components(self.inputs.hull, V, ctx.rho, nu, ctx.g)
        X = -comp["R_T"] * u / V
        outputs = {k: (comp[k], "N") for k in ("R_F", "R_APP", "R_W", "R_B", "R_TR", "R_A", "R_T")}
        # the wave-resistance formula implemented is the method's Fn < 0.4 branch
        validity = (Validity("Froude number Fn", comp["Fn"], 0.0, HOLTROP_FROUDE_LIMIT, "",
                             "Holtrop & Mennen 1982, wave resistance for Fn < 0.4"),)
        return ForceResult(ca.vertcat(X, 0, 0, 0, 0, 0), outputs, validity=validity)
