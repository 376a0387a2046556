"""A plain-numpy reference of the same equations, for cross-checks and the benchmark.

Written independently of the CasADi model: explicit loops-free numpy, the paper's 6x6 Eq. 31 solved
with numpy.linalg, Euler rates from the standard z-y'-x'' kinematics. It covers the core models
(gravity, linear hydrostatics, linear damping, constant force) and the forcing method.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.model import quaternion_gain
from ..scenario.spec import Scenario

#: this ship's own layout of the state s = [x y z | qr qi qj qk | u v w p q r] (it does not ask the model's)
POSE = slice(0, 7)  #: position and attitude quaternion
ATTITUDE = slice(3, 7)  #: the quaternion, in s and in the pose alike
VELOCITY = slice(7, 13)  #: u v w of G and p q r, body axes


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def _rotation(q: np.ndarray) -> np.ndarray:
    r, i, j, k = q
    return np.array([
        [r * r + i * i - j * j - k * k, 2 * (i * j - r * k), 2 * (i * k + r * j)],
        [2 * (i * j + r * k), r * r - i * i + j * j - k * k, 2 * (j * k - r * i)],
        [2 * (i * k - r * j), 2 * (j * k + r * i), r * r - i * i - j * j + k * k],
    ])


def _T_qw(q: np.ndarray) -> np.ndarray:
    r, i, j, k = q
    return np.array([[-i, -j, -k], [r, -k, j], [k, r, -i], [-j, i, r]])


def _T_PG(rg: np.ndarray) -> np.ndarray:
    x, y, z = rg
    return np.array([[1, 0, 0, 0, -z, y], [0, 1, 0, z, 0, -x], [0, 0, 1, -y, x, 0]], dtype=float)


def _euler(q: np.ndarray) -> np.ndarray:
    r, i, j, k = q
    return np.array([
        np.arctan2(2 * (r * i + j * k), 1 - 2 * (i * i + j * j)),
        np.arcsin(np.clip(2 * (r * j - i * k), -1, 1)),
        np.arctan2(2 * (i * j + r * k), 1 - 2 * (j * j + k * k)),
    ])


@dataclass
class NumpyShip:
    """The reference right-hand side for one scenario (core force models only)."""

    scenario: Scenario

    def __post_init__(self) -> None:
        sc = self.scenario
        v = sc.vessel
        self.m, self.rg, self.I = v.mass, v.cog, v.inertia
        M = np.zeros((6, 6))
        M[:3, :3] = v.mass * np.eye(3)
        M[3:, 3:] = v.inertia
        self.M_T = M + v.added_mass
        self.M_T_inv = np.linalg.inv(self.M_T)  # constant: inverted once, as the compiled model does
        self.rho, self.g = sc.environment.rho, sc.environment.g
        self.k_q = quaternion_gain(sc.simulation.quaternion_gain, sc.simulation.solver == "rk4")

    def forces(self, t: float, X: np.ndarray, V: np.ndarray) -> np.ndarray:
        q = X[ATTITUDE] / np.linalg.norm(X[ATTITUDE])
        R = _rotation(q)
        phi, theta, psi = _euler(q)
        tau = np.zeros(6)
        for model in self.scenario.forces:
            kind = model.kind
            if kind == "gravity":
                tau[:3] += R.T @ np.array([0, 0, self.m * self.g])
            elif kind == "linear_damping":
                tau -= model.inputs.B @ V
            elif kind == "quadratic_damping":
                tau -= model.inputs.B @ (np.abs(V) * V)
            elif kind == "linear_hydrostatics":
                vol = self.m / self.rho if model.inputs.volume is None else model.inputs.volume
                if model.inputs.K is not None:
                    K = model.inputs.K
                else:
                    awp, gmt, gml, xf = model.inputs.waterplane
                    rg = self.rho * self.g
                    K = np.zeros((6, 6))
                    K[2, 2] = rg * awp
                    K[2, 4] = K[4, 2] = -rg * awp * xf
                    K[3, 3] = rg * vol * gmt
                    K[4, 4] = rg * vol * gml + rg * awp * xf**2
                P = np.array(model.inputs.reference)
                zP = X[2] + (R @ P)[2]
                f = -K[:, 2:5] @ np.array(
                    [zP - model.inputs.z_eq, phi - model.inputs.phi_eq, theta - model.inputs.theta_eq]
                )
                c, s = np.cos(psi), np.sin(psi)
                Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
                F = R.T @ f[:3]
                tau[:3] += F + R.T @ np.array([0, 0, -self.rho * self.g * vol])
                tau[3:] += np.cross(P - self.rg, F) + R.T @ (Rz @ f[3:])
            elif kind == "constant_force":
                F = np.array(model.inputs.force)
                F = R.T @ F if model.inputs.frame == "ned" else F
                tau[:3] += F
                tau[3:] += np.cross(np.array(model.inputs.point) - self.rg, F) + np.array(model.inputs.moment)
            else:
                raise NotImplementedError(f"no numpy reference for force model {kind!r}")
        return tau

    def _xi_terms(self, q: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A, B with Xi_ddot = A V_dot + B (Euler-rate kinematics differentiated by hand)."""
        w = V[3:]
        R = _rotation(q)
        TPG = _T_PG(self.rg)
        phi, theta, _ = _euler(q)
        sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
        E = np.array([[1, sf * st / ct, cf * st / ct], [0, cf, -sf], [0, sf / ct, cf / ct]])
        rates = E @ w
        dphi, dth = rates[0], rates[1]
        # dE/dt through phi and theta
        dE = (np.array([[0, cf * st / ct, -sf * st / ct], [0, -sf, -cf], [0, cf / ct, -sf / ct]]) * dphi
              + np.array([[0, sf / ct**2, cf / ct**2], [0, 0, 0], [0, sf * st / ct**2, cf * st / ct**2]]) * dth)
        A = np.zeros((6, 6))
        A[:3] = R @ TPG
        A[3:, 3:] = E
        B = np.concatenate([R @ _skew(w) @ TPG @ V, dE @ w])
        return A, B

    def rhs(self, t: float, s: np.ndarray, prescribed=None) -> np.ndarray:
        """s_dot; `prescribed(t)` -> (forced indices, Xi_hat_ddot) and `T_tau_mu` switch on the forcing."""
        X, V = s[POSE], s[VELOCITY]
        q = X[ATTITUDE] / np.linalg.norm(X[ATTITUDE])
        w = V[3:]
        fict = np.concatenate([-self.m * np.cross(w, V[:3]), -np.cross(w, self.I @ w)])
        V_dot = self.M_T_inv @ (self.forces(t, X, V) + fict)
        fc = self.scenario.forcing
        if fc is not None and prescribed is not None:
            forced, xi_dd = prescribed(t)
            A, B = self._xi_terms(q, V)
            free = [i for i in range(6) if i not in forced]
            T_xl = np.eye(6)[:, free]
            W = np.hstack([-T_xl, A @ self.M_T_inv @ fc.T_tau_mu])  # Eq. 31 divided by cos(theta)
            target = np.zeros(6)
            target[list(forced)] = xi_dd
            Y = np.linalg.solve(W, target - A @ V_dot - B)
            V_dot = V_dot + self.M_T_inv @ (fc.T_tau_mu @ Y[len(free):])
        q_raw = X[ATTITUDE]
        q_dot = 0.5 * _T_qw(q_raw) @ w + self.k_q * (1 - q_raw @ q_raw) * q_raw
        return np.concatenate([_rotation(q) @ _T_PG(self.rg) @ V, q_dot, V_dot])
