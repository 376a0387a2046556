"""The manoeuvre indices, defined once: their names, units and labels, the turning circle's events and its
frame, the IMO MSC.137(76) limits, and the turning-circle indices of a run with their derivatives.

`turning_values` is the definition of the turning indices. It works on `Dual` numbers (values and their
derivatives with respect to some parameters): `manoeuvre_indices` of a result calls it with no derivatives,
the sensitivities with the forward-AD derivatives of the RK4 run, the uncertainty propagation's Monte Carlo
samples without; the batch integrator locates the same events (`TURNING_EVENTS`) in the same frame
(`along`, `across`) on its dense output instead of the output grid, the one difference (about 1e-4 Lpp).

Turning circle (from rudder execute, at midship, the body origin): advance (along the initial heading at 90 deg
of heading change), transfer (across it, at 90 deg) and tactical diameter (across, at 180 deg), in Lpp; times
from execute to 90 and 180 deg; the final speed over the approach speed. The rudder execute is the first output
with a nonzero command (the batch: the command's step time, the same when it is on the output grid). An event
is the first output interval whose heading change brackets the level, located by linear interpolation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError

#: the turning-circle indices, in the order every table of them uses
TURNING_INDICES: tuple[str, ...] = ("advance", "transfer", "tactical_diameter", "time_to_90", "time_to_180",
                                    "speed_ratio")
#: the zig-zag indices, in the order every table of them uses
ZIGZAG_INDICES: tuple[str, ...] = ("rudder_angle", "first_overshoot", "second_overshoot", "length_time")
#: the variables of a run the turning indices are taken from, in the order `turning_values` takes them
TRACK: tuple[str, ...] = ("x", "y", "psi", "u", "v")
#: the turning circle's events: the heading changes (rad) at which indices are taken
HEADING_CHANGE_90, HEADING_CHANGE_180 = np.pi / 2, np.pi
TURNING_EVENTS: tuple[float, ...] = (HEADING_CHANGE_90, HEADING_CHANGE_180)

#: the indices by identifier, with the label a report prints; lengths in Lpp, times in s, angles in deg
LABELS = {
    "advance": "advance / Lpp", "transfer": "transfer / Lpp", "tactical_diameter": "tactical diameter / Lpp",
    "time_to_90": "time to 90 deg [s]", "time_to_180": "time to 180 deg [s]",
    "speed_ratio": "final speed / approach speed",
    "rudder_angle": "rudder angle [deg]", "first_overshoot": "first overshoot [deg]",
    "second_overshoot": "second overshoot [deg]", "length_time": "L/V [s]",
}
#: the manoeuvre indices' units, by identifier (LABELS says what they are)
INDEX_UNITS = {"advance": "Lpp", "transfer": "Lpp", "tactical_diameter": "Lpp", "time_to_90": "s",
               "time_to_180": "s", "speed_ratio": "1", "rudder_angle": "deg", "first_overshoot": "deg",
               "second_overshoot": "deg", "length_time": "s"}
#: IMO MSC.137(76)'s turning-circle limits, in Lpp
TURNING_LIMITS = {"advance": 4.5, "tactical_diameter": 5.0}


def along(dx, dy, cos_psi0, sin_psi0):
    """The displacement (dx, dy) from execute along the heading at execute (numpy, CasADi or `Dual`)."""
    return dx * cos_psi0 + dy * sin_psi0


def across(dx, dy, cos_psi0, sin_psi0, sign):
    """The displacement across the heading at execute, positive to the side of the turn (`sign` +1 starboard)."""
    return (dy * cos_psi0 - dx * sin_psi0) * sign


def zigzag_limits(angle: float, length_time: float) -> dict[str, float]:
    """IMO MSC.137(76)'s overshoot limits (deg) of a 10°/10° or 20°/20° zig-zag, by L/V (s); none for others."""
    LV = length_time
    if abs(angle - 10) < 0.5:
        return {"first_overshoot": 10.0 if LV < 10 else (20.0 if LV >= 30 else 5 + 0.5 * LV),
                "second_overshoot": 25.0 if LV < 10 else (40.0 if LV >= 30 else 17.5 + 0.75 * LV)}
    if abs(angle - 20) < 0.5:
        return {"first_overshoot": 25.0}
    return {}


@dataclass(frozen=True)
class Dual:
    """Values and their derivatives with respect to parameters theta (the last axis of `grad`; width 0: none)."""

    value: np.ndarray
    grad: np.ndarray

    @classmethod
    def constant(cls, values) -> "Dual":
        """Values without derivatives."""
        values = np.asarray(values, float)
        return cls(values, np.zeros(values.shape + (0,)))

    def __getitem__(self, k) -> "Dual":
        return Dual(self.value[k], self.grad[k])

    def __sub__(self, other: "Dual") -> "Dual":
        return Dual(self.value - other.value, self.grad - other.grad)

    def __add__(self, other: "Dual") -> "Dual":
        return Dual(self.value + other.value, self.grad + other.grad)

    def __mul__(self, other: "Dual | float") -> "Dual":
        if not isinstance(other, Dual):
            return Dual(other * self.value, other * self.grad)
        value = self.value * other.value
        return Dual(value, self.grad * np.asarray(other.value)[..., None] + np.asarray(self.value)[..., None]
                    * other.grad)

    def broadcast_to(self, shape: tuple[int, ...]) -> "Dual":
        """This value (a scalar) repeated to `shape`, with its derivatives."""
        return Dual(np.broadcast_to(self.value, shape), np.broadcast_to(self.grad, shape + self.grad.shape[-1:]))


