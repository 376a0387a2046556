"""Hydrodynamic database: A(omega), B(omega), A(inf), A(0), Froude-Krylov and diffraction forces from
Capytaine (an optional extra: pip install -e ".[bem]"), stored in Capytaine's NetCDF format.

Frames. Capytaine works in x forward, y to port, z up (z = 0 the free surface); shipsym's body axes are x
forward, y to starboard, z down. The DOF transformation T = diag(1, -1, -1, 1, -1, -1) maps one to the
other (A_shipsym = T A_capytaine T, F_shipsym = T F_capytaine), and a wave heading beta (the propagation
direction relative to the bow, towards starboard positive in shipsym) is -beta in Capytaine.
The files stay in Capytaine's own convention, so any Capytaine NetCDF can be read; WAMIT output is
converted to the same layout (`shipsym.wamit`, `shipsym hydrodb convert`).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import xarray as xr

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from .hull import Mesh
from ..scenario.units import FroudeScaling

T_FRAME = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


@dataclass
class HydroDB:
    """A database in shipsym's body axes (at the rotation centre of the computation, SI)."""

    omega: np.ndarray  #: finite, positive frequencies [rad/s]
    added_mass: np.ndarray  #: n_omega x 6 x 6
    damping: np.ndarray  #: n_omega x 6 x 6
    added_mass_inf: np.ndarray  #: 6 x 6
    added_mass_zero: np.ndarray | None
    heading: np.ndarray  #: wave headings relative to the bow [rad], towards starboard positive
    froude_krylov: np.ndarray  #: n_omega x n_heading x 6 complex, per unit wave amplitude
    diffraction: np.ndarray  #: n_omega x n_heading x 6 complex
    rho: float
    g: float
    water_depth: float

    def froude_scaled(self, scale: float, density_ratio: float = 1.0) -> "HydroDB":
        """The database of a model at 1/scale (Froude similarity, see shipsym.units.FroudeScaling)."""
        f = FroudeScaling(scale, density_ratio)
        rot = np.array([0, 0, 0, 1, 1, 1])
        # A_ij ~ mass * L^(r_i + r_j), B_ij ~ A_ij / time, F_i per unit amplitude ~ force * L^(r_i) / L
        A_fac = f.factor("mass") * f.factor("length") ** (rot[:, None] + rot[None, :])
        B_fac = A_fac / f.factor("time")
        F_fac = f.factor("force") * f.factor("length") ** rot / f.factor("length")
        return HydroDB(self.omega * np.sqrt(scale),
                       self.added_mass * A_fac, self.damping * B_fac, self.added_mass_inf * A_fac,
                       None if self.added_mass_zero is None else self.added_mass_zero * A_fac, self.heading,
                       self.froude_krylov * F_fac, self.diffraction * F_fac, self.rho * density_ratio, self.g,
                       self.water_depth / scale)


def _to_capytaine(mesh: Mesh):
    import capytaine as cpt

    # y to port, z up: a rotation by 180 deg about x, which keeps the faces' orientation (normals outward)
    V = mesh.vertices * np.array([1.0, -1.0, -1.0])
    return cpt.Mesh(vertices=V, faces=mesh.faces, name="hull")


def build_database(mesh: Mesh, omegas, headings, *, rho: float = 1025.0, g: float = 9.81,
                   water_depth: float = np.inf, rotation_center=(0.0, 0.0, 0.0), lid: bool = True) -> xr.Dataset:
    """Run Capytaine on the immersed part of the mesh (body axes): radiation for the six rigid DOFs and
    diffraction for each heading, plus A(inf) and A(0); returns Capytaine's dataset (complex values)."""
    import xarray as xr

    import capytaine as cpt

    cmesh = _to_capytaine(mesh).immersed_part()
    rc = np.asarray(rotation_center, float) * np.array([1.0, -1.0, -1.0])
    lid_mesh = cmesh.generate_lid() if lid else None
    if lid and lid_mesh.nb_faces == 0:
        # Capytaine would ignore an empty lid with a log line only: the irregular frequencies would stay
        raise AnalysisError("the mesh is too coarse for an interior lid against irregular frequencies (Capytaine "
                            "generates an empty one): give more --stations/--levels, or --no-lid to go without it")
    body = cpt.FloatingBody(mesh=cmesh, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=rc),
                            center_of_mass=rc)
    omega = np.concatenate([np.asarray(omegas, float), [0.0, np.inf]])
    tm = xr.Dataset(coords={"omega": omega, "wave_direction": -np.asarray(headings, float),
                            "radiating_dof": list(body.dofs), "water_depth": [water_depth], "rho": [rho], "g": [g]})
    return cpt.BEMSolver().fill_dataset(tm, body)


