"""Standard manoeuvre indices from a run, and the IMO MSC.137(76) criteria.

Turning circle (from rudder execute, measured at midship = the body origin): advance (along the initial
heading at 90 deg heading change), transfer (across it, at 90 deg) and tactical diameter (across, at
180 deg), in Lpp. Zig-zag: first and second overshoot angles (heading beyond the switching heading
after the first and second rudder reversals).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..errors import AnalysisError
from ..names import force_of_kind, output_name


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


@dataclass
class Indices:
    """Manoeuvre indices by identifier (`LABELS`): turning circle `advance`, `transfer`, `tactical_diameter`
    (in Lpp, at midship from rudder execute), `time_to_90`, `time_to_180` (s), `speed_ratio` (final over
    approach speed); zig-zag `rudder_angle`, `first_overshoot`, `second_overshoot` (deg), `length_time` (L/V,
    s). `criteria`: identifier -> (value, IMO MSC.137(76) limit, passed)."""

    kind: str
    values: dict[str, float]
    criteria: dict[str, tuple[float, float, bool]]  #: name -> (value, limit, passed)

    def __getitem__(self, name: str) -> float:
        try:
            return self.values[name]
        except KeyError:
            raise AnalysisError(f"no index {name!r} for a {self.kind}; it has {', '.join(self.values)}") from None

    def report(self) -> str:
        lines = [f"{self.kind} manoeuvre"]
        for k, v in self.values.items():
            lines.append(f"  {LABELS[k]:<28} {v:10.3f}")
        if self.criteria:
            lines.append("  IMO MSC.137(76):")
            for k, (v, lim, ok) in self.criteria.items():
                name = LABELS[k].split(" [")[0] + (f" ({self.kind.split()[0]})" if "zig-zag" in self.kind else "")
                lines.append(f"    {name:<26} {v:8.2f} <= {lim:6.2f}  {'pass' if ok else 'FAIL'}")
        return "\n".join(lines)


def _crossing(t: np.ndarray, f: np.ndarray, level: float) -> float | None:
    idx = np.nonzero((f[:-1] - level) * (f[1:] - level) <= 0)[0]
    if len(idx) == 0:
        return None
    i = idx[0]
    w = (level - f[i]) / (f[i + 1] - f[i]) if f[i + 1] != f[i] else 0.0
    return t[i] + w * (t[i + 1] - t[i])


def turning_indices(ds: xr.Dataset, lpp: float, rudder: str = "rudder") -> Indices:
    t = ds["time"].values
    cmd = ds[output_name(rudder, "delta_command")].values
    i0 = int(np.argmax(np.abs(cmd) > 1e-9))
    sign = np.sign(cmd[i0]) or 1.0
    psi = np.unwrap(ds["psi"].values)
    x, y = ds["x"].values, ds["y"].values
    psi0 = psi[i0]
    c, s = np.cos(psi0), np.sin(psi0)
    along = (x - x[i0]) * c + (y - y[i0]) * s
    across = sign * (-(x - x[i0]) * s + (y - y[i0]) * c)
    dpsi = sign * (psi - psi0)
    values: dict[str, float] = {}
    t90, t180 = _crossing(t[i0:], dpsi[i0:], np.pi / 2), _crossing(t[i0:], dpsi[i0:], np.pi)
    if t90 is None or t180 is None:
        raise AnalysisError("the heading does not change by 180 deg: not a complete turning circle")
    values["advance"] = float(np.interp(t90, t, along)) / lpp
    values["transfer"] = float(np.interp(t90, t, across)) / lpp
    values["tactical_diameter"] = float(np.interp(t180, t, across)) / lpp
    values["time_to_90"] = t90 - t[i0]
    values["time_to_180"] = t180 - t[i0]
    u, v = ds["u"].values[-1], ds["v"].values[-1]
    values["speed_ratio"] = float(np.hypot(u, v) / np.hypot(ds["u"].values[i0], ds["v"].values[i0]))
    criteria = {  # IMO MSC.137(76): advance <= 4.5 L, tactical diameter <= 5 L
        "advance": (values["advance"], 4.5, values["advance"] <= 4.5),
        "tactical_diameter": (values["tactical_diameter"], 5.0, values["tactical_diameter"] <= 5.0),
    }
    return Indices("turning circle", values, criteria)


def zigzag_indices(ds: xr.Dataset, lpp: float, rudder: str = "rudder") -> Indices:
    cmd = ds[output_name(rudder, "delta_command")].values
    psi = np.degrees(np.unwrap(ds["psi"].values))
    i0 = int(np.argmax(np.abs(cmd) > 1e-9))
    psi = psi - psi[i0]
    angle = np.degrees(np.abs(cmd[i0]))
    sgn = np.sign(cmd)
    switches = [i for i in range(i0 + 1, len(cmd)) if sgn[i] != sgn[i - 1] and sgn[i] != 0]
    if len(switches) < 3:
        raise AnalysisError("fewer than three rudder reversals: run the zig-zag longer")
    first = np.max(sgn[i0] * psi[switches[0]:switches[1]]) - angle_switch(ds, angle)
    second = np.max(-sgn[i0] * psi[switches[1]:switches[2]]) - angle_switch(ds, angle)
    U0 = float(np.hypot(ds["u"].values[i0], ds["v"].values[i0]))
    LV = lpp / U0
    values = {"rudder_angle": angle, "first_overshoot": float(first), "second_overshoot": float(second),
              "length_time": LV}
    criteria = {name: (float(values[name]), limit, values[name] <= limit)
                for name, limit in zigzag_limits(angle, LV).items()}
    return Indices(f"{angle:g}/{angle:g} zig-zag", values, criteria)


def zigzag_limits(angle: float, length_time: float) -> dict[str, float]:
    """IMO MSC.137(76)'s overshoot limits (deg) of a 10°/10° or 20°/20° zig-zag, by L/V (s); none for others."""
    LV = length_time
    if abs(angle - 10) < 0.5:
        return {"first_overshoot": 10.0 if LV < 10 else (20.0 if LV >= 30 else 5 + 0.5 * LV),
                "second_overshoot": 25.0 if LV < 10 else (40.0 if LV >= 30 else 17.5 + 0.75 * LV)}
    if abs(angle - 20) < 0.5:
        return {"first_overshoot": 25.0}
    return {}


