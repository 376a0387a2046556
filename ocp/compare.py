"""The optimal rudder against the forcing method: is the forcing force what a real rudder delivers?"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from shipsym import ShipModel, load_scenario, simulate
from shipsym.extend import DEGREE

from .heading import HeadingOCP, OCPResult, OCPSpec, heading_error, node_outputs



@dataclass
class Comparison:
    ocp: OCPResult
    ocp_out: dict[str, np.ndarray]
    forced: dict[str, dict[str, np.ndarray]]  #: label -> channel -> values on the OCP nodes
    table: list[tuple[str, float, float, float]]  #: (quantity, mean optimal rudder, mean forcing, RMS difference)
    code: str = ""  #: how the OCP's interval map ran (see shipsym.solvers.compiled.LoopBuild)


def _forced_run(path, horizon: float, t: np.ndarray) -> dict[str, np.ndarray]:
    sc = load_scenario(path)
    model = ShipModel(sc)
    res = simulate(model, t_end=sc.simulation.t_start + horizon, progress=False)
    out = {c.name: np.interp(t, res.t, res.outputs[:, k]) for k, c in enumerate(model.channels)}
    for k, n in enumerate(model.state_names):
        out[n] = np.interp(t, res.t, res.states[:, k])
    return out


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
    for name, run in forced.items():
        if "perfect_rudder" in name:
            opt, frc = out["rudder_N"] - run["rudder_N"], run["extra_force_N"]
            d = (opt - frc)[window]
            rows.append(
                (
                    f"yaw moment at G [MN m]: optimal rudder vs {name} (chi_rd mu)",
                    float(np.mean(opt[window]) / 1e6),
                    float(np.mean(frc[window]) / 1e6),
                    float(np.sqrt(np.mean(d**2)) / 1e6),
                )
            )
            opt, frc, what = out["rudder_Y"] - run["rudder_Y"], run["mu_psi"], "side force [kN]"
            scale = 1e-3
        else:
            opt, frc, what = out["rudder_N"] - run["rudder_N"], run["mu_psi"], "yaw moment at G [MN m]"
            scale = 1e-6
        d = (opt - frc)[window]
        rows.append((f"{what}: optimal rudder vs {name}", float(np.mean(opt[window]) * scale),
                     float(np.mean(frc[window]) * scale), float(np.sqrt(np.mean(d**2)) * scale)))
    for name, run in forced.items():
        for var, unit, sc in (("x", "m", 1.0), ("y", "m", 1.0), ("phi", "deg", 1 / DEGREE)):
            d = (out[var] if var in out else res.states[:, res.model.state_names.index(var)]) - run[var]
            rows.append((f"{var} [{unit}]: optimal rudder − {name} (max |difference|)", float("nan"), float("nan"),
                         float(np.max(np.abs(d)) * sc)))
    rows.insert(0, ("heading [deg]: max |ψ − ψ_ref| with the optimal rudder",
                    float(np.degrees(np.max(np.abs(heading_error(res.psi(), ocp.spec.heading))))), 0.0, float("nan")))
    return Comparison(res, out, forced, rows, ocp.code)
