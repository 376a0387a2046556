"""What the studies share: where the scenarios are, runs by name, values looked up by time, scenario edits
on the parsed mapping, and the drift measures of the paper's §3.3."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..core.model import ShipModel
from ..io.results import write_netcdf
from ..loading.scenario_file import load_edited, load_scenario
from ..loading.transforms import horizontal_only
from ..scenario.spec import Scenario
from ..solvers.simulate import simulate

#: the paper's numbers the report compares with (Babarit & Charlou 2023, §3.3, Fig. 5: heading free)
PAPER_PSI_300 = -5.0  # deg, heading at 300 s, read off Fig. 5
PAPER_PSI_1200 = -68.0  # deg, heading at 1200 s, read off Fig. 5
PAPER_RUDDER_AREA_RATIO = 0.00133  # A_R / Lpp^2, Babarit & Charlou (2023) Table 1


def paper_rudder_area(sc: Scenario) -> float:
    """The rudder area of the paper's Table 1 for the scenario's ship, m^2."""
    return PAPER_RUDDER_AREA_RATIO * sc.vessel.particular("lpp", "vessel") ** 2


def degrees_text(value: float, digits: int = 0) -> str:
    """An angle in degrees as the report prints it, with a typographic minus: −5°."""
    return f"{value:.{digits}f}°".replace("-", "−")


def scenarios_dir() -> Path:
    """The scenarios of a source checkout (the studies reproduce committed cases)."""
    path = Path(__file__).resolve().parents[2] / "scenarios"
    if not path.is_dir():
        raise FileNotFoundError(f"no scenarios folder at {path}: the studies run from a source checkout")
    return path


def scenario(name: str, set: dict[str, Any] | None = None, add: dict[str, Any] | None = None,
             remove: tuple[str, ...] = ()) -> Scenario:
    """A committed scenario, its parsed mapping edited by YAML path (`set`: existing keys, `add`: new keys in
    existing mappings, `remove`: keys or list items that must exist)."""
    path = scenarios_dir() / f"{name}.yaml"
    return load_edited(path, set, add, remove) if (set or add or remove) else load_scenario(path)


def with_mmg_resistance(name: str) -> Scenario:
    """A §3.3 scenario with the MMG R'_0 resistance in place of Holtrop-Mennen."""
    return scenario(name, set={"forces.mmg_hull.resistance": "mmg"}, remove=("forces.holtrop_mennen",))


def run_case(name: str, out_dir: Path, three_dof: bool = False) -> xr.Dataset:
    """Run a committed scenario (optionally reduced to 3 DOF) and keep its results under out_dir/data."""
    sc = load_scenario(scenarios_dir() / f"{name}.yaml")
    if three_dof:
        sc = horizontal_only(sc)
    ds = simulate(ShipModel(sc), progress=False).to_dataset()
    write_netcdf(ds, out_dir / "data" / f"{sc.name}.nc")
    return ds


def value_at(ds: xr.Dataset, var: str, t: float) -> float:
    """A variable at an output time (which must be one: the report reads outputs, never interpolates them)."""
    times = ds["time"].values
    k = int(np.argmin(np.abs(times - t)))
    if abs(times[k] - t) > 1e-9 * max(1.0, abs(t)):
        raise KeyError(f"t = {t:g} s is not an output time of {ds.attrs.get('scenario_name', 'the run')}")
    return float(ds[var].values[k])


def heading_deg(ds: xr.Dataset) -> xr.DataArray:
    """ψ unwrapped, in degrees, on the run's time coordinate."""
    return xr.DataArray(np.degrees(np.unwrap(ds["psi"].values)), coords={"time": ds["time"]}, dims="time",
                        attrs={"units": "deg"})


def mean_over(ds: xr.Dataset, var: str, start: float, end: float) -> float:
    return float(ds[var].sel(time=slice(start, end)).mean())


def drift(model: ShipModel, p=None, initial=None) -> tuple[float, float, float]:
    """(ψ at 300 s, ψ at the end, max |φ| after 600 s) of a run, in degrees."""
    ds = simulate(model, p=p, initial=initial, progress=False).to_dataset()
    psi = heading_deg(ds)
    roll = np.degrees(float(np.abs(ds["phi"].sel(time=slice(600, None))).max()))
    return value_at(psi.to_dataset(name="psi"), "psi", 300.0), float(psi[-1]), roll
