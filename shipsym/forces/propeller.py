"""MMG propeller thrust X_P = (1 - t_P) rho n^2 D^4 K_T(J), J = u_P / (n D), u_P = (1 - w_P) u.

Wake in manoeuvring (Yasukawa & Yoshimura 2015 with the C1, C2 form of the KVLCC2 data):
(1 - w_P) = (1 - w_P0) [1 + (1 - exp(-C1 |beta_P|)) (C2 - 1)], beta_P = beta - x'_P r',
C2 = C2+ for beta_P > 0, C2- otherwise. K_T is either the MMG quadratic k0 + k1 J + k2 J^2 or the
Wageningen B-series polynomial (Z, P/D, A_E/A_0), which also gives the torque from K_Q.

n = 0 (locked propeller) is valid: with the quadratic, rho n^2 D^4 K_T(J) is evaluated in its expanded
form rho D^2 (k0 n^2 D^2 + k1 n D u_P + k2 u_P^2), defined for any n; with the B-series, J uses
n regularised as sqrt(n^2 + n_eps^2) (n_eps = 1e-3 sqrt(g/L), Froude-scaled) and the thrust vanishes
with n^2. The propeller speed (`speed: 99 rpm`, or a table) is an input signal.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..names import indexed_name
from ..scenario.signals import Signal, read_signal
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope, Validity
from ..scenario.keys import Key, table
from .mmg_hull import midship_kinematics


@lru_cache(maxsize=1)
def wageningen_coefficients() -> dict[str, np.ndarray]:
    """Rows (C, s, t, u, v) of the K_T and K_Q polynomials."""
    text = resources.files("shipsym.data").joinpath("wageningen_b_series.csv").read_text()
    rows = [r for r in csv.reader(line for line in text.splitlines() if not line.startswith("#"))][1:]
    out: dict[str, list] = {"KT": [], "KQ": []}
    for r in rows:
        out[r[0]].append([float(x) for x in r[1:]])
    return {k: np.array(v) for k, v in out.items()}


def wageningen_kt_kq(J, pitch_ratio, area_ratio, blades):
    """B-series K_T(J) and K_Q(J) (Oosterveld & van Oossanen 1975)."""
    c = wageningen_coefficients()
    terms = lambda rows: sum(C * J**s * pitch_ratio**t * area_ratio**u * blades**v for C, s, t, u, v in rows)  # noqa: E731
    return terms(c["KT"]), terms(c["KQ"])


@dataclass(frozen=True)
class PropellerInputs:
    L: float  #: Lpp, m
    D: float  #: diameter, m
    t_P: float  #: thrust deduction
    w_P0: float  #: wake fraction in straight motion
    x_P: float  #: x'_P, non-dimensional longitudinal position
    C1: float
    C2p: float
    C2n: float
    kt_model: str  #: mmg_quadratic or wageningen
    kt: tuple[float, float, float] | None  #: k0, k1, k2 of the quadratic K_T
    blades: float
    pitch_ratio: float
    area_ratio: float
    shaft_depth: float | None  #: m, body z (None: the height of G)
    speed: Signal  #: propeller speed, rad/s


class Propeller(ForceModel):
    kind = "propeller"
    Inputs = PropellerInputs
    inputs: PropellerInputs  #: the model's inputs, typed
    KEYS = table(
        "propeller", "MMG propeller thrust (1 - t_P) T in surge, with the wake fraction's drift correction; K_T "
        "quadratic in J or from the Wageningen B-series. Needs the vessel particular lpp.",
        kt_model=Key("open-water K_T(J): mmg_quadratic (kt_quadratic) or wageningen (B-series)", "string",
                     required=False, default="mmg_quadratic", choices=("mmg_quadratic", "wageningen"),
                     why_default="the MMG standard method's form"),
        kt_quadratic=Key("[k0, k1, k2] of K_T = k0 + k1 J + k2 J^2", "list", required=False,
                         condition="required with kt_model: mmg_quadratic"),
        diameter=Key("propeller diameter D_P", "length", positive=True),
        thrust_deduction=Key("thrust deduction factor t_P", between=(0.0, 0.99)),
        wake_fraction=Key("effective wake fraction w_P0 in straight motion", between=(0.0, 0.99)),
        x_position=Key("x'_P = x_P / Lpp of the propeller", between=(-1.0, 1.0)),
        wake_C1=Key("C_1 of the wake's change with beta_P (w_P = 1 - (1 - w_P0)(1 + (1 - exp(-C_1 |beta_P|))"
                    "(C_2 - 1)))", required=False, default=0.0, nonnegative=True,
                    why_default="no drift correction of the wake"),
        wake_C2_positive=Key("C_2 for beta_P > 0", required=False, default=1.0, positive=True,
                             why_default="no drift correction of the wake"),
        wake_C2_negative=Key("C_2 for beta_P < 0", required=False, default=1.0, positive=True,
                             why_default="no drift correction of the wake"),
        blades=Key("number of blades Z", "integer", between=(2, 7), default=0.0,
                   condition="required with kt_model: wageningen (its polynomials' domain)"),
        pitch_ratio=Key("pitch ratio P/D at 0.7 R", between=(0.5, 1.4), default=0.0,
                        condition="required with kt_model: wageningen (its polynomials' domain)"),
        area_ratio=Key("expanded blade area ratio A_E/A_0", between=(0.3, 1.05), default=0.0,
                       condition="required with kt_model: wageningen (its polynomials' domain)"),
        shaft_depth=Key("depth (z) of the shaft where the thrust acts", "length", required=False),
        speed=Key("propeller speed n (a value, e.g. '105 rpm', or a time table {file: …})", "signal",
                  nonnegative=True),
    )

    @classmethod
    def parse(cls, node, vessel) -> PropellerInputs:
        kt_model = node.read("kt_model")
        kt = node.list("kt_quadratic", None)
        kt = tuple(float(k) for k in kt) if kt is not None else None
        if kt_model == "mmg_quadratic" and (kt is None or len(kt) != 3):
            raise ScenarioError(node.sub("kt_quadratic"), "expected [k0, k1, k2] of K_T = k0 + k1 J + k2 J^2")
        bseries = () if kt_model == "wageningen" else (0.0,)
        inputs = PropellerInputs(
            L=vessel.particular("lpp", node.sub("model")),
            D=node.read("diameter"),
            t_P=node.read("thrust_deduction"),
            w_P0=node.read("wake_fraction"),
            x_P=node.read("x_position"),
            C1=node.read("wake_C1"),
            C2p=node.read("wake_C2_positive"),
            C2n=node.read("wake_C2_negative"),
            kt_model=kt_model,
            kt=kt,
            # the B-series polynomials' domain (Oosterveld & van Oossanen 1975)
            # required for the B-series (they set K_T and K_Q); unused by the quadratic
            blades=node.number("blades", *bseries, integer=True, between=(2, 7)),
            pitch_ratio=node.number("pitch_ratio", *bseries, between=(0.5, 1.4)),
            area_ratio=node.number("area_ratio", *bseries, between=(0.3, 1.05)),
            shaft_depth=node.read("shaft_depth"),
            speed=read_signal(node, "speed", "angular_speed", nonnegative=True),  # '99 rpm' or a table; no astern
        )
        node.finish()
        return inputs

    def controls(self) -> dict[str, tuple[str, str]]:
        return {"speed": ("rad/s", "propeller speed")}

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        L = scope.scalar("lpp", self.inputs.L, "m")
        D = scope.scalar("diameter", self.inputs.D)
        t_P = scope.scalar("thrust_deduction", self.inputs.t_P)
        w_P0 = scope.scalar("wake_fraction", self.inputs.w_P0)
        x_P = scope.scalar("x_position", self.inputs.x_P)
        C1 = scope.scalar("wake_C1", self.inputs.C1)
        C2p, C2n = scope.scalar("wake_C2_positive", self.inputs.C2p), scope.scalar("wake_C2_negative", self.inputs.C2n)
        n = self.inputs.speed.expression(ctx.t, scope, "speed", "rad/s") / (2 * ca.pi)
        u, v_m, r, U, beta = midship_kinematics(ctx, L)
        beta_P = beta - x_P * r * L / U
        C2 = ca.if_else(beta_P > 0, C2p, C2n)
        one_minus_w = (1 - w_P0) * (1 + (1 - ca.exp(-C1 * ca.fabs(beta_P))) * (C2 - 1))
        u_P = one_minus_w * u
        u_eps2 = (1e-3 * ca.sqrt(ctx.g * L)) ** 2
        outputs = {}
        if self.inputs.kt_model == "mmg_quadratic":
            given = scope.source("kt_quadratic")  # the list K_T = k0 + k1 J + k2 J^2 was given as
            k0, k1, k2 = (scope.scalar(f"kt{i}", k, source=indexed_name(given, i) if given else "")
                          for i, k in enumerate(self.inputs.kt))
            poly = k0 * (n * D) ** 2 + k1 * n * D * u_P + k2 * u_P**2  # = (n D)^2 K_T(J)
            thrust = ctx.rho * D**2 * poly
            kt_over_j2 = poly / (u_P**2 + u_eps2)
            J = u_P * n * D / ((n * D) ** 2 + u_eps2)
            KT = k0 + k1 * J + k2 * J**2
            source = "the open-water K_T quadratic: 0 <= J <= J(K_T = 0)"
        else:
            Z = scope.scalar("blades", self.inputs.blades)
            PD, AEA0 = (
                scope.scalar("pitch_ratio", self.inputs.pitch_ratio),
                scope.scalar("area_ratio", self.inputs.area_ratio),
            )
            n_reg = ca.sqrt(n**2 + 1e-6 * ctx.g / L)
            J = u_P / (n_reg * D)
            KT, KQ = wageningen_kt_kq(J, PD, AEA0, Z)
            thrust = ctx.rho * n**2 * D**4 * KT
            kt_over_j2 = KT / (J**2 + u_eps2 / (n_reg * D) ** 2)
            outputs["torque"] = (ctx.rho * n**2 * D**5 * KQ, "N*m")
            outputs["KQ"] = (KQ, "1")
            source = "Wageningen B-series open-water data (Oosterveld & van Oossanen 1975): 0 <= J <= J(K_T = 0)"
        X_P = (1 - t_P) * thrust
        z = ctx.r_G[2] if self.inputs.shaft_depth is None else scope.scalar("shaft_depth", self.inputs.shaft_depth)
        tau = ctx.at_G(ca.vertcat(X_P, 0, 0), ca.vertcat(x_P * L, 0, z))
        outputs.update({
            "thrust": (thrust, "N"), "X_P": (X_P, "N"), "advance_ratio": (J, "1"), "rps": (n, "1/s"),
            "wake_factor": (one_minus_w, "1"), "inflow_speed": (u_P, "m/s"), "kt_over_j2": (kt_over_j2, "1"),
            "diameter": (D, "m"),
        })
        # the open-water data run from the bollard pull (J = 0) to zero thrust: beyond, the propeller brakes
        # (K_T < 0) or turns astern in ahead flow (J < 0), where neither polynomial was fitted
        validity = [Validity("propeller speed n", n, 0.0, np.inf, "1/s", "ahead only: no astern open-water data"),
                    Validity("advance ratio J", J, 0.0, np.inf, "", source),
                    Validity("thrust coefficient K_T", KT, 0.0, np.inf, "", source)]
        if "KQ" in outputs:
            validity.append(Validity("torque coefficient K_Q", outputs["KQ"][0], 0.0, np.inf, "", source))
        outputs["KT"] = (KT, "1")
        return ForceResult(tau, outputs, breakpoints=self.inputs.speed.breakpoints, validity=tuple(validity))
