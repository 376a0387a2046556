"""Simulation results as an xarray Dataset, written atomically to NetCDF or CSV."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ..version import __version__
from .files import atomic_write

if TYPE_CHECKING:
    import xarray as xr

    from ..core.model import ShipModel


class RunResult(Protocol):
    """A run's result as the files see it (`solvers.base.SimulationResult`; the files sit below the solvers)."""

    model: ShipModel
    t: np.ndarray  #: s, the output times
    states: np.ndarray  #: one row per output time
    outputs: np.ndarray  #: the model's channels, one row per output time
    p: np.ndarray  #: the parameter values of the run (SI), in the model's order
    solver: str
    dt: float
    steps: int
    wall_time: float
    code: str
    options: Mapping[str, Any]


#: the dimension of a result's parameters, its coordinate (the names, 'rudder.area') and the variable of their
#: values: `ds.parameter_values.sel(parameter="rudder.area")`
PARAMETER = "parameter"
PARAMETER_VALUES = "parameter_values"
PARAMETER_UNIT = "parameter_unit"


LONG_NAMES = {
    "x": "x of the body origin O_b, NED", "y": "y of the body origin O_b, NED", "z": "z of the body origin O_b, NED",
    "u": "surge velocity of G, body axes", "v": "sway velocity of G, body axes", "w": "heave velocity of G, body axes",
    "p": "roll rate, body axes", "q": "pitch rate, body axes", "r": "yaw rate, body axes",
    "qr": "attitude quaternion, scalar part", "qi": "attitude quaternion, i", "qj": "attitude quaternion, j",
    "qk": "attitude quaternion, k",
}


def result_attributes(kind: str, name: str, scenario_text: str, **more: object) -> dict[str, object]:
    """The attributes every shipsym result file carries (run, polar, captive tests, OCP): title, software and
    version, the scenario (or study file) it came from, the unit convention; `more` adds to them."""
    import platform

    import casadi

    return {"title": f"shipsym {kind}: {name}", "software": "shipsym", "shipsym_version": __version__,
            "casadi_version": casadi.__version__, "python_version": platform.python_version(),
            "scenario": scenario_text,
            "conventions": "NED inertial frame; body x forward, y starboard, z down; SI units, angles in rad",
            **more}


def simulation_variables(result: RunResult) -> tuple[dict, dict, dict]:
    """The contents of a run's result, without xarray: (coordinates, variables, attributes), each variable as
    (dimension, values, attributes) — what `simulation_dataset` and the direct NetCDF writer both take."""
    model = result.model
    states = result.states.copy()
    q = model.states.attitude.indices
    states[:, q] /= np.linalg.norm(states[:, q], axis=1, keepdims=True)
    data = {}
    for k, (name, unit) in enumerate(zip(model.state_names, model.state_units)):
        data[name] = ("time", states[:, k], {"units": unit, "long_name": LONG_NAMES.get(name, name)})
    for k, ch in enumerate(model.channels):
        data[ch.name] = ("time", result.outputs[:, k], {"units": ch.unit, "long_name": ch.long_name})
    attrs = result_attributes("simulation", model.name, model.scenario.text)
    attrs.update(model.dataset_attributes())
    attrs.update({
        "solver": result.solver,
        "dt": result.dt,
        "steps": result.steps,  # RK4 or DOPRI5 steps (0: CVODES, whose steps are internal)
        "wall_time_s": result.wall_time,
        "code": result.code,
    })
    for key, value in result.options.items():
        if value is not None:
            attrs[f"solver_{key}"] = value
    table = model.parameters
    coords = {"time": ("time", np.asarray(result.t, float), {"units": "s", "long_name": "time"}),
              PARAMETER: (PARAMETER, np.array(table.names, dtype=object), {"long_name": "parameter name"})}
    data[PARAMETER_VALUES] = (PARAMETER, np.asarray(result.p, float),
                              {"long_name": "the parameter values of the run (SI, in the units of parameter_unit)"})
    data[PARAMETER_UNIT] = (PARAMETER, np.array(table.units, dtype=object),
                            {"long_name": "SI unit of the parameter ('' for a pure number)"})
    return coords, data, attrs


def parameters_of(ds: "xr.Dataset") -> dict[str, float]:
    """The parameter values (SI) a result file records, by name."""
    names = [str(n) for n in ds[PARAMETER].values]
    return dict(zip(names, (float(v) for v in ds[PARAMETER_VALUES].values)))


class Variable:
    """One variable of a `RunTable`: its values, attributes and dimensions (as an xarray DataArray gives them)."""

    def __init__(self, values: np.ndarray, attrs: dict, dims: tuple[str, ...] = ("time",)) -> None:
        self.values, self.attrs, self.dims = values, attrs, dims


