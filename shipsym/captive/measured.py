"""Captive-test results measured elsewhere (a towing tank), as a CSV file that `shipsym identify` reads, and
the checks every captive Dataset (measured, or written by `shipsym captive`) passes before identification.

One row per test. A header may give a column's unit in brackets (`U [kn]`, `beta [rad]`, `X [kN]`); without
one, the unit below is assumed.

| column | unit | required | admissible | meaning |
| --- | --- | --- | --- | --- |
| type | – | yes | | static_drift, static_rudder, drift_rudder, circular_motion, pure_sway, pure_yaw, pure_surge |
| U | m/s | yes | > 0, Fn <= 1 | carriage speed |
| beta | deg | yes | abs <= 90 deg | drift angle at midship (MMG sign: beta = atan(-v/u), bow to port of the track) |
| r_prime | – | yes | abs <= 5 | r' = r L / U (0 for straight runs) |
| delta | deg | yes | abs <= 90 deg | rudder angle (positive to starboard) |
| X, Y, N | N, N, N m | yes | finite | hydrodynamic force at midship, body axes (inertia-corrected; the mean for PMM) |
| L, d | m, m | yes | > 0 (constant) | the model's length between perpendiculars and draught |
| rho | kg/m^3 | yes | 950–1100 (constant) | water density |
| X_P | N | for R'_0, X'_.. | finite | propeller surge force (1 - t_P) T |
| F_N, u_R | N, m/s | for the rudder | finite; u_R > 0 | rudder normal force and axial inflow speed |
| A_R, f_alpha, x_R | m^2, –, – | for the rudder | > 0, > 0, [-1, 0] (constant) | rudder area, lift gradient, x'_R |
| omega_prime | – | PMM | > 0 | w' = w L / U |
| X_quadrature, Y_quadrature, N_quadrature | N, N, N m | PMM | finite | first harmonic in phase with the acceleration |
| acceleration_amplitude | m/s^2 or rad/s^2 | PMM | > 0 | amplitude of the oscillating acceleration (SI only) |
| m_x, m_y | – | without PMM | >= 0 (constant) | non-dimensional added masses, when no PMM test gives them |

Angles whose largest magnitude is below 1.6 (while some are not zero) look like radians in a degree column
and are refused: no test programme turns the rudder or drifts the model by less than 1.6 degrees at most.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import ScenarioError
from ..scenario.units import LARGEST_SI, parse_quantity
from .programme import TEST_TYPES

#: the longest line a measured file may have (a row of numbers is far shorter)
MAX_LINE = 1 << 20  # characters
#: plausible water densities, fresh to salt water
WATER_DENSITY_RANGE = (950.0, 1100.0)  # kg/m^3
#: a captive test of a displacement ship runs below this Froude number
LARGEST_FROUDE = 1.0
#: an angle column (degrees) whose largest |value| is below this holds radians
RADIAN_SUSPICION = 1.6  # deg


@dataclass(frozen=True)
class Column:
    """A measured column: its Dataset name, dimension (for a unit in the header), documented unit, and checks."""

    variable: str
    dimension: str | None  #: None: dimensionless (no unit accepted)
    unit: str  #: the documented unit, assumed without one in the header
    constant: bool = False  #: one value in every row (an attribute)
    positive: bool = False
    between: tuple[float, float] | None = None
    required: bool = False


COLUMNS: dict[str, Column] = {
    "U": Column("speed", "speed", "m/s", positive=True, required=True),
    "beta": Column("drift_angle", "angle", "deg", between=(-np.pi / 2, np.pi / 2), required=True),
    "r_prime": Column("yaw_rate", None, "1", between=(-5.0, 5.0), required=True),
    "delta": Column("rudder_angle", "angle", "deg", between=(-np.pi / 2, np.pi / 2), required=True),
    "X": Column("X", "force", "N", required=True), "Y": Column("Y", "force", "N", required=True),
    "N": Column("N", "moment", "N*m", required=True),
    "L": Column("lpp", "length", "m", constant=True, positive=True, required=True),
    "d": Column("draught", "length", "m", constant=True, positive=True, required=True),
    "rho": Column("water_density", "density", "kg/m^3", constant=True, between=WATER_DENSITY_RANGE, required=True),
    "X_P": Column("propeller_surge_force", "force", "N"),
    "T": Column("propeller_thrust", "force", "N"),
    "F_N": Column("rudder_normal_force", "force", "N"),
    "u_R": Column("rudder_inflow_speed", "speed", "m/s", positive=True),
    "A_R": Column("rudder_area", "area", "m^2", constant=True, positive=True),
    "f_alpha": Column("rudder_f_alpha", None, "1", constant=True, positive=True),
    "x_R": Column("rudder_x_R", None, "1", constant=True, between=(-1.0, 0.0)),
    "omega_prime": Column("frequency", None, "1", positive=True),
    "X_quadrature": Column("X_quadrature", "force", "N"), "Y_quadrature": Column("Y_quadrature", "force", "N"),
    "N_quadrature": Column("N_quadrature", "moment", "N*m"),
    "acceleration_amplitude": Column("acceleration_amplitude", None, "SI", positive=True),
    "m_x": Column("m_x", None, "1", constant=True, between=(0.0, 10.0)),
    "m_y": Column("m_y", None, "1", constant=True, between=(0.0, 10.0)),
}
REQUIRED = ("type", *(name for name, c in COLUMNS.items() if c.required))
PMM = ("pure_sway", "pure_yaw", "pure_surge")
#: the columns a PMM row needs beside the required ones
PMM_COLUMNS = {"pure_sway": ("Y_quadrature",), "pure_yaw": ("N_quadrature",), "pure_surge": ("X_quadrature",)}


def _lines(path: Path) -> list[tuple[int, str]]:
    """The file's non-comment lines with their numbers; a byte-order mark is dropped, long lines refused."""
    out = []
    try:
        with path.open(encoding="utf-8-sig", newline="") as fh:
            number = 0
            while True:
                line = fh.readline(MAX_LINE + 1)
                if not line:
                    break
                number += 1
                if len(line) > MAX_LINE:
                    raise ScenarioError(f"{path.name}:{number}", f"a line longer than {MAX_LINE} characters: not a "
                                                                 "table of captive-test results")
                if line.strip() and not line.lstrip().startswith("#"):
                    out.append((number, line))
    except UnicodeDecodeError:
        raise ScenarioError(path.name, "not UTF-8 text") from None
    return out


