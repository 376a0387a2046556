"""Radiation from the hydrodynamic database (Eqs. 32, 34, 35 at zero speed): A(inf) into M_T and the
memory force by fitted state-space models whose states are part of the ship model.

    tau_rad,i = -sum_j C_ij x_ij,  x_ij_dot = A_ij x_ij + B_ij v_j   (v: velocity of the database's
    reference point, the body origin; tau moved to G)

The database's A(inf) for the radiating DOFs replaces the vessel's own added masses for those DOFs.
The forward-speed correction terms (L_S of ERRATA item 7) are not included yet.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..hydrodb import load_for_vessel
from ..radiation import fit_state_space
from . import register
from .base import ForceContext, ForceModel, ForceResult, Scope

_DOF = {"surge": 0, "sway": 1, "heave": 2, "roll": 3, "pitch": 4, "yaw": 5}


@register
class Radiation(ForceModel):
    kind = "radiation"

    def __init__(self, name, node, vessel):
        super().__init__(name, node, vessel)
        db = load_for_vessel(node, vessel)
        names = node.list("dofs", ["heave", "roll", "pitch"])
        for k, d in enumerate(names):
            if d not in _DOF:
                raise ScenarioError(f"{node.sub('dofs')}[{k}]", f"unknown DOF {d!r}; expected one of {', '.join(_DOF)}")
        self.dofs = sorted(_DOF[d] for d in names)
        order = int(node.number("order", 4, positive=True, integer=True))
        node.finish()
        self.A_inf = np.zeros((6, 6))
        idx = np.ix_(self.dofs, self.dofs)
        self.A_inf[idx] = db.added_mass_inf[idx]
        vessel.added_mass[idx] = 0.0  # the database's A(inf) replaces the vessel's estimates
        peak = max(np.max(np.abs(db.damping[:, i, i])) for i in self.dofs)
        self.pairs = []
        for i in self.dofs:
            for j in self.dofs:
                if np.max(np.abs(db.damping[:, i, j])) > 1e-3 * peak or i == j:
                    ss = fit_state_space(db.omega, db.added_mass[:, i, j], db.damping[:, i, j], db.added_mass_inf[i, j], order)
                    self.pairs.append((i, j, ss))
        self.fit_quality = {(i, j): (ss.r2_added_mass, ss.r2_damping) for i, j, ss in self.pairs}
        self.state_names = tuple(f"x{i}{j}_{k}" for i, j, ss in self.pairs for k in range(len(ss.A)))
        self.state_units = tuple("m*s" if j < 3 else "rad*s" for i, j, ss in self.pairs for _ in range(len(ss.A)))

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        # V at the body origin: v_O = v_G + r_G x omega
        T = ctx.origin_transform()
        V_O = ca.mtimes(T, ctx.V)
        F = ca.SX.zeros(6)
        rates = []
        k = 0
        for i, j, ss in self.pairs:
            n = len(ss.A)
            x = states[k:k + n]
            rates.append(ca.mtimes(ca.DM(ss.A), x) + ca.DM(ss.B) * V_O[j])
            F[i] -= ca.mtimes(ca.DM(ss.C), x)
            k += n
        tau = ca.mtimes(T.T, F)  # generalised force at O -> at G
        A_G = ca.mtimes(T.T, ca.mtimes(ca.DM(self.A_inf), T))
        outputs = {f"memory_{c}": (F[d], "N" if d < 3 else "N*m") for c, d in zip("XYZKMN", range(6)) if d in self.dofs}
        return ForceResult(tau, outputs, state_rates=ca.vertcat(*rates), added_mass=A_G)