def write_database(ds: xr.Dataset, path: str | Path) -> None:
    """Capytaine's NetCDF (its own exporter: complex values split, DOF labels as strings), written atomically."""
    import capytaine as cpt

    from ..io.files import atomic_write

    atomic_write(Path(path), lambda tmp: cpt.export_dataset(tmp, ds, format="netcdf"))


def merge_complex(ds: xr.Dataset) -> xr.Dataset:
    """Complex variables from NetCDF's split form (a `complex` dimension with coordinates re, im), the
    layout Capytaine writes; reading it needs no Capytaine."""
    if "complex" not in ds.dims:
        return ds
    out = ds.copy()
    for name, var in ds.data_vars.items():
        if "complex" in var.dims:
            out[name] = var.sel(complex="re", drop=True) + 1j * var.sel(complex="im", drop=True)
    return out.drop_vars("complex")


def split_complex(ds: xr.Dataset) -> xr.Dataset:
    """The inverse of `merge_complex`: NetCDF has no complex type."""
    import xarray as xr

    out = ds.copy()
    for name, var in ds.data_vars.items():
        if np.iscomplexobj(var.values):
            out[name] = xr.concat([var.real, var.imag], dim=xr.DataArray(["re", "im"], dims="complex", name="complex"))
    return out


def write_plain(ds: xr.Dataset, path: str | Path) -> None:
    """A database in Capytaine's layout from another source (e.g. WAMIT), written without Capytaine, atomically."""
    from ..io.files import atomic_write

    atomic_write(Path(path), lambda tmp: split_complex(ds).to_netcdf(tmp))


def read_database(path: str | Path) -> HydroDB:
    """A Capytaine NetCDF database (or one converted from WAMIT), in shipsym's body axes."""
    import xarray as xr

    with xr.open_dataset(path) as raw:
        ds = merge_complex(raw.load())
    om = ds["omega"].values
    dofs = list(DOFS)

    def mat(var, sel):
        return ds[var].sel(omega=sel).sel(influenced_dof=dofs, radiating_dof=dofs).values

    finite = np.isfinite(om) & (om > 0)
    A = np.array([T_FRAME @ mat("added_mass", w) @ T_FRAME for w in om[finite]])
    B = np.array([T_FRAME @ mat("radiation_damping", w) @ T_FRAME for w in om[finite]])
    A_inf = T_FRAME @ mat("added_mass", np.inf) @ T_FRAME if np.any(np.isinf(om)) else A[-1]
    A_0 = T_FRAME @ mat("added_mass", 0.0) @ T_FRAME if np.any(om == 0) else None
    heading = -ds["wave_direction"].values
    FK = ds["Froude_Krylov_force"].sel(omega=om[finite]).sel(influenced_dof=dofs).values @ T_FRAME
    DF = ds["diffraction_force"].sel(omega=om[finite]).sel(influenced_dof=dofs).values @ T_FRAME
    order = np.argsort(om[finite])
    return HydroDB(om[finite][order], A[order], B[order], A_inf, A_0, heading, FK[order], DF[order],
                   float(ds["rho"].values), float(ds["g"].values), float(ds["water_depth"].values))


@lru_cache(maxsize=4)
def _shared_database(path: str, size: int, mtime_ns: int) -> HydroDB:
    """A database read once per process for the force models that name it (radiation and diffraction read the
    same file), keyed by its size and modification time; its arrays are read-only, so that no model can change
    what another sees."""
    db = read_database(path)
    for value in vars(db).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return db


def load_for_vessel(node, vessel) -> HydroDB:
    """The database named by a force model's `database:` key, Froude-scaled to the vessel's scale."""
    from ..errors import ScenarioError

    path = node.path_to("database")
    if not path.is_file():
        raise ScenarioError(node.sub("database"), f"no such database: {path}")
    stat = path.stat()
    db = _shared_database(str(path.resolve()), stat.st_size, stat.st_mtime_ns)
    if vessel.scaling is not None:
        db = db.froude_scaled(vessel.scaling.scale, vessel.scaling.density_ratio)
    return db