def _header(cell: str, where: str) -> tuple[str, float]:
    """A header cell 'name' or 'name [unit]': the column name and the factor of its values to SI."""
    name, _, unit = cell.strip().partition("[")
    name = name.strip()
    if name == "type":
        return name, 1.0
    column = COLUMNS.get(name)
    if column is None:
        import difflib

        close = difflib.get_close_matches(name, list(COLUMNS) + ["type"], n=1)
        hint = f"; did you mean {close[0]!r}?" if close else f"; expected among {', '.join(['type', *COLUMNS])}"
        raise ScenarioError(where, f"unknown column {name!r}{hint}")
    unit = unit.rstrip().rstrip("]").strip() if unit else ""
    if not unit:
        unit = column.unit
    if column.dimension is None:
        if unit not in (column.unit, "1", "-"):
            raise ScenarioError(where, f"column {name} is non-dimensional (or SI); got the unit {unit!r}")
        return name, 1.0
    return name, parse_quantity(f"1 {unit}", column.dimension, f"{where}: column {name}")


def read_measured(path: str | Path) -> xr.Dataset:
    """Read captive results measured elsewhere (CSV) as the Dataset `identify` takes.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file; columns, units and ranges in ``shipsym/captive/measured.py`` (a header may give a
        column's unit: ``U [kn]``).

    Returns
    -------
    xarray.Dataset
        The tests, SI.
    """
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("", f"no such file: {path}")
    lines = _lines(path)
    try:
        rows = [(n, r) for n, line in lines for r in csv.reader(io.StringIO(line)) if r]
    except csv.Error as exc:
        raise ScenarioError(path.name, f"not a CSV table ({exc})") from None
    if len(rows) < 2:
        raise ScenarioError(path.name, "expected a header and at least one row")
    header_line, header_cells = rows[0]
    header = [_header(c, f"{path.name}:{header_line}") for c in header_cells]
    names = [h for h, _ in header]
    duplicated = sorted({h for h in names if names.count(h) > 1})
    if duplicated:
        raise ScenarioError(f"{path.name}:{header_line}", f"columns given twice: {', '.join(duplicated)}")
    missing = [c for c in REQUIRED if c not in names]
    if missing:
        raise ScenarioError(path.name, f"missing columns: {', '.join(missing)} (required: {', '.join(REQUIRED)})")
    table: dict[str, list[str]] = {h: [] for h in names}
    line_numbers = []
    for number, row in rows[1:]:
        if len(row) != len(header):
            raise ScenarioError(f"{path.name}:{number}", f"expected {len(header)} values; got {len(row)}")
        line_numbers.append(number)
        for h, value in zip(names, row):
            table[h].append(value.strip())
    kinds = table["type"]
    for number, kind in zip(line_numbers, kinds):
        if kind not in TEST_TYPES:
            raise ScenarioError(f"{path.name}:{number}", f"unknown test type {kind!r}; expected one of "
                                                         f"{', '.join(TEST_TYPES)}")

    def numbers(name: str, factor: float) -> np.ndarray:
        values = []
        for number, text in zip(line_numbers, table[name]):
            try:
                values.append(float(text) * factor if text != "" else np.nan)
            except ValueError:
                raise ScenarioError(
                    f"{path.name}:{number}: column {name}", f"expected a number; got {text!r}"
                ) from None
        return np.array(values)

    data, attrs, coords = {}, {}, {}
    for (name, factor), cell in zip(header, header_cells):
        if name == "type":
            continue
        column, values = COLUMNS[name], numbers(name, factor)
        if column.constant:
            finite = values[np.isfinite(values)]
            if len(finite) < len(values) or np.ptp(values) > 1e-12 * max(abs(values).max(), 1e-300):
                raise ScenarioError(f"{path.name}: column {name}", "expected one finite value in every row")
            attrs[column.variable] = float(values[0])
        elif column.variable in ("speed", "drift_angle", "yaw_rate", "rudder_angle", "frequency"):
            coords[column.variable] = ("test", values)
        else:
            data[column.variable] = ("test", values)
    n = len(kinds)
    coords.setdefault("frequency", ("test", np.zeros(n)))
    ds = xr.Dataset(data, coords={"test": np.arange(n), "type": ("test", kinds),
                                  "source_line": ("test", np.array(line_numbers)), **coords})
    ds.attrs.update(attrs)
    ds.attrs["source"] = str(path)
    check_captive_data(ds, path.name, angles_in_degrees={"beta": "drift_angle", "delta": "rudder_angle"})
    return ds