def cos_sin(angle: Dual) -> tuple[Dual, Dual]:
    c, s = np.cos(angle.value), np.sin(angle.value)
    return Dual(c, -s[..., None] * angle.grad), Dual(s, c[..., None] * angle.grad)


def crossing(t: np.ndarray, f: Dual, level: float) -> tuple[int, Dual]:
    """The first output interval [t_i, t_{i+1}] in which f passes `level`: i and the weight w (a Dual) of the
    linear interpolation, with its implicit-function derivative,
    w = (L - f_i) / (f_{i+1} - f_i), dw = -(df_i (f_{i+1} - f_i) + (L - f_i) (df_{i+1} - df_i)) / (f_{i+1} - f_i)^2.
    """
    idx = np.nonzero((f.value[:-1] - level) * (f.value[1:] - level) <= 0)[0]
    if len(idx) == 0:
        raise AnalysisError(f"the heading does not change by {np.degrees(level):g} deg: not a complete turning "
                            "circle")
    i = int(idx[0])
    df = f.value[i + 1] - f.value[i]
    if df == 0:  # f is at the level over the whole interval: its start
        return i, Dual(np.asarray(0.0), np.zeros_like(f.grad[i]))
    w = (level - f.value[i]) / df
    dw = (-f.grad[i] * df - (level - f.value[i]) * (f.grad[i + 1] - f.grad[i])) / df**2
    return i, Dual(np.asarray(w), dw)


def at_event(g: Dual, i: int, w: Dual) -> Dual:
    """g at the event between outputs i and i + 1 (linear interpolation, as the indices are defined)."""
    step = g[i + 1] - g[i]
    return Dual(g.value[i] + w.value * step.value, g.grad[i] + w.grad * step.value + w.value * step.grad)


def norm2(a: Dual, b: Dual) -> Dual:
    r = np.hypot(a.value, b.value)
    return Dual(r, (a.value[..., None] * a.grad + b.value[..., None] * b.grad) / r[..., None])


def ratio(a: Dual, b: Dual) -> Dual:
    """a / b of two scalars."""
    return Dual(np.asarray(a.value / b.value), a.grad / b.value - a.value * b.grad / b.value**2)


def execute_index(command: np.ndarray) -> int:
    """The rudder execute: the first output whose rudder command is nonzero."""
    return int(np.argmax(np.abs(command) > 1e-9))


def turning_values(t: np.ndarray, x: Dual, y: Dual, psi: Dual, u: Dual, v: Dual, command: np.ndarray,
                   lpp: float) -> dict[str, Dual]:
    """The turning-circle indices `TURNING_INDICES` of a run on its output grid t (advance, transfer, tactical
    diameter in Lpp, times to 90 and 180 deg, speed ratio), each with its derivatives: the definition."""
    i0 = execute_index(command)
    sign = float(np.sign(command[i0]) or 1.0)
    psi = Dual(np.unwrap(psi.value), psi.grad)  # the 2 pi jumps are constants: no derivative
    shape = x.value.shape
    c, s = (q.broadcast_to(shape) for q in cos_sin(psi[i0]))
    dx, dy = x - x[i0].broadcast_to(shape), y - y[i0].broadcast_to(shape)
    along_ = along(dx, dy, c, s)
    across_ = across(dx, dy, c, s, sign)
    dpsi = (psi - psi[i0].broadcast_to(shape)) * sign
    events = {}
    for level in TURNING_EVENTS:
        i, w = crossing(t[i0:], dpsi[i0:], level)
        events[level] = (i + i0, w)
    (i90, w90), (i180, w180) = events[HEADING_CHANGE_90], events[HEADING_CHANGE_180]

    def time_from_execute(i: int, w: Dual) -> Dual:
        h = t[i + 1] - t[i]
        return Dual(np.asarray(t[i] - t[i0] + w.value * h), w.grad * h)

    speed = norm2(u, v)
    return {
        "advance": at_event(along_, i90, w90) * (1 / lpp),
        "transfer": at_event(across_, i90, w90) * (1 / lpp),
        "tactical_diameter": at_event(across_, i180, w180) * (1 / lpp),
        "time_to_90": time_from_execute(i90, w90),
        "time_to_180": time_from_execute(i180, w180),
        "speed_ratio": ratio(speed[-1], speed[i0]),
    }
