"""MMG hull forces (Yasukawa & Yoshimura 2015, the "MMG standard method").

At midship, with the sway velocity v_m of midship and the yaw rate r:

    X_H = 1/2 rho L d U^2 (-R'_0 + X'_vv v'^2 + X'_vr v' r' + X'_rr r'^2 + X'_vvvv v'^4)
    Y_H = 1/2 rho L d U^2 (Y'_v v' + Y'_r r' + Y'_vvv v'^3 + Y'_vvr v'^2 r' + Y'_vrr v' r'^2 + Y'_rrr r'^3)
    N_H = 1/2 rho L^2 d U^2 (N'_v v' + … same terms with N'),   v' = v_m / U, r' = r L / U,

optionally with Kijima's terms Y'_v|v| |v'| v' + Y'_r|r| |r'| r' (and N'), for estimated coefficients.

Derivation of how it joins the 6-DOF core. The MMG equations at midship read
(m + m_x) u_dot - (m + m_y) v_m r - x_G m r^2 = X and (m + m_y) v_m_dot + (m + m_x) u r + x_G m r_dot = Y,
(I_zG + x_G^2 m + J_z) r_dot + x_G m (v_m_dot + u r) = N_m. With v_G = v_m + x_G r, the rigid-body part is
exactly the core's Eq. 4 at G (its C(V) gives m r v_G in X and -m r u in Y). What remains is the added
mass: the kinetic energy 1/2 (m_x u^2 + m_y v_m^2 + J_z r^2) gives, at G, the 6x6 entries
A_11 = m_x, A_22 = m_y, A_26 = A_62 = -x_G m_y, A_66 = J_z + x_G^2 m_y (added to M_T), and the
added-mass Coriolis forces +m_y v_m r in X and -m_x u r in Y at midship, supplied here. No Munk yaw
moment is added: N'_v already contains it. Midship forces move to G as N_G = N_m - x_G Y (+ y_G X).
The midship point is taken at the height of G, so the 3-DOF model brings no roll or pitch moment,
unless `force_depth` places the hull's lateral force lower (the heel in a turn of a 6-DOF run).

U -> 0: U is regularised as sqrt(u^2 + v_m^2 + U_eps^2), U_eps = 1e-3 sqrt(g L) (Froude-scaled; it
changes the forces by less than 1e-4 relative at service speed), so v', r' and the forces stay finite.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import dataclasses

import casadi as ca

from ..errors import ScenarioError
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope, Validity
from ..scenario.keys import Key, table

X_TERMS = ("X_vv", "X_vr", "X_rr", "X_vvvv")
Y_TERMS = ("Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vrr", "Y_rrr")
N_TERMS = ("N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr")
MASS_TERMS = ("m_x", "m_y", "J_z")
#: optional terms of Kijima's form, |v'| v' and |r'| r' (the MMG standard's cubic polynomial has none)
ABS_TERMS = ("Y_vav", "Y_rar", "N_vav", "N_rar")

#: what each MMG coefficient is (Yasukawa & Yoshimura 2015, their notation)
MMG_MEANINGS = {
    "m_x": "surge added mass m'_x", "m_y": "sway added mass m'_y", "J_z": "yaw added moment of inertia J'_z",
    "X_vv": "surge force derivative X'_vv (of v'^2)", "X_vr": "X'_vr (of v' r')", "X_rr": "X'_rr (of r'^2)",
    "X_vvvv": "X'_vvvv (of v'^4)", "Y_v": "sway force derivative Y'_v", "Y_r": "Y'_r (of r')",
    "Y_vvv": "Y'_vvv (of v'^3)", "Y_vvr": "Y'_vvr (of v'^2 r')", "Y_vrr": "Y'_vrr (of v' r'^2)",
    "Y_rrr": "Y'_rrr (of r'^3)", "N_v": "yaw moment derivative N'_v", "N_r": "N'_r (of r')",
    "N_vvv": "N'_vvv (of v'^3)", "N_vvr": "N'_vvr (of v'^2 r')", "N_vrr": "N'_vrr (of v' r'^2)",
    "N_rrr": "N'_rrr (of r'^3)", "Y_vav": "Y'_v|v| (of |v'| v', Kijima's form)",
    "Y_rar": "Y'_r|r| (of |r'| r', Kijima's form)", "N_vav": "N'_v|v| (of |v'| v', Kijima's form)",
    "N_rar": "N'_r|r| (of |r'| r', Kijima's form)",
}

#: U_eps / sqrt(g L): the speed below which U is regularised (see the module docstring)
U_REGULARISATION = 1e-3


def midship_kinematics(
    ctx: ForceContext, L: ca.SX, eps: float = U_REGULARISATION
) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, ca.SX]:
    """(u, v_m, r, U, beta) with U regularised at rest; shared by the hull, propeller and rudder models."""
    u = ctx.V[0]
    r = ctx.V[5]
    v_m = ctx.V[1] - ctx.r_G[0] * r  # sway velocity at midship (at the height of G)
    U = ca.sqrt(u**2 + v_m**2 + (eps * ca.sqrt(ctx.g * L)) ** 2)
    beta = ca.atan2(-v_m, u)
    return u, v_m, r, U, beta


def hull_coefficients_XYN(c: dict[str, ca.SX], v: ca.SX, r: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """MMG polynomial X'_H (without -R'_0), Y'_H, N'_H of v' and r'."""
    X = c["X_vv"] * v**2 + c["X_vr"] * v * r + c["X_rr"] * r**2 + c["X_vvvv"] * v**4
    cubic = (v, r, v**3, v**2 * r, v * r**2, r**3)
    Y = sum(c[k] * term for k, term in zip(Y_TERMS, cubic))
    N = sum(c[k] * term for k, term in zip(N_TERMS, cubic))
    absolute = {"vav": ca.fabs(v) * v, "rar": ca.fabs(r) * r}
    Y = Y + sum(c[k] * absolute[k[2:]] for k in ABS_TERMS[:2] if k in c)
    N = N + sum(c[k] * absolute[k[2:]] for k in ABS_TERMS[2:] if k in c)
    return X, Y, N


@dataclass(frozen=True)
class MMGHullInputs:
    L: float  #: Lpp, m
    d: float  #: draught, m
    coef: Mapping[str, float]  #: non-dimensional MMG coefficients m_x … N_rrr
    R0: float  #: R'_0 (used with resistance: mmg)
    resistance: str  #: mmg or none
    #: depth (z, body axes) where X_H, Y_H act; None: the height of G (no heel or trim moment, 3-DOF MMG)
    force_depth: float | None
    #: the MMG standard's added-mass Coriolis terms +m_y v_m r in X and -m_x u r in Y (false: left out, as
    #: xdyn's MMG hull model of 2022–2024 did)
    added_mass_coriolis: bool = True
    #: the Froude numbers U / sqrt(g Lpp) the coefficients hold for (their captive tests), if stated
    froude_range: tuple[float, float] | None = None


def _froude_range(node) -> tuple[float, float] | None:
    """The optional `froude_range: [low, high]` of the coefficients."""
    raw = node.list("froude_range", None)
    if raw is None:
        return None
    if len(raw) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw) \
            or not 0 <= raw[0] < raw[1] <= 2:
        raise ScenarioError(node.sub("froude_range"), f"expected [low, high] with 0 <= low < high <= 2; got {raw}")
    return float(raw[0]), float(raw[1])


class MMGHull(ForceModel):
    kind = "mmg_hull"
    Inputs = MMGHullInputs
    inputs: MMGHullInputs  #: the model's inputs, typed
    KEYS = table(
        "mmg_hull", "MMG hull forces at midship (Yasukawa & Yoshimura 2015): non-dimensional by 1/2 rho L d U^2 "
        "(forces), 1/2 rho L^2 d U^2 (moment), 1/2 rho L^2 d (masses), 1/2 rho L^4 d (inertia); v' = v_m / U, "
        "r' = r L / U. Needs the vessel particulars lpp and draught.",
        **{k: Key(MMG_MEANINGS[k]) for k in (*MASS_TERMS, *X_TERMS, *Y_TERMS, *N_TERMS)},
        **{k: Key(MMG_MEANINGS[k], required=False, why_default="the MMG standard's cubic polynomial has no such "
                  "term (absent: no term in the model)") for k in ABS_TERMS},
        R_0=Key("straight-ahead resistance coefficient R'_0 = R / (1/2 rho L d U^2)", nonnegative=True,
                condition="required with resistance: mmg"),
        resistance=Key("resistance model of the hull: R'_0 (mmg) or none (another model gives it)", "string",
                       required=False, default="mmg", choices=("mmg", "none"),
                       why_default="the MMG standard method's R'_0"),
        force_depth=Key("depth (z) where the hull's X_H, Y_H act", "length", required=False,
                        why_default="", default=None),
        added_mass_coriolis=Key("the MMG standard's added-mass Coriolis terms +m_y v_m r, -m_x u r", "boolean",
                                required=False, default=True, why_default="they are part of the MMG standard method"),
        froude_range=Key("Froude numbers [low, high] the coefficients hold for (their captive tests)", "list",
                         required=False),
    )

    @classmethod
    def parse(cls, node, vessel) -> MMGHullInputs:
        node.expect(*MASS_TERMS, *X_TERMS, *Y_TERMS, *N_TERMS, "R_0")
        inputs = MMGHullInputs(
            vessel.particular("lpp", node.sub("model")), vessel.particular("draught", node.sub("model")),
            MappingProxyType({**{k: node.read(k) for k in (*MASS_TERMS, *X_TERMS, *Y_TERMS, *N_TERMS)},
                              **{k: v for k in ABS_TERMS if (v := node.read(k)) is not None}}),
            0.0, node.read("resistance"),
            node.read("force_depth"),
            node.read("added_mass_coriolis"), _froude_range(node))
        # R'_0 changes the speed of every run: no silent default (resistance: none leaves it unused)
        if inputs.resistance == "mmg":
            R0 = node.number("R_0", nonnegative=True)
        else:  # unused: another model gives the resistance
            node.raw("R_0", None)
            R0 = 0.0
        node.finish()
        return dataclasses.replace(inputs, R0=R0)

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        L = scope.scalar("lpp", self.inputs.L, "m")
        d = scope.scalar("draught", self.inputs.d, "m")
        c = {k: scope.scalar(k, v) for k, v in self.inputs.coef.items()}
        u, v_m, r, U, beta = midship_kinematics(ctx, L)
        vp, rp = v_m / U, r * L / U
        Xp, Yp, Np = hull_coefficients_XYN(c, vp, rp)
        if self.inputs.resistance == "mmg":
            Xp = Xp - scope.scalar("R_0", self.inputs.R0)
        q_force = 0.5 * ctx.rho * L * d * U**2
        X_H, Y_H, N_H = q_force * Xp, q_force * Yp, q_force * L * Np
        mass_scale = 0.5 * ctx.rho * L**2 * d
        m_x, m_y, J_z = mass_scale * c["m_x"], mass_scale * c["m_y"], mass_scale * L**2 * c["J_z"]
        if self.inputs.added_mass_coriolis:
            X = X_H + m_y * v_m * r
            Y = Y_H - m_x * u * r
        else:
            X, Y = X_H, Y_H
        z = ctx.r_G[2] if self.inputs.force_depth is None else scope.scalar("force_depth", self.inputs.force_depth)
        midship = ca.vertcat(0, 0, z)
        tau = ctx.at_G(ca.vertcat(X, Y, 0), midship, ca.vertcat(0, 0, N_H))
        xG = ctx.r_G[0]
        A = ca.SX.zeros(6, 6)
        A[0, 0] = m_x
        A[1, 1] = m_y
        A[1, 5] = A[5, 1] = -xG * m_y
        A[5, 5] = J_z + xG**2 * m_y
        outputs = {
            "X_H": (X_H, "N"), "Y_H": (Y_H, "N"), "N_H_midship": (N_H, "N*m"),
            "drift_angle": (beta, "rad"), "speed": (U, "m/s"), "v_midship": (v_m, "m/s"),
        }
        validity = ()
        if self.inputs.froude_range is not None:
            validity = (Validity("Froude number U/sqrt(g Lpp)", U / ca.sqrt(ctx.g * L), *self.inputs.froude_range, "",
                                 "the Froude numbers its coefficients hold for (the vessel file's froude_range)"),)
        return ForceResult(tau, outputs, added_mass=A, validity=validity)
