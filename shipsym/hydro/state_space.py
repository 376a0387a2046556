"""Radiation forces from a hydrodynamic database (paper Eqs. 32, 34, 35, zero-speed part).

tau_rad = -A_inf V_dot - integral_0^inf K(tau) V(t - tau) d tau,
K(t) = 2/pi integral_0^inf B(omega) cos(omega t) d omega

A_inf goes into M_T. The memory term has two implementations:
(a) direct convolution over the velocity history (`convolution_force`, a numpy reference), and
(b) a state-space approximation per DOF pair: the transfer function H(s) of K, with
    H(i omega) = B(omega) + i omega (A(omega) - A_inf), is fitted by a rational function of order n
    (Sanathanan-Koerner iterations, stable poles, H(0) = 0), realised in controllable canonical form;
    its states live in the symbolic model, so it compiles and serves the optimal-control layer. The fit is
    reported by R^2 on A and B over the computed band.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .hydrodb import HydroDB


def retardation_function(db: HydroDB, t: np.ndarray) -> np.ndarray:
    """Eq. 35 (zero speed): K(t) [n_t x 6 x 6] by trapezoidal cosine transform of B over the database band
    (B taken to 0 at omega = 0), on a grid 20 times finer than the database's (B interpolated linearly), so
    that the transform's aliasing period 2 pi / d omega lies far beyond the memory used."""
    w0 = np.concatenate([[0.0], db.omega])
    B0 = np.concatenate([np.zeros((1, 6, 6)), db.damping])
    w = np.linspace(0.0, w0[-1], 20 * len(w0))
    B = np.stack([np.stack([np.interp(w, w0, B0[:, i, j]) for j in range(6)], -1) for i in range(6)], -2)
    c = np.cos(np.outer(t, w))  # n_t x n_w
    dw = np.diff(w)
    weights = np.zeros_like(w)
    weights[:-1] += dw / 2
    weights[1:] += dw / 2
    return 2 / np.pi * np.einsum("tw,wij->tij", c * weights, B)


def convolution_force(K: np.ndarray, dt: float, velocity: np.ndarray) -> np.ndarray:
    """(a): memory force -integral K(tau) v(t - tau) d tau on a uniform grid (trapezoid), v: n_t x 6."""
    n = len(velocity)
    F = np.zeros_like(velocity)
    for k in range(n):
        m = min(k + 1, len(K))
        v_hist = velocity[k::-1][:m]  # v(t_k - tau_j)
        w = np.full(m, dt)
        w[0] = w[-1] = dt / 2 if m > 1 else 0.0
        F[k] = -np.einsum("j,jab,jb->a", w, K[:m], v_hist)
    return F


@dataclass
class StateSpace:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    r2_added_mass: float
    r2_damping: float

    def response(self, omega: np.ndarray) -> np.ndarray:
        n = len(self.A)
        return np.array([self.C @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B) for w in omega]).ravel()


def _r2(y: np.ndarray, yhat: np.ndarray) -> float:
    ss = np.sum((y - y.mean()) ** 2)
    return float(1 - np.sum((y - yhat) ** 2) / ss) if ss > 0 else 1.0


def fit_state_space(omega: np.ndarray, A: np.ndarray, B: np.ndarray, A_inf: float, order: int = 4,
                    iterations: int = 30) -> StateSpace:
    """A stable rational fit H(s) = (b_{n-1} s^{n-1} + ... + b_1 s) / (s^n + ... + a_0) of one DOF pair."""
    H = B + 1j * omega * (A - A_inf)
    s = 1j * omega
    scale = np.max(np.abs(H)) or 1.0
    Hn = H / scale
    n = order
    weight = np.ones_like(omega)
    a = np.zeros(n)
    for _ in range(iterations):
        # P(s) - H Q(s) = H s^n, unknowns b_1..b_{n-1} (b_0 = 0: H(0) = 0) and a_0..a_{n-1}
        cols = [s**k for k in range(1, n)] + [-Hn * s**k for k in range(n)]
        M = np.column_stack(cols) / weight[:, None]
        rhs = Hn * s**n / weight
        MM = np.vstack([M.real, M.imag])
        rr = np.concatenate([rhs.real, rhs.imag])
        x, *_ = np.linalg.lstsq(MM, rr, rcond=None)
        b = np.concatenate([[0.0], x[: n - 1]])
        a = x[n - 1:]
        roots = np.roots(np.concatenate([[1.0], a[::-1]]))
        roots = np.where(roots.real > 0, -roots.real + 1j * roots.imag, roots)  # stable poles only
        a = np.real(np.poly(roots))[1:][::-1]
        Q = s**n + sum(a[k] * s**k for k in range(n))
        weight = np.abs(Q)
    # with the poles fixed, refit the numerator by plain least squares
    Q = s**n + sum(a[k] * s**k for k in range(n))
    cols = np.column_stack([s**k / Q for k in range(1, n)])
    x, *_ = np.linalg.lstsq(np.vstack([cols.real, cols.imag]), np.concatenate([Hn.real, Hn.imag]), rcond=None)
    b = np.concatenate([[0.0], x]) * scale
    # controllable canonical form: x_dot = Ac x + e_n u, y = c x
    Ac = np.zeros((n, n))
    Ac[:-1, 1:] = np.eye(n - 1)
    Ac[-1, :] = -a
    Bc = np.zeros((n, 1))
    Bc[-1, 0] = 1.0
    Cc = b[None, :n]
    ss = StateSpace(Ac, Bc, Cc, 0.0, 0.0)
    Hfit = ss.response(omega)
    ss.r2_damping = _r2(B, Hfit.real)
    ss.r2_added_mass = _r2(A, A_inf + Hfit.imag / omega)
    return ss
