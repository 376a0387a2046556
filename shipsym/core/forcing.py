"""The forcing method (paper §2.3–2.6, Eqs. 9–31).

A subset of the degrees of freedom Xi = [x, y, z, phi, theta, psi] is prescribed. An extra force
tau_hat = T_tau_mu mu (Eq. 11) is added at G so that the second derivatives of the forced DOFs equal
the prescription; mu and the second derivatives of the free DOFs lambda solve the linear system of
Eq. 31. Eq. 27 (the link between Xi_ddot and V_u_dot) has two derivations here: the paper's closed
form (Lambda, sigma; Eqs. 12–26) and automatic differentiation of Xi(X_u); a test checks they agree.

Symbols: q_dot = 1/2 T_qw omega is the quaternion rate of the unit quaternion; Lambda_* are the
1x4 row vectors multiplying Q_ddot; sigma_* collect the velocity-quadratic terms.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..names import DOF_NAMES
from .kinematics import (
    EulerTrig,
    Sym,
    euler_trig,
    T_PG,
    T_qw,
    euler_angles,
    normalised,
    quaternion_rate,
    rotation_body_to_ned,
    rotation_body_to_ned_rate,
)

def T_qw_rate(q_dot: Sym) -> Sym:
    """Eq. 14 (text): T_qw_dot, the time derivative of T_qw."""
    return T_qw(q_dot)


def euler_rates(trig: EulerTrig, omega: Sym) -> Sym:
    """Eqs. 12, 17 and 21 solved for the rates: [phi_dot, theta_dot, psi_dot] from omega (z-y'-x'')."""
    p, q, r = omega[0], omega[1], omega[2]
    s = q * trig.s_phi + r * trig.c_phi
    return ca.vertcat(p + s * trig.tan_theta, q * trig.c_phi - r * trig.s_phi, s / trig.c_theta)


def Lambda_theta(q: Sym) -> Sym:
    """Eq. 13: Lambda_theta = [q_j, -q_k, q_r, -q_i]."""
    return ca.horzcat(q[2], -q[3], q[0], -q[1])


def Lambda_phi(q: Sym, trig: EulerTrig) -> Sym:
    """Eq. 18: Lambda_phi."""
    c, s = trig.c_phi, trig.s_phi
    return ca.horzcat(q[1] * c, q[0] * c + 2 * q[1] * s, q[3] * c + 2 * q[2] * s, q[2] * c)


def Lambda_psi(q: Sym, trig: EulerTrig) -> Sym:
    """Eq. 22: Lambda_psi."""
    c, s = trig.c_psi, trig.s_psi
    return ca.horzcat(q[3] * c, q[2] * c, q[1] * c + 2 * q[2] * s, q[0] * c + 2 * q[3] * s)


def sigma_theta(q: Sym, q_dot: Sym, omega: Sym, trig: EulerTrig, theta_dot: Sym) -> Sym:
    """Eq. 16: sigma_theta."""
    dr, di, dj, dk = q_dot[0], q_dot[1], q_dot[2], q_dot[3]
    return (
        -ca.mtimes(Lambda_theta(q), ca.mtimes(T_qw_rate(q_dot), omega))
        - 4 * (dr * dj - di * dk)
        - theta_dot**2 * trig.s_theta
    )


def _pitch_rate_term(q: Sym, q_dot: Sym) -> Sym:
    """Eq. 12, right-hand side over 2: (q_r q_j - q_i q_k)_dot = theta_dot cos(theta) / 2."""
    qr, qi, qj, qk = q[0], q[1], q[2], q[3]
    dr, di, dj, dk = q_dot[0], q_dot[1], q_dot[2], q_dot[3]
    return dr * qj + qr * dj - di * qk - qi * dk


def sigma_phi(q: Sym, q_dot: Sym, omega: Sym, trig: EulerTrig, phi_dot: Sym) -> Sym:
    """Eq. 20: sigma_phi."""
    qr, qi, qj, qk = q[0], q[1], q[2], q[3]
    dr, di, dj, dk = q_dot[0], q_dot[1], q_dot[2], q_dot[3]
    c, s = trig.c_phi, trig.s_phi
    return (
        -ca.mtimes(Lambda_phi(q, trig), ca.mtimes(T_qw_rate(q_dot), omega))
        - 4 * (dr * di + dj * dk) * c
        + 2 * (dr * qi + qr * di + dj * qk + qj * dk) * phi_dot * s
        - 4 * (di**2 + dj**2) * s
        - 4 * (qi * di + qj * dj) * phi_dot * c
        - 2 * phi_dot * trig.tan_theta * _pitch_rate_term(q, q_dot)
    )


def sigma_psi(q: Sym, q_dot: Sym, omega: Sym, trig: EulerTrig, psi_dot: Sym) -> Sym:
    """Eq. 24: sigma_psi."""
    qr, qi, qj, qk = q[0], q[1], q[2], q[3]
    dr, di, dj, dk = q_dot[0], q_dot[1], q_dot[2], q_dot[3]
    c, s = trig.c_psi, trig.s_psi
    return (
        -ca.mtimes(Lambda_psi(q, trig), ca.mtimes(T_qw_rate(q_dot), omega))
        - 4 * (di * dj + dr * dk) * c
        + 2 * (di * qj + qi * dj + dr * qk + qr * dk) * psi_dot * s
        - 4 * (dj**2 + dk**2) * s
        - 4 * (qj * dj + qk * dk) * psi_dot * c
        - 2 * psi_dot * trig.tan_theta * _pitch_rate_term(q, q_dot)
    )


def Lambda_matrix(q: Sym, trig: EulerTrig) -> Sym:
    """Eq. 25: Lambda = [0_3x3, [Lambda_phi; Lambda_theta; Lambda_psi] T_qw] (3x6)."""
    rows = ca.vertcat(Lambda_phi(q, trig), Lambda_theta(q), Lambda_psi(q, trig))
    return ca.horzcat(ca.SX.zeros(3, 3) if isinstance(q, ca.SX) else ca.MX.zeros(3, 3), ca.mtimes(rows, T_qw(q)))


def sigma_vector(q: Sym, omega: Sym, trig: EulerTrig) -> Sym:
    """Eq. 25: sigma = [sigma_phi, sigma_theta, sigma_psi]."""
    q_dot = quaternion_rate(q, omega)
    rates = euler_rates(trig, omega)
    return ca.vertcat(
        sigma_phi(q, q_dot, omega, trig, rates[0]),
        sigma_theta(q, q_dot, omega, trig, rates[1]),
        sigma_psi(q, q_dot, omega, trig, rates[2]),
    )


def dof_acceleration_terms_closed_form(q: Sym, V: Sym, r_G: Sym) -> tuple[Sym, Sym]:
    """Eq. 27 (closed form, via Eqs. 25–26): A_Lambda and B_sigma with Xi_ddot cos(theta) = A_Lambda V_dot + B_sigma.

    q must be a unit quaternion.
    """
    omega = V[3:6]
    trig = euler_trig(q)
    cos_theta = trig.c_theta
    R = rotation_body_to_ned(q)
    R_dot = rotation_body_to_ned_rate(q, quaternion_rate(q, omega))
    TPG = T_PG(r_G)
    A = ca.vertcat(ca.mtimes(R, TPG) * cos_theta, Lambda_matrix(q, trig))
    B = ca.vertcat(ca.mtimes(R_dot, ca.mtimes(TPG, V)) * cos_theta, -sigma_vector(q, omega, trig))
    return A, B


def dof_vector(X: Sym) -> Sym:
    """Xi(X_u) = [x, y, z, phi, theta, psi] (Eqs. 1–3 on the normalised quaternion)."""
    return ca.vertcat(X[0:3], euler_angles(normalised(X[3:7])))


def dof_acceleration_terms_autodiff(X: Sym, V: Sym, r_G: Sym) -> tuple[Sym, Sym]:
    """Eq. 27 by automatic differentiation: Xi_ddot = d/dt (dXi/dX f(X, V)), scaled by cos(theta).

    With Xi_dot = J(X) f(X, V) linear in V, Xi_ddot = d(J f)/dV V_dot + d(J f)/dX f, so
    A = cos(theta) d(J f)/dV and B = cos(theta) d(J f)/dX f. X and V must be symbols.
    """
    q = X[3:7]
    # as in the model: R from the normalised quaternion, q_dot = 1/2 T_qw(q) omega on the raw one
    f = ca.vertcat(ca.mtimes(rotation_body_to_ned(normalised(q)), ca.mtimes(T_PG(r_G), V)), quaternion_rate(q, V[3:6]))
    xi = dof_vector(X)
    xi_dot = ca.jtimes(xi, X, f)
    cos_theta = ca.cos(xi[4])
    A = ca.jacobian(xi_dot, V) * cos_theta
    B = ca.jtimes(xi_dot, X, f) * cos_theta
    return A, B


def dof_rates(q: Sym, V: Sym, r_G: Sym) -> Sym:
    """Eqs. 5 and 12: Xi_dot = [R_NED,b T_PG V_u, Euler-angle rates]."""
    return ca.vertcat(ca.mtimes(rotation_body_to_ned(q), ca.mtimes(T_PG(r_G), V)), euler_rates(euler_trig(q), V[3:6]))


@dataclass(frozen=True)
class ForcingLayout:
    """Which DOFs are forced (in DOF_NAMES order), giving T_Xi_lambda (Eq. 9)."""

    forced: tuple[int, ...]

    @property
    def free(self) -> tuple[int, ...]:
        return tuple(i for i in range(6) if i not in self.forced)

    @property
    def n(self) -> int:
        return len(self.forced)

    def T_Xi_lambda(self) -> np.ndarray:
        """Eq. 9: the 6 x (6 - n) selection of the free DOFs."""
        T = np.zeros((6, 6 - self.n))
        for col, dof in enumerate(self.free):
            T[dof, col] = 1.0
        return T

    def forced_selection(self) -> np.ndarray:
        """The 6 x n selection of the forced DOFs (Xi_hat = S Xi_forced)."""
        S = np.zeros((6, self.n))
        for col, dof in enumerate(self.forced):
            S[dof, col] = 1.0
        return S


def forcing_matrix(A_Lambda: Sym, M_T_inv: Sym, T_tau_mu: Sym, T_Xi_lambda: np.ndarray, cos_theta: Sym) -> Sym:
    """Eq. 31, left-hand matrix: A M_T^-1 [0 T_tau_mu] - cos(theta) [T_Xi_lambda 0]."""
    n_free = T_Xi_lambda.shape[1]
    n = T_tau_mu.shape[1]
    left = -cos_theta * ca.DM(T_Xi_lambda)
    right = ca.mtimes(A_Lambda, ca.mtimes(M_T_inv, T_tau_mu))
    if n_free == 0:
        return right
    if n == 0:
        return left
    return ca.horzcat(left, right)


def forcing_rhs(Xi_hat_ddot: Sym, cos_theta: Sym, A_Lambda: Sym, V_dot_free: Sym, B_sigma: Sym) -> Sym:
    """Eq. 31, right-hand side: Xi_hat_ddot cos(theta) - A V_dot - B."""
    return Xi_hat_ddot * cos_theta - ca.mtimes(A_Lambda, V_dot_free) - B_sigma


def solve_forcing(W: Sym, rhs: Sym, n_free: int) -> tuple[Sym, Sym]:
    """Eq. 31 solved as written: Y = [lambda_ddot; mu] (6x6 system)."""
    Y = ca.solve(W, rhs)
    return Y[:n_free], Y[n_free:]


def solve_forcing_reduced(
    A_Lambda: Sym, M_T_inv: Sym, T_tau_mu: Sym, rhs: Sym, layout: "ForcingLayout"
) -> Sym:
    """Eq. 31 solved for mu alone: exactly equivalent, as T_Xi_lambda only selects rows.

    The rows of the forced DOFs do not involve lambda_ddot, so
    (A M_T^-1 T_tau_mu)[forced, :] mu = rhs[forced] is an n x n system; lambda_ddot (not needed by
    the dynamics) would follow from the free rows. Its matrix is singular exactly when Eq. 31's is.
    """
    rows = list(layout.forced)
    W_forced = ca.mtimes(A_Lambda[rows, :], ca.mtimes(M_T_inv, T_tau_mu))
    return ca.solve(W_forced, rhs[rows])


#: Hadamard ratio of the Eq. 31 matrix below which the forcing is refused as singular
SINGULAR_RATIO = 1e-9


def hadamard_ratio(W: np.ndarray) -> np.ndarray:
    """|det W| / prod of column norms, in [0, 1]; 0 for a singular matrix, whatever the column scales."""
    norms = np.linalg.norm(W, axis=-2)
    return np.abs(np.linalg.det(W)) / np.maximum(np.prod(norms, axis=-1), 1e-300)


def diagnose_singular(W: np.ndarray, layout: ForcingLayout, column_labels: list[str], tol: float = 1e-8,
                      share: float = 0.1) -> str:
    """Name the forced DOFs that a (near-)singular Eq. 31 matrix cannot achieve, and the T_tau_mu columns that
    are wasted (those acting along a free DOF, or along the same direction as another column).

    From the SVD of W with unit columns: a left null vector's large components (at least `share` of its
    largest) are the unreachable forced DOFs; a right null vector's large components are the columns that
    combine to nothing on the forced DOFs; each such T_tau_mu column is said to act along the free DOF its
    own largest component points to.
    """
    Wn = W / np.maximum(np.linalg.norm(W, axis=0), 1e-300)
    U, s, Vt = np.linalg.svd(Wn)
    bad = [k for k in range(len(s)) if s[k] <= tol * max(s[0], 1e-300)] or [len(s) - 1]
    rows: set[int] = set()
    cols: set[int] = set()
    for k in bad:
        u, v = np.abs(U[:, k]), np.abs(Vt[k, :])
        rows |= {i for i in range(6) if u[i] >= share * u.max()}
        cols |= {j for j in range(W.shape[1]) if v[j] >= share * v.max()}
    n_free = 6 - layout.n
    unreachable = sorted((i for i in rows if i in layout.forced), key=lambda i: i) or sorted(rows)
    names = ", ".join(DOF_NAMES[i] for i in unreachable)
    parts = [f"the motion of forced DOF(s) {names} cannot be achieved" if len(unreachable) == 1 else
             f"the motions of forced DOF(s) {names} cannot all be achieved (the columns tie their accelerations)"]
    wasted = []
    for j in sorted(c for c in cols if c >= n_free):
        col = np.abs(Wn[:, j])
        along = int(np.argmax(col))
        where = (
            f"the free DOF {DOF_NAMES[along]}"
            if along in layout.free
            else f"{DOF_NAMES[along]}, which another column already drives"
        )
        wasted.append(f"{j - n_free + 1} ({column_labels[j - n_free]}) acts along {where}")
    if wasted:
        parts.append("T_tau_mu column " + "; column ".join(wasted))
    parts.append(f"smallest singular value {s[-1]:.3g}")
    return "; ".join(parts)
