"""Radiation from the hydrodynamic database (Eqs. 32, 34, 35): A(inf) into M_T, the memory force by fitted
state-space models whose states are part of the ship model, and the forward-speed correction.

    tau_rad = -A_inf V_dot + A_inf L_S(V_bar) (V - V_bar) - int K(t', V_bar) (V(t - t') - V_bar) dt'
    K(t, V_bar) = K_B(t) - K_A(t) L_S(V_bar),   K_B = 2/pi int B cos,   K_A = 2/pi int (A - A_inf) cos

with (ERRATA item 7) (L_S V)_1 = -v_bar r, (L_S V)_2 = u_bar r, (L_S V)_3 = v_bar p - u_bar q. Each DOF pair's
K_B is the impulse response of the fitted H(s) = C (sI - A)^-1 B with H(0) = 0, so K_A(t) = int_0^t K_B,
whose transfer function is H(s)/s: the same (A, B) with the numerator shifted (C_A). The K_B part is driven
by V - V_bar, the K_A part by L_S(V_bar)(V - V_bar) (its own states, only when V_bar is not zero). V is the
velocity of the database's reference point (the body origin); forces are moved to G. V_bar = (u_bar, v_bar)
is the mean horizontal velocity, a parameter (`mean_velocity`, default zero: the zero-speed model).
The database's A(inf) for the radiating DOFs replaces the vessel's own added masses for those DOFs.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..hydro.hydrodb import load_for_vessel
from ..hydro.state_space import StateSpace, fit_state_space
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..scenario.keys import Key, table
from ..names import FORCE_COMPONENTS

_DOF = {"surge": 0, "sway": 1, "heave": 2, "roll": 3, "pitch": 4, "yaw": 5}


@dataclass(frozen=True)
class RadiationInputs:
    dofs: tuple[int, ...]  #: radiating DOFs (0–5)
    mean_velocity: tuple[float, float]  #: (u, v) about which the forward-speed terms are taken, m/s
    A_inf: np.ndarray  #: 6x6 A(inf) at the body origin of the radiating DOFs (zeros elsewhere)
    pairs: tuple[tuple[int, int, StateSpace], ...]  #: (i, j, fitted memory model) per coupled DOF pair


class Radiation(ForceModel):
    kind = "radiation"
    Inputs = RadiationInputs
    inputs: RadiationInputs  #: the model's inputs, typed
    KEYS = table(
        "radiation", "Radiation forces: the infinite-frequency added mass and a state-space fit of the memory "
        "kernels (Cummins) from a BEM database.",
        database=Key("the BEM database file (NetCDF, relative to the scenario file)", "file"),
        dofs=Key("the DOFs radiating (names among surge … yaw)", "list", required=False,
                 default="[heave, roll, pitch]", why_default="the DOFs the manoeuvring model does not cover"),
        order=Key("order of each memory kernel's state-space fit", "integer", required=False, default=4,
                  positive=True, why_default="fits the KVLCC2 kernels within 2 % (see hydro/state_space.py)"),
        mean_velocity=Key("the mean velocity {u, v} about which the forward-speed terms are taken", "mapping",
                          required=False, keys=table("mean_velocity", **{
                              c: Key(f"mean {c}", "speed", required=False, default=0.0, why_default="zero speed")
                              for c in ("u", "v")})),
    )

    @classmethod
    def parse(cls, node, vessel) -> RadiationInputs:
        db = load_for_vessel(node, vessel)
        names = node.list("dofs", ["heave", "roll", "pitch"])
        for k, d in enumerate(names):
            if d not in _DOF:
                raise ScenarioError(f"{node.sub('dofs')}[{k}]", f"unknown DOF {d!r}; expected one of {', '.join(_DOF)}")
        dofs = tuple(sorted(_DOF[d] for d in names))
        order = int(node.read("order"))
        mv = node.node("mean_velocity", {})
        mean_velocity = (mv.read("u"), mv.read("v"))
        mv.finish()
        node.finish()
        A_inf = np.zeros((6, 6))
        idx = np.ix_(dofs, dofs)
        A_inf[idx] = db.added_mass_inf[idx]
        peak = max(np.max(np.abs(db.damping[:, i, i])) for i in dofs)
        pairs = []
        for i in dofs:
            for j in dofs:
                if np.max(np.abs(db.damping[:, i, j])) > 1e-3 * peak or i == j:
                    ss = fit_state_space(
                        db.omega, db.added_mass[:, i, j], db.damping[:, i, j], db.added_mass_inf[i, j], order
                    )
                    pairs.append((i, j, ss))
        return RadiationInputs(dofs, mean_velocity, A_inf, tuple(pairs))

    @property
    def fit_quality(self) -> dict[tuple[int, int], tuple[float, float]]:
        """R^2 of the fitted added mass and damping, per DOF pair."""
        return {(i, j): (ss.r2_added_mass, ss.r2_damping) for i, j, ss in self.inputs.pairs}

    @property
    def forward_speed(self) -> bool:
        return any(self.inputs.mean_velocity)

    @property
    def state_names(self) -> tuple[str, ...]:
        # the K_B part of every pair, then (with a mean velocity) the K_A part of every pair
        parts = ("B", "A") if self.forward_speed else ("B",)
        return tuple(f"x{part}{i}{j}_{k}" for part in parts for i, j, ss in self.inputs.pairs for k in range(len(ss.A)))

    @property
    def state_units(self) -> tuple[str, ...]:
        parts = ("B", "A") if self.forward_speed else ("B",)
        return tuple(
            "m*s" if j < 3 else "rad*s" for _ in parts for i, j, ss in self.inputs.pairs for _ in range(len(ss.A))
        )

    def replaced_added_mass_dofs(self) -> tuple[int, ...]:
        """The database's A(inf) replaces the vessel's own added-mass estimates of the radiating DOFs."""
        return tuple(self.inputs.dofs)

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        # V at the body origin: v_O = v_G + r_G x omega
        T = ctx.origin_transform()
        V_O = ca.mtimes(T, ctx.V)
        u_bar = scope.scalar("mean_velocity_u", self.inputs.mean_velocity[0], "m/s")
        v_bar = scope.scalar("mean_velocity_v", self.inputs.mean_velocity[1], "m/s")
        dV = V_O - ca.vertcat(u_bar, v_bar, 0, 0, 0, 0)
        p, q, r = dV[3], dV[4], dV[5]
        LS_dV = ca.vertcat(-v_bar * r, u_bar * r, v_bar * p - u_bar * q, 0, 0, 0)  # ERRATA item 7
        F = ca.SX.zeros(6)
        rates = []
        k = 0
        for i, j, ss in self.inputs.pairs:
            n = len(ss.A)
            x = states[k:k + n]
            rates.append(ca.mtimes(ca.DM(ss.A), x) + ca.DM(ss.B) * dV[j])
            F[i] -= ca.mtimes(ca.DM(ss.C), x)
            k += n
        if self.forward_speed:
            for i, j, ss in self.inputs.pairs:
                n = len(ss.A)
                x = states[k:k + n]
                C_A = np.append(ss.C.ravel()[1:], 0.0)[None, :]  # H(s) / s: the numerator shifted by one power
                rates.append(ca.mtimes(ca.DM(ss.A), x) + ca.DM(ss.B) * LS_dV[j])
                F[i] += ca.mtimes(ca.DM(C_A), x)
                k += n
        A_inf = ca.DM(self.inputs.A_inf)
        F += ca.mtimes(A_inf, LS_dV)
        tau = ca.mtimes(T.T, F)  # generalised force at O -> at G
        A_G = ca.mtimes(T.T, ca.mtimes(A_inf, T))
        outputs = {
            f"memory_{c}": (F[d], "N" if d < 3 else "N*m")
            for c, d in zip(FORCE_COMPONENTS, range(6))
            if d in self.inputs.dofs
        }
        return ForceResult(tau, outputs, state_rates=ca.vertcat(*rates), added_mass=A_G)
