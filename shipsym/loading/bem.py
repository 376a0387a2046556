"""A vessel file's hydrodynamic database by Capytaine on its parametric hull (what `shipsym hydrodb build` runs),
every argument checked here, for the command line and the Python API alike."""
from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ..errors import ScenarioError

#: the most frequencies one database build computes
MAX_BEM_FREQUENCIES = 500
#: the stations and the levels of the parametric mesh, each
MESH_DIVISIONS = (2, 1000)


def check_bem_grid(omega_min: float, omega_max: float, n_omega: int, headings: Sequence[float], stations: int,
                   levels: int) -> None:
    """Refuse a frequency range, count, heading (rad) or mesh resolution the build cannot take; the BEM matrices
    (two complex N x N, N about 2 panels per station and level) must fit the memory budget."""
    from ..solvers.base import memory_budget

    if not (0 < omega_min < omega_max < np.inf):
        raise ScenarioError("omega_min/omega_max", f"expected 0 < min < max, finite (rad/s); got {omega_min:g}, "
                                                   f"{omega_max:g}")
    if not 1 <= n_omega <= MAX_BEM_FREQUENCIES:
        raise ScenarioError("n_omega", f"expected 1 to {MAX_BEM_FREQUENCIES} frequencies; got {n_omega}")
    lo, hi = MESH_DIVISIONS
    for name, value in (("stations", stations), ("levels", levels)):
        if not lo <= value <= hi:
            raise ScenarioError(name, f"expected {lo} to {hi}; got {value}")
    if not len(headings) or not np.all(np.isfinite(headings)):
        raise ScenarioError("headings", f"expected finite angles; got {list(np.degrees(headings))!r} deg")
    size = 2 * 16.0 * (2 * stations * levels) ** 2
    if size > memory_budget():
        raise ScenarioError("stations/levels", f"about {2 * stations * levels:,} panels: the BEM matrices would "
                                               f"need {size / 1e9:.3g} GB, over the memory budget of "
                                               f"{memory_budget() / 1e9:g} GB (SHIPSYM_MEMORY_BUDGET)")


def vessel_database(vessel: str | Path, *, omega_min: float = 0.1, omega_max: float = 1.6, n_omega: int = 31,
                    headings: Sequence[float] = tuple(np.radians([0, 30, 60, 90, 120, 150, 180])),
                    stations: int = 40, levels: int = 10, water_depth: float = np.inf, lid: bool = True,
                    announce: Callable[[str], None] | None = None):
    """The database (Capytaine's dataset) of a vessel file's parametric hull: radiation and diffraction at
    `n_omega` frequencies in [omega_min, omega_max] (rad/s) and at `headings` (rad, relative to the bow), on a
    mesh of `stations` x `levels`; write it with `hydro.hydrodb.write_database`."""
    try:
        import capytaine  # noqa: F401
    except ImportError:
        raise ScenarioError("", "Capytaine is needed: pip install -e '.[bem]'") from None
    from ..hydro.hull import HullForm, hull_mesh
    from ..hydro.hydrodb import build_database
    from ..scenario.schema import Node
    from ..scenario.spec import EnvironmentSpec
    from .scenario_file import read_vessel_file

    path = Path(vessel)
    if not path.is_file():
        raise ScenarioError("", f"no such vessel file: {path}")
    headings = np.asarray(headings, float)
    check_bem_grid(omega_min, omega_max, n_omega, headings, stations, levels)
    spec = read_vessel_file(Node({"file": str(path.resolve())}, "vessel", path.parent), EnvironmentSpec())
    form = HullForm.from_particulars(spec, f"{path.name}: particulars").solved()
    mesh = hull_mesh(form, stations, levels)
    omegas = np.linspace(omega_min, omega_max, n_omega)
    if announce is not None:
        announce(f"{len(mesh.faces)} panels x {len(omegas)} frequencies x {len(headings)} headings: Capytaine runs "
                 "now")
    ds = build_database(mesh, omegas, headings, water_depth=water_depth, lid=lid)
    ds.attrs["shipsym_mesh"] = (f"parametric {spec.name}: {stations} stations x {levels} levels, "
                                f"{len(mesh.faces)} panels")
    return ds
