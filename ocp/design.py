"""Rudder design study: the smallest rudder area that holds the heading, by two methods.

(a) From the forcing force: in the perfect-rudder forcing run (heading held by a side force mu at the
    rudder axis), the MMG rudder model is inverted at every time for the angle delta(t) whose side force
    equals what the rudder gives at 0 deg plus mu; repeated for each area (a parameter: one model).
(b) From optimal control: for each area, the OCP's optimal rudder; the area holds the heading if
    max |psi - psi_ref| <= 1 deg within the angle and rate limits.

Areas are studied in parallel on a concurrent.futures executor (a process pool by default) or, given a
scheduler address, on a Dask cluster.
"""
from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from shipsym import Scenario, ScenarioError, ShipModel, load_scenario, simulate
from shipsym.extend import DEGREE, forcing_force_name, parallel_map, save_figure

from .compare import is_side_force_forcing
from .heading import HeadingOCP, heading_error, load_ocp_spec

HEADING_TOLERANCE = 1.0 * DEGREE


@dataclass
class AreaResult:
    area: float
    forcing_max_delta: float  #: (a) max |delta| needed [rad] (inf where no angle within the limit gives mu)
    ocp_max_delta: float  #: (b) max |delta| of the optimal rudder [rad]
    ocp_max_heading_error: float  #: [rad]
    ocp_success: bool

    @property
    def holds_heading(self) -> bool:
        return self.ocp_success and self.ocp_max_heading_error <= HEADING_TOLERANCE


def required_angle_from_forcing(forcing_scenario: Path | Scenario, area: float, horizon: float) -> np.ndarray:
    """(a): delta(t) with Y_R(delta) = Y_R(0) + mu(t) along the perfect-rudder forcing run, for this area (the
    forcing scenario, or its file)."""
    scenario = forcing_scenario if isinstance(forcing_scenario, Scenario) else load_scenario(forcing_scenario)
    model = ShipModel(scenario)
    rudder = model.first_force("rudder")
    p = model.parameter_values({rudder.parameter("area"): area})
    res = simulate(model, p=p, t_end=model.simulation.t_start + horizon, progress=False)
    iY = model.channel_index(rudder.output("Y"))
    target = res.outputs[:, iY] + res.outputs[:, model.channel_index(forcing_force_name("psi"))]
    i_delta = model.states[rudder.state("delta")].index
    delta = ca.SX.sym("delta")
    s = ca.SX.sym("s", model.n_states)
    s_d = ca.vertcat(s[:i_delta], delta, s[i_delta + 1:])
    Y = model.outputs(0.0, s_d, p)[iY]
    g = ca.Function("g", [delta, s], [Y, ca.jacobian(Y, delta)]).map(len(res.t))
    d = np.zeros(len(res.t))
    limit = rudder.inputs.max_angle
    for _ in range(40):  # Newton on all times at once, within the stall-free range +-60 deg
        y, dy = (v.full().ravel() for v in g(d, res.states.T))
        step = (y - target) / np.where(np.abs(dy) > 1e-9, dy, np.nan)
        d = np.clip(d - np.nan_to_num(step), -np.pi / 3, np.pi / 3)
        if np.nanmax(np.abs(step)) < 1e-10:
            break
    y, _ = (v.full().ravel() for v in g(d, res.states.T))
    # where no angle within the limits gives the force, the rudder cannot deliver mu: infinite requirement
    unreachable = (np.abs(d) > limit) | (np.abs(y - target) > 1e-6 * np.max(np.abs(target)) + 1.0)
    return np.where(unreachable, np.inf, d)


def study_area(args: tuple[str, float]) -> AreaResult:
    """Both methods for one rudder area (a picklable unit of work for the executors)."""
    spec_path, area = args
    spec = load_ocp_spec(spec_path)
    perfect = next(sc for sc in map(load_scenario, spec.compare) if is_side_force_forcing(sc))  # each file read once
    d_forcing = required_angle_from_forcing(perfect, area, spec.horizon)
    ship = load_scenario(spec.ship)
    ocp = HeadingOCP(ship, spec)
    res = ocp.solve(ocp.model.parameter_values({ship.first_force("rudder").parameter("area"): area}))
    return AreaResult(area, float(np.max(np.abs(d_forcing))), float(np.max(np.abs(res.rudder_angle()))),
                      float(np.max(np.abs(heading_error(res.psi(), spec.heading)))), res.success)


def check_areas(areas: list[float]) -> None:
    """Refuse an empty list of rudder areas, or one not positive and finite (m^2)."""
    if not len(areas) or any(not (0 < a < float("inf")) for a in areas):
        raise ScenarioError("areas", f"areas must be positive and finite (m^2); got {list(areas)!r}")


def rudder_design(spec_path: str | Path, areas: list[float], executor: Executor | None = None,
                  dask_address: str | None = None) -> list[AreaResult]:
    """Run the study over the areas in parallel; results in the order of `areas`."""
    check_areas(areas)
    work = [(str(spec_path), float(a)) for a in areas]
    return parallel_map(study_area, work, dask_address=dask_address, executor=executor)


def smallest_area(results: list[AreaResult]) -> float | None:
    ok = [r.area for r in results if r.holds_heading]
    return min(ok) if ok else None


def design_figure(results: list[AreaResult], max_angle: float):
    """Required rudder angle against rudder area, by both methods (a matplotlib Figure)."""
    from matplotlib.figure import Figure

    A = [r.area for r in results]
    fig = Figure(figsize=(7, 4.5))
    ax = fig.subplots()
    need = [np.degrees(r.forcing_max_delta) if np.isfinite(r.forcing_max_delta) else np.nan for r in results]
    ax.plot(A, need, "o-", label="(a) from the forcing force (MMG inverted; missing: > limit)")
    ax.plot(A, [np.degrees(r.ocp_max_delta) for r in results], "s-", label="(b) optimal rudder (OCP)")
    ax.axhline(np.degrees(max_angle), color="k", ls="--", lw=0.8, label="angle limit")
    best = smallest_area(results)
    if best is not None:
        ax.axvline(best, color="C2", ls=":", label=f"smallest area holding |ψ| ≤ 1°: {best:g} m²")
    ax.set_xscale("log")
    ax.set_xlabel("rudder area [m²]")
    ax.set_ylabel("required max |δ| [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_design(results: list[AreaResult], path: Path, max_angle: float) -> None:
    """The design figure, written to `path` (PNG)."""

    save_figure(design_figure(results, max_angle), path)