class RunTable:
    """A run's variables with the part of the Dataset interface the run figure and the CSV writer read
    (``table[name].values``, ``.attrs``, ``name in table``, ``table.attrs``, ``table.data_vars``): `shipsym run`
    writes its figure and CSV without importing xarray and pandas (a second of start-up)."""

    def __init__(self, result: RunResult) -> None:
        coords, data, self.attrs = simulation_variables(result)
        self._variables = {name: Variable(np.asarray(values), attrs, (dim,))
                           for name, (dim, values, attrs) in {**coords, **data}.items()}
        self.data_vars = tuple(data)

    def __getitem__(self, name: str) -> Variable:
        return self._variables[name]

    def __contains__(self, name: object) -> bool:
        return name in self._variables


def simulation_dataset(result: RunResult) -> "xr.Dataset":
    """The dataset of a run: coordinate `time`, states, Euler angles, forces, extra force and mu."""
    import xarray as xr

    coords, data, attrs = simulation_variables(result)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def simulation_netcdf_writer(result: RunResult):
    """A writer (tmp path -> None) of a run's result as NetCDF straight from its arrays, for `write_all`: the
    file xarray writes for `simulation_dataset(result)` (a test reads both back identical), without importing
    xarray and pandas (or dask, where it is installed) — the larger part of a short run's start-up."""
    coords, data, attrs = simulation_variables(result)

    def writer(tmp: str) -> None:
        import netCDF4

        with netCDF4.Dataset(tmp, "w", format="NETCDF4") as nc:
            for dim in ("time", PARAMETER):
                nc.createDimension(dim, len(coords[dim][1]))
            for name, (dim, values, var_attrs) in {**coords, **data}.items():
                if values.dtype == object:  # names and units: variable-length strings, as xarray writes them
                    var = nc.createVariable(name, str, (dim,))
                    var.setncatts(var_attrs)
                    var[:] = np.asarray(values)
                    continue
                # xarray's default encoding of a float variable: NaN as its fill value
                var = nc.createVariable(name, "f8", (dim,), fill_value=np.nan)
                var.set_auto_maskandscale(False)  # the arrays go in as they are: no masked-array pass (30 ms)
                var.setncatts(var_attrs)
                var[:] = np.asarray(values, float)
            nc.setncatts(attrs)

    return writer


def netcdf_writer(ds: "xr.Dataset"):
    """A writer (tmp path -> None) of the dataset as NetCDF, for `write_all`."""
    return lambda tmp: ds.to_netcdf(tmp)


def csv_writer(ds: "xr.Dataset"):
    """A writer of the time series as CSV (header: name [unit]), for `write_all`."""
    def writer(tmp: str) -> None:
        names = [n for n in ds.data_vars if ds[n].dims == ("time",)]  # the time series (not the parameters)
        header = ["time [s]"] + [f"{n} [{ds[n].attrs.get('units', '')}]" for n in names]
        table = np.column_stack([ds["time"].values] + [ds[n].values for n in names])
        np.savetxt(tmp, table, delimiter=",", header=",".join(header), comments="", fmt="%.10g")

    return writer


def table_csv_writer(ds: "xr.Dataset"):
    """A writer of a Dataset's table (a sweep's cases, a sensitivity's rows) as CSV, every column headed
    `name [unit]` (coordinates and variables; `[]` for no unit), for `write_all`."""
    def writer(tmp: str) -> None:
        frame = ds.to_dataframe().reset_index()
        def unit(name: str) -> str:
            return str(ds[name].attrs.get("units", "")) if name in ds.variables else ""
        frame.columns = [f"{n} [{unit(n)}]" for n in frame.columns]
        frame.to_csv(tmp, index=False)

    return writer


def write_netcdf(ds: "xr.Dataset", path: str | Path) -> None:
    """Write NetCDF through a temporary file renamed into place (no half-written output)."""
    atomic_write(Path(path), netcdf_writer(ds))


def read_results(path: str | Path, option: str = "results") -> "xr.Dataset":
    """A shipsym results file, loaded; anything else (a missing file, another NetCDF) is a one-line error."""
    import xarray as xr

    from .files import OutputError

    path = Path(path)
    if not path.is_file():
        raise OutputError(f"{option}: no such results file: {path}")
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise OutputError(f"{option}: {path} is not a NetCDF file xarray can read ({exc.__class__.__name__})") from None
    missing = [v for v in ("x", "y", "z", "psi", "u") if v not in ds]
    if "shipsym_version" not in ds.attrs or missing:
        raise OutputError(f"{option}: {path} is not a shipsym results file"
                          + (f" (no {', '.join(missing)})" if missing else " (no shipsym_version attribute)"))
    return ds
