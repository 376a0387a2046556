"""The optimal rudder against the forcing method: is the forcing force what a real rudder delivers?"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from shipsym import ShipModel, load_scenario, simulate
from shipsym.extend import DEGREE, extra_force_name, forcing_force_name

from .heading import HeadingOCP, OCPResult, OCPSpec, heading_error, node_outputs



@dataclass
class ForcedRun:
    """A forcing scenario run on the OCP's nodes: its states and outputs by name, and the quantities the
    comparison reads, found through the model's names (its rudder may be called anything)."""

    values: dict[str, np.ndarray]  #: state or output name -> values on the OCP nodes
    side_force: bool  #: its extra force is a side force (the perfect rudder), not a pure yaw moment
    rudder_Y: np.ndarray  #: the rudder's side force, N
    rudder_N: np.ndarray  #: the rudder's yaw moment at G, N m
    mu: np.ndarray  #: the forcing force of the heading (N for a side force, N m for a moment)
    extra_force_N: np.ndarray  #: the extra force's yaw moment at G, N m


@dataclass
class Comparison:
    ocp: OCPResult
    ocp_out: dict[str, np.ndarray]
    forced: dict[str, ForcedRun]  #: scenario name -> its run on the OCP nodes
    table: list[tuple[str, float, float, float]]  #: (quantity, mean optimal rudder, mean forcing, RMS difference)
    code: str = ""  #: how the OCP's interval map ran (see shipsym.solvers.compiled.LoopBuild)

    def ocp_rudder(self, key: str) -> np.ndarray:
        """An output of the OCP ship's rudder on the nodes ('Y', 'N')."""
        return self.ocp_out[self.ocp.model.first_force("rudder").output(key)]

    def forced_by(self, side_force: bool) -> ForcedRun:
        """The compared run whose forcing is a side force (the perfect rudder) or a pure yaw moment."""
        return next(r for r in self.forced.values() if r.side_force == side_force)


def is_side_force_forcing(scenario) -> bool:
    """Whether the scenario's heading is forced by a side force (T_tau_mu has a Y entry: the perfect rudder)
    rather than by a pure yaw moment."""
    return scenario.forcing is not None and bool(np.any(scenario.forcing.T_tau_mu[1, :] != 0))


def _forced_run(path, horizon: float, t: np.ndarray) -> ForcedRun:
    sc = load_scenario(path)
    model = ShipModel(sc)
    res = simulate(model, t_end=sc.simulation.t_start + horizon, progress=False)
    out = {c.name: np.interp(t, res.t, res.outputs[:, k]) for k, c in enumerate(model.channels)}
    for k, n in enumerate(model.state_names):
        out[n] = np.interp(t, res.t, res.states[:, k])
    rudder = model.first_force("rudder")
    return ForcedRun(out, is_side_force_forcing(sc), out[rudder.output("Y")], out[rudder.output("N")],
                     out[forcing_force_name("psi")], out[extra_force_name("N")])


def compare_with_forcing(spec: OCPSpec, horizon: float | None = None, announce=None) -> Comparison:
    """Solve the OCP over `horizon` and run the forcing scenarios of the spec on the same time grid.

    The rudder's contribution is compared with the forcing: the optimal rudder's side force Y_R minus what the
    rudder gives at 0 deg in the forced run, against mu of the perfect-rudder forcing; and likewise the
    rudder's yaw moment at G against mu of the pure-yaw-moment forcing.
    """
    if horizon is not None:
        spec = replace(spec, horizon=horizon)
    ocp = HeadingOCP(load_scenario(spec.ship), spec, announce)
    res = ocp.solve()
    out = node_outputs(res)
    forced = {}
    for path in spec.compare:
        name = path.stem
        forced[name] = _forced_run(path, spec.horizon, res.t)
    rows: list[tuple[str, float, float, float]] = []
    window = res.t >= res.t[0] + 0.1 * spec.horizon  # leave out the first transient
    rudder = res.model.first_force("rudder")
    ocp_Y, ocp_N = out[rudder.output("Y")], out[rudder.output("N")]
    for name, run in forced.items():
        if run.side_force:
            opt, frc = ocp_N - run.rudder_N, run.extra_force_N
            d = (opt - frc)[window]
            rows.append(
                (
                    f"yaw moment at G [MN m]: optimal rudder vs {name} (chi_rd mu)",
                    float(np.mean(opt[window]) / 1e6),
                    float(np.mean(frc[window]) / 1e6),
                    float(np.sqrt(np.mean(d**2)) / 1e6),
                )
            )
            opt, frc, what = ocp_Y - run.rudder_Y, run.mu, "side force [kN]"
            scale = 1e-3
        else:
            opt, frc, what = ocp_N - run.rudder_N, run.mu, "yaw moment at G [MN m]"
            scale = 1e-6
        d = (opt - frc)[window]
        rows.append((f"{what}: optimal rudder vs {name}", float(np.mean(opt[window]) * scale),
                     float(np.mean(frc[window]) * scale), float(np.sqrt(np.mean(d**2)) * scale)))
    for name, run in forced.items():
        for var, unit, sc in (("x", "m", 1.0), ("y", "m", 1.0), ("phi", "deg", 1 / DEGREE)):
            d = (out[var] if var in out else res.states[:, res.model.state_names.index(var)]) - run.values[var]
            rows.append((f"{var} [{unit}]: optimal rudder − {name} (max |difference|)", float("nan"), float("nan"),
                         float(np.max(np.abs(d)) * sc)))
    rows.insert(0, ("heading [deg]: max |ψ − ψ_ref| with the optimal rudder",
                    float(np.degrees(np.max(np.abs(heading_error(res.psi(), ocp.spec.heading))))), 0.0, float("nan")))
    return Comparison(res, out, forced, rows, ocp.code)