def angle_switch(ds: xr.Dataset, default: float) -> float:
    """The switching heading change of a zig-zag [deg] (from the scenario attributes, else = rudder angle)."""
    return float(ds.attrs.get("zigzag_heading_deg", default))


def indices(ds) -> Indices:
    """Turning-circle or zig-zag indices of a run, with the IMO MSC.137(76) criteria.

    Parameters
    ----------
    ds : SimulationResult, xarray.Dataset or path
        A run (or its Dataset, or its results file) of a turning circle or a zig-zag, with a rudder.

    Returns
    -------
    Indices
        By identifier: ``advance``, ``transfer``, ``tactical_diameter`` (in Lpp), ``time_to_90``,
        ``time_to_180`` (s), ``speed_ratio``; zig-zag ``rudder_angle``, ``first_overshoot``,
        ``second_overshoot`` (deg), ``length_time`` (s); ``criteria`` the IMO limits and verdicts.
    """
    if hasattr(ds, "to_dataset") and not isinstance(ds, xr.Dataset):
        ds = ds.to_dataset()
    if not isinstance(ds, xr.Dataset):
        raise AnalysisError(f"indices: expected a run's xarray Dataset (res.to_dataset()); got {type(ds).__name__}")
    if "vessel_lpp" not in ds.attrs or not {"x", "y", "psi"} <= set(ds.variables):
        raise AnalysisError("indices: not a manoeuvre's results (they need the vessel's Lpp and x, y, psi)")
    lpp = float(ds.attrs["vessel_lpp"])
    rudder = force_of_kind(ds.attrs, "rudder")
    if rudder is None or output_name(rudder, "delta_command") not in ds:
        raise AnalysisError("indices: the run has no rudder command (a turning circle or zig-zag needs one)")
    kind = ds.attrs.get("rudder_command", "")
    if kind == "zigzag":
        return zigzag_indices(ds, lpp, rudder)
    return turning_indices(ds, lpp, rudder)