def _where(ds: xr.Dataset, source: str, k: int, column: str) -> str:
    """Where a value is: the CSV line or the test index, and its column."""
    if "source_line" in ds.coords:
        return f"{source}:{int(ds['source_line'].values[k])}: column {column}"
    return f"{source}: test {k} ({ds['type'].values[k]}), {column}"


def check_captive_data(ds: xr.Dataset, source: str, angles_in_degrees: dict[str, str] | None = None) -> None:
    """Refuse a captive Dataset that cannot be identified from as it is: what is missing, what is not finite or
    not plausible for its unit, with the column (or variable) and the row (or test) named."""
    if not isinstance(ds, xr.Dataset):
        raise ScenarioError(source, f"expected an xarray Dataset of captive tests; got {type(ds).__name__}")
    labels = {c.variable: name for name, c in COLUMNS.items()}
    missing = [labels.get(v, v) for v in ("type", "speed", "drift_angle", "yaw_rate", "rudder_angle", "X", "Y", "N")
               if v not in ds.variables]
    missing += [labels[a] for a in ("lpp", "draught", "water_density") if a not in ds.attrs]
    if missing:
        raise ScenarioError(source, f"not a captive-test result: missing {', '.join(missing)} (write it with "
                                    "shipsym captive, or see shipsym/captive/measured.py for the columns)")
    if ds.sizes.get("test", 0) == 0:
        raise ScenarioError(source, "no tests in the data")
    for attr in ("lpp", "draught", "water_density", "rudder_area", "rudder_f_alpha", "rudder_x_R", "m_x", "m_y"):
        if attr not in ds.attrs:
            continue
        column = COLUMNS[labels[attr]]
        try:
            value = float(ds.attrs[attr])
        except (TypeError, ValueError):
            raise ScenarioError(f"{source}: {labels[attr]}", f"expected a number; got {ds.attrs[attr]!r}") from None
        _check_value(value, column, f"{source}: {labels[attr]}")
    kinds = ds["type"].values
    for k, kind in enumerate(kinds):
        if kind not in TEST_TYPES:
            raise ScenarioError(_where(ds, source, k, "type"), f"unknown test type {kind!r}")
    for variable in ("speed", "drift_angle", "yaw_rate", "rudder_angle", "X", "Y", "N", "propeller_surge_force",
                     "rudder_normal_force", "rudder_inflow_speed", "frequency", "X_quadrature", "Y_quadrature",
                     "N_quadrature", "acceleration_amplitude"):
        if variable not in ds.variables:
            continue
        column = COLUMNS[labels[variable]]
        values = np.asarray(ds[variable].values, dtype=float)
        rows = np.arange(len(values))
        if variable in ("X_quadrature", "Y_quadrature", "N_quadrature", "acceleration_amplitude"):
            rows = [k for k in rows if kinds[k] in PMM and (variable == "acceleration_amplitude" or
                                                           variable in PMM_COLUMNS[kinds[k]])]
        elif variable == "frequency":
            rows = [k for k in rows if kinds[k] in PMM]
        for k in rows:
            _check_value(values[k], column, _where(ds, source, int(k), labels[variable]))
    L, g = float(ds.attrs["lpp"]), 9.80665
    speeds = np.asarray(ds["speed"].values, dtype=float)
    fastest = int(np.argmax(speeds))
    if speeds[fastest] / np.sqrt(g * L) > LARGEST_FROUDE:
        raise ScenarioError(_where(ds, source, fastest, labels["speed"]),
                            f"{speeds[fastest]:.4g} m/s is Froude number {speeds[fastest] / np.sqrt(g * L):.3g} for "
                            f"L = {L:g} m: not a captive test of a displacement ship (a speed in knots, or L wrong?)")
    for name, variable in (angles_in_degrees or {}).items():
        degrees = np.degrees(np.abs(np.asarray(ds[variable].values, dtype=float)))
        if np.any(degrees > 0) and degrees.max() < RADIAN_SUSPICION:
            raise ScenarioError(f"{source}: column {name}", f"the largest |{name}| is {degrees.max():.3g} deg: these "
                                f"look like radians; give degrees, or the unit in the header ('{name} [rad]')")
    pmm = [k for k, kind in enumerate(kinds) if kind in PMM]
    for k in pmm:
        for needed in ("acceleration_amplitude", *PMM_COLUMNS[kinds[k]]):
            if needed not in ds.variables:
                raise ScenarioError(source, f"{kinds[k]} tests need the column {labels[needed]}")


def _check_value(value: float, column: Column, where: str) -> None:
    """One value: finite, below LARGEST_SI (the scenario files' bound), within the column's admissible range (SI)."""
    if not np.isfinite(value):
        raise ScenarioError(where, f"expected a finite number; got {value}")
    if abs(value) > LARGEST_SI:
        raise ScenarioError(where, f"{value:g} is beyond {LARGEST_SI:g} in SI: not a measurement")
    if column.positive and not value > 0:
        raise ScenarioError(where, f"expected a positive value; got {value:g}")
    if column.between is not None and not column.between[0] <= value <= column.between[1]:
        lo, hi = column.between
        shown = (f"[{np.degrees(lo):g}, {np.degrees(hi):g}] deg; got {np.degrees(value):.4g} deg"
                 if column.dimension == "angle" else f"[{lo:g}, {hi:g}]; got {value:g}")
        raise ScenarioError(where, f"expected a value in {shown}")
