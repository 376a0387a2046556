"""Diffraction forces (paper Eq. 36) from the hydrodynamic database, for the scenario's incident waves.

For each wave component i (amplitude a_i, frequency omega_i, wave number k_i, direction gamma_i, phase phi_i):

    tau_dif = Re( sum_i F_dif(omega_e,i, beta_i) a_i exp(i theta_i) ),
    theta_i = k_i (x cos gamma_i + y sin gamma_i) - omega_i t + phi_i

at the database's reference point (the body origin, position (x, y) in NED), with the relative heading
beta_i = gamma_i - psi and the encounter frequency omega_e,i = omega_i - k_i U cos(gamma_i - psi) for the
forward speed U (a parameter). F_dif per unit amplitude is interpolated linearly in (omega_e, |beta|);
port headings use the port-starboard mirror (sway, roll and yaw change sign). Capytaine's time factor
exp(-i omega t) matches theta's.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..hydro.waves import Waves
from ..hydro.hydrodb import load_for_vessel
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..scenario.keys import Key, table
from ..names import FORCE_COMPONENTS

MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


@dataclass(frozen=True)
class DiffractionInputs:
    waves: Waves  #: the scenario's incident waves
    forward_speed: float  #: m/s, for the encounter frequency
    beta: np.ndarray  #: relative headings of the table, 0 … pi, rad
    omega: np.ndarray  #: wave frequencies of the table, rad/s
    table: np.ndarray  #: complex diffraction force per unit amplitude at the body origin, n_omega x n_beta x 6


class Diffraction(ForceModel):
    kind = "diffraction"
    Inputs = DiffractionInputs
    inputs: DiffractionInputs  #: the model's inputs, typed
    KEYS = table(
        "diffraction", "Wave diffraction forces from a BEM database (Capytaine NetCDF), for the scenario's waves.",
        database=Key("the BEM database file (NetCDF, relative to the scenario file)", "file"),
        forward_speed=Key("forward speed for the encounter frequency", "speed", required=False, default=0.0,
                          nonnegative=True, why_default="zero speed, as the database"),
    )

    @classmethod
    def parse(cls, node, vessel) -> DiffractionInputs:
        db = load_for_vessel(node, vessel)
        if vessel.waves is None:
            raise ScenarioError(node.path, "diffraction needs incident waves: add environment.waves")
        forward_speed = node.read("forward_speed")
        node.finish()
        order = np.argsort(db.heading)
        beta = db.heading[order]
        if beta[0] < -1e-9 or beta[-1] < np.pi - 1e-6:
            raise ScenarioError(node.sub("database"), "the database needs headings covering 0 … 180 deg")
        return DiffractionInputs(vessel.waves, forward_speed, beta, db.omega, db.diffraction[:, order, :])

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        U = scope.scalar("forward_speed", self.inputs.forward_speed)
        psi = ctx.euler[2]
        grid = [self.inputs.omega, self.inputs.beta]
        interp = []
        for k in range(6):
            for part in (np.real, np.imag):
                values = part(self.inputs.table[:, :, k]).ravel(order="F")  # casadi: first grid dimension fastest
                interp.append(ca.interpolant(f"{scope.prefix}_dif{k}{part.__name__}", "linear", grid, values))
        F = ca.SX.zeros(6)
        w = self.inputs.waves
        for a, om, kk, gam, ph in zip(w.amplitude, w.omega, w.k, w.direction, w.phase):
            rel = ca.atan2(ca.sin(gam - psi), ca.cos(gam - psi))
            we = om - kk * U * ca.cos(gam - psi)
            we_c = ca.fmin(ca.fmax(we, self.inputs.omega[0]), self.inputs.omega[-1])
            b = ca.fabs(rel)
            theta = kk * (ctx.X[0] * np.cos(gam) + ctx.X[1] * np.sin(gam)) - om * ctx.t + ph
            c, s = ca.cos(theta), ca.sin(theta)
            for k in range(6):
                re = interp[2 * k](ca.vertcat(we_c, b))
                im = interp[2 * k + 1](ca.vertcat(we_c, b))
                sign = ca.if_else(rel < 0, MIRROR[k], 1.0)
                F[k] += sign * a * (re * c - im * s)
        T = ctx.origin_transform()
        tau = ca.mtimes(T.T, F)  # at the body origin -> at G
        return ForceResult(
            tau, {f"at_origin_{c}": (F[k], "N" if k < 3 else "N*m") for k, c in enumerate(FORCE_COMPONENTS)}
        )
