"""Airy (linear) waves: regular, or irregular from a discretised spectrum with directional spreading.

Each component i has amplitude a_i, frequency omega_i, wave number k_i (omega^2 = g k tanh(k h); deep
water k = omega^2 / g), propagation direction gamma_i (NED, the direction it travels towards: 0 = towards
North, as the paper's gamma) and phase phi_i. With theta_i = k_i (x cos gamma_i + y sin gamma_i) - omega_i t + phi_i,
at a NED point (x, y, z), z positive down (below the mean free surface):

    elevation      eta = sum a_i cos(theta_i)                          (positive up)
    dyn. pressure  p_d = sum rho g a_i f_p(k_i, z) cos(theta_i),   f_p = cosh(k (h - z)) / cosh(k h)  (e^{-k z} deep)
    velocity       horizontal along gamma_i: omega a_i f_u cos(theta_i),  f_u = cosh(k (h - z)) / sinh(k h)
                   vertical (down positive): -omega a_i f_w sin(theta_i), f_w = sinh(k (h - z)) / sinh(k h)

Functions take numbers, numpy arrays or CasADi symbols for the point and time (the components are
numbers), so the same code serves the symbolic force models. Spectra: Pierson-Moskowitz and JONSWAP
(with the DNV normalisation 1 - 0.287 ln gamma); spreading cos^(2s); random frequencies within equal bins
and random phases from a seeded generator (reproducible).
"""
from __future__ import annotations

from dataclasses import dataclass
from math import gamma as gamma_fn

import casadi as ca
import numpy as np

G = 9.81


def wave_number(omega: np.ndarray, depth: float = np.inf, g: float = G) -> np.ndarray:
    """k from the dispersion relation omega^2 = g k tanh(k h) (Newton; deep water k = omega^2 / g)."""
    omega = np.asarray(omega, dtype=float)
    k = omega**2 / g
    if np.isinf(depth):
        return k
    k = np.maximum(k, omega / np.sqrt(g * depth))  # shallow-water start: Newton converges from above
    for _ in range(50):
        f = g * k * np.tanh(k * depth) - omega**2
        df = g * np.tanh(k * depth) + g * k * depth / np.cosh(k * depth) ** 2
        step = f / df
        k = k - step
        if np.max(np.abs(step) / k) < 1e-14:
            break
    return k


