"""Captive-test results measured elsewhere (a towing tank), as a CSV file that `shipsym identify` reads.

One row per test. Columns (header names exactly; units fixed):

| column | unit | required | meaning |
| --- | --- | --- | --- |
| type | – | yes | static_drift, static_rudder, drift_rudder, circular_motion, pure_sway, pure_yaw, pure_surge |
| U | m/s | yes | carriage speed |
| beta | deg | yes | drift angle at midship (MMG sign: beta = atan(-v/u), positive bow to port of the track) |
| r_prime | – | yes | r' = r L / U (0 for straight runs) |
| delta | deg | yes | rudder angle (positive to starboard) |
| X, Y, N | N, N, N m | yes | hydrodynamic force on the model at midship, body axes (inertia-corrected; the mean for PMM) |
| L, d, rho | m, m, kg/m^3 | yes | the model's length between perpendiculars, draught, and the water density (constant) |
| X_P | N | for R'_0, X'_.. | propeller surge force (1 - t_P) T |
| F_N, u_R | N, m/s | for the rudder | rudder normal force and axial inflow speed |
| A_R, f_alpha, x_R | m^2, –, – | for the rudder | rudder area, lift-gradient coefficient, x'_R (constant) |
| omega_prime | – | PMM | w' = w L / U |
| X_quadrature, Y_quadrature, N_quadrature | N, N m | PMM | first harmonic in phase with the acceleration |
| acceleration_amplitude | m/s^2 or rad/s^2 | PMM | amplitude of the oscillating acceleration |
| m_x, m_y | – | without PMM | non-dimensional added masses, when no PMM test gives them |
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import ScenarioError
from .programme import TEST_TYPES

REQUIRED = ("type", "U", "beta", "r_prime", "delta", "X", "Y", "N", "L", "d", "rho")
#: column -> (Dataset variable, factor to SI)
COLUMNS = {
    "X": ("X", 1.0), "Y": ("Y", 1.0), "N": ("N", 1.0), "X_P": ("propeller_surge_force", 1.0),
    "F_N": ("rudder_normal_force", 1.0), "u_R": ("rudder_inflow_speed", 1.0),
    "X_quadrature": ("X_quadrature", 1.0), "Y_quadrature": ("Y_quadrature", 1.0),
    "N_quadrature": ("N_quadrature", 1.0), "acceleration_amplitude": ("acceleration_amplitude", 1.0),
}
CONSTANTS = {"L": "lpp", "d": "draught", "rho": "water_density", "A_R": "rudder_area", "f_alpha": "rudder_f_alpha",
             "x_R": "rudder_x_R", "m_x": "m_x", "m_y": "m_y"}


def read_measured(path: str | Path) -> xr.Dataset:
    """A measured-results CSV as the Dataset `identify` reads (see the module docstring for the columns)."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("", f"no such file: {path}")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(line for line in fh if not line.lstrip().startswith("#")) if r]
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ScenarioError(path.name, f"not a UTF-8 CSV text file ({exc.__class__.__name__})") from None
    if len(rows) < 2:
        raise ScenarioError(path.name, "expected a header and at least one row")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ScenarioError(path.name, f"missing columns: {', '.join(missing)} (required: {', '.join(REQUIRED)})")
    table: dict[str, list] = {h: [] for h in header}
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ScenarioError(f"{path.name}:{k}", f"expected {len(header)} values; got {len(row)}")
        for h, value in zip(header, row):
            table[h].append(value.strip())
    kinds = table["type"]
    for k, kind in enumerate(kinds, start=2):
        if kind not in TEST_TYPES:
            raise ScenarioError(f"{path.name}:{k}", f"unknown test type {kind!r}; expected one of {', '.join(TEST_TYPES)}")

    def numbers(name: str) -> np.ndarray:
        try:
            values = np.array([float(v) if v != "" else np.nan for v in table[name]])
        except ValueError:
            raise ScenarioError(f"{path.name}: column {name}", "expected numbers") from None
        return values

    data, attrs = {}, {}
    for name in header:
        if name in CONSTANTS:
            values = numbers(name)
            if not np.all(np.isfinite(values)) or np.ptp(values) > 1e-12 * max(abs(values).max(), 1e-300):
                raise ScenarioError(f"{path.name}: column {name}", "expected one finite value in every row")
            attrs[CONSTANTS[name]] = float(values[0])
        elif name in COLUMNS:
            variable, factor = COLUMNS[name]
            data[variable] = ("test", numbers(name) * factor)
    for name in ("U", "beta", "r_prime", "delta"):
        if not np.all(np.isfinite(numbers(name))):
            raise ScenarioError(f"{path.name}: column {name}", "expected a finite number in every row")
    for name in ("X", "Y", "N"):
        if not np.all(np.isfinite(numbers(name))):
            raise ScenarioError(f"{path.name}: column {name}", "expected a finite number in every row")
    n = len(kinds)
    omega = numbers("omega_prime") if "omega_prime" in header else np.zeros(n)
    coords = {"test": np.arange(n), "type": ("test", kinds), "speed": ("test", numbers("U")),
              "drift_angle": ("test", np.radians(numbers("beta"))), "yaw_rate": ("test", numbers("r_prime")),
              "rudder_angle": ("test", np.radians(numbers("delta"))), "frequency": ("test", omega)}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(attrs)
    ds.attrs["source"] = str(path)
    return ds
