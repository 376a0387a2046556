"""Standard manoeuvre indices of a result Dataset, and the IMO MSC.137(76) criteria.

Turning circle: the definition of `indices.turning_values` (advance, transfer, tactical diameter in Lpp from
rudder execute at midship, times to 90 and 180 deg, speed ratio). Zig-zag: first and second overshoot angles
(the largest heading beyond the switching heading, on the output grid, after the first and second rudder
reversals).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..errors import AnalysisError
from ..names import force_of_kind, output_name
from .indices import (LABELS, TRACK, TURNING_INDICES, TURNING_LIMITS, ZIGZAG_INDICES, Dual, execute_index,
                      turning_values, zigzag_limits)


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


def turning_indices(ds: xr.Dataset, lpp: float, rudder: str = "rudder") -> Indices:
    """The turning-circle indices of a result (`indices.turning_values`, no derivatives) and the IMO criteria."""
    found = turning_values(ds["time"].values, *(Dual.constant(ds[name].values) for name in TRACK),
                           ds[output_name(rudder, "delta_command")].values, lpp)
    values = {name: float(found[name].value) for name in TURNING_INDICES}
    criteria = {name: (values[name], limit, values[name] <= limit) for name, limit in TURNING_LIMITS.items()}
    return Indices("turning circle", values, criteria)


def zigzag_indices(ds: xr.Dataset, lpp: float, rudder: str = "rudder") -> Indices:
    cmd = ds[output_name(rudder, "delta_command")].values
    psi = np.degrees(np.unwrap(ds["psi"].values))
    i0 = execute_index(cmd)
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
    values = dict(zip(ZIGZAG_INDICES, (angle, float(first), float(second), LV)))
    criteria = {name: (float(values[name]), limit, values[name] <= limit)
                for name, limit in zigzag_limits(angle, LV).items()}
    return Indices(f"{angle:g}/{angle:g} zig-zag", values, criteria)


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