def pierson_moskowitz(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectrum S(omega) [m^2 s] of significant height hs and peak period tp."""
    wp = 2 * np.pi / tp
    omega = np.asarray(omega, dtype=float)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = 5 / 16 * hs**2 * wp**4 * omega**-5 * np.exp(-1.25 * (wp / omega) ** 4)
    return np.where(omega > 0, s, 0.0)


def jonswap(omega: np.ndarray, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """JONSWAP spectrum (DNV-RP-C205 form).

    S(omega) = (1 - 0.287 ln gamma) S_PM gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2))."""
    wp = 2 * np.pi / tp
    omega = np.asarray(omega, dtype=float)
    sigma = np.where(omega <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-((omega - wp) ** 2) / (2 * sigma**2 * wp**2))
    return (1 - 0.287 * np.log(gamma)) * pierson_moskowitz(omega, hs, tp) * peak


def spreading(theta: np.ndarray, s: float) -> np.ndarray:
    """cos^(2s) directional spreading about 0, normalised to unit integral over (-pi/2, pi/2)."""
    theta = np.asarray(theta, dtype=float)
    c = gamma_fn(s + 1) / (np.sqrt(np.pi) * gamma_fn(s + 0.5))
    return np.where(np.abs(theta) < np.pi / 2, c * np.cos(theta) ** (2 * s), 0.0)


@dataclass
class Waves:
    """A sum of Airy components (arrays of equal length), in water of `depth` (np.inf: deep)."""

    amplitude: np.ndarray
    omega: np.ndarray
    direction: np.ndarray
    phase: np.ndarray
    depth: float = np.inf
    g: float = G

    def __post_init__(self) -> None:
        self.amplitude, self.omega, self.direction, self.phase = (
            np.atleast_1d(np.asarray(v, dtype=float)) for v in (self.amplitude, self.omega, self.direction, self.phase))
        self.k = wave_number(self.omega, self.depth, self.g)

    @classmethod
    def regular(cls, height: float, period: float, direction: float, phase: float = 0.0, depth: float = np.inf,
                g: float = G) -> "Waves":
        return cls([height / 2], [2 * np.pi / period], [direction], [phase], depth, g)

    @classmethod
    def irregular(cls, spectrum: str, hs: float, tp: float, direction: float, *, gamma: float = 3.3,
                  n_frequencies: int = 50, omega_range: tuple[float, float] | None = None,
                  spreading_s: float | None = None, n_directions: int = 1, seed: int = 0, depth: float = np.inf,
                  g: float = G) -> "Waves":
        """Components of a discretised spectrum: equal frequency bins, one random frequency per bin."""
        rng = np.random.default_rng(seed)
        wp = 2 * np.pi / tp
        lo, hi = omega_range if omega_range else (0.3 * wp, 4.0 * wp)
        edges = np.linspace(lo, hi, n_frequencies + 1)
        dw = np.diff(edges)
        w = edges[:-1] + rng.uniform(0, 1, n_frequencies) * dw
        S = jonswap(w, hs, tp, gamma) if spectrum == "jonswap" else pierson_moskowitz(w, hs, tp)
        if spreading_s is None or n_directions <= 1:
            dirs, weights = np.array([direction]), np.array([1.0])
        else:
            th = np.linspace(-np.pi / 2, np.pi / 2, n_directions + 2)[1:-1]
            dth = th[1] - th[0]
            weights = spreading(th, spreading_s) * dth
            weights /= weights.sum()
            dirs = direction + th
        a = np.sqrt(2 * S[:, None] * dw[:, None] * weights[None, :]).ravel()
        omega = np.repeat(w, len(dirs))
        gam = np.tile(dirs, n_frequencies)
        phase = rng.uniform(0, 2 * np.pi, a.size)
        return cls(a, omega, gam, phase, depth, g)

    @property
    def hs_of_components(self) -> float:
        """4 sqrt(m0) with m0 = sum a_i^2 / 2."""
        return float(4 * np.sqrt(np.sum(self.amplitude**2) / 2))

    def _theta(self, x, y, t):
        theta = []
        for a, w, k, gam, ph in zip(self.amplitude, self.omega, self.k, self.direction, self.phase):
            theta.append(k * (x * np.cos(gam) + y * np.sin(gam)) - w * t + ph)
        return theta

    @staticmethod
    def _lib(*args):
        return ca if any(isinstance(a, (ca.SX, ca.MX)) for a in args) else np

    def _depth_factors(self, k, z, lib):
        if np.isinf(self.depth):
            e = lib.exp(-k * z)
            return e, e, e
        h = self.depth
        return (lib.cosh(k * (h - z)) / np.cosh(k * h), lib.cosh(k * (h - z)) / np.sinh(k * h),
                lib.sinh(k * (h - z)) / np.sinh(k * h))

    def elevation(self, x, y, t):
        """eta(x, y, t), positive up [m]."""
        lib = self._lib(x, y, t)
        return sum(a * lib.cos(th) for a, th in zip(self.amplitude, self._theta(x, y, t)))

    def dynamic_pressure(self, x, y, z, t, rho: float = 1025.0):
        """Linear incident-wave dynamic pressure at depth z (positive down) [Pa]."""
        lib = self._lib(x, y, z, t)
        out = 0
        for a, k, th in zip(self.amplitude, self.k, self._theta(x, y, t)):
            fp, _, _ = self._depth_factors(k, z, lib)
            out = out + rho * self.g * a * fp * lib.cos(th)
        return out

    def velocity(self, x, y, z, t):
        """Orbital velocity (north, east, down) [m/s] at depth z (positive down)."""
        lib = self._lib(x, y, z, t)
        vn = ve = vd = 0
        for a, w, k, gam, th in zip(self.amplitude, self.omega, self.k, self.direction, self._theta(x, y, t)):
            _, fu, fw = self._depth_factors(k, z, lib)
            uh = w * a * fu * lib.cos(th)
            vn, ve = vn + uh * np.cos(gam), ve + uh * np.sin(gam)
            vd = vd - w * a * fw * lib.sin(th)
        return vn, ve, vd

    def encounter_frequency(self, velocity_north: float, velocity_east: float) -> np.ndarray:
        """omega_e,i = omega_i - k_i (U_N cos gamma_i + U_E sin gamma_i) (paper §3.1)."""
        return self.omega - self.k * (velocity_north * np.cos(self.direction) + velocity_east * np.sin(self.direction))
