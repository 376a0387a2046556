"""How much the §3.3 free-heading drift moves with the assumptions the paper leaves open, in calm water and
in waves (one compiled model per hull where the assumption is a parameter or an initial state)."""
from __future__ import annotations

import numpy as np

from ..core.model import ShipModel
from ..scenario.yamlfile import read_yaml
from ..scenario.units import KNOT
from .common import (PAPER_PSI_1200, PAPER_PSI_300, degrees_text, drift, scenario, scenarios_dir,
                     with_mmg_resistance)



def resistance_ratio(name: str) -> float:
    """MMG R'_0 resistance over Holtrop-Mennen's, both at the scenario's initial speed (straight, upright)."""
    hm = ShipModel(scenario(name))
    p = hm.parameter_values()
    s0 = hm.initial_state(p)
    y = hm.outputs(hm.simulation.t_start, s0, p).full().ravel()
    R_hm = y[hm.channel_index(hm.first_force("holtrop_mennen").output("R_T"))]
    mmg = ShipModel(with_mmg_resistance(name))
    pm = mmg.parameter_values()
    hull = mmg.first_force("mmg_hull")
    L, d, R0 = (pm[mmg.parameters.index(hull.parameter(k))] for k in ("lpp", "draught", "R_0"))
    rho = pm[mmg.environment_parameter("water_density")]
    U = hm.initial.velocity["u"]
    return float(0.5 * rho * L * d * U**2 * R0 / R_hm)


def sensitivity_section() -> list[str]:
    """The calm-water table: sail height and position (parameters), initial speed (an initial state), resistance."""
    sc = scenario("forced_heading_free")
    model = ShipModel(sc)
    names = [n for n in model.parameters.names if n.startswith("sails.sail") and n.endswith("position[2]")]
    base_height = -np.mean([s.position[2] for s in sc.force("sails").inputs.sails])

    def row(label: str, p=None, of: ShipModel = model, initial=None) -> tuple[str, float, float]:
        return (label, *drift(of, p, initial)[:2])

    rows = [row(f"sail centre of effort {h:g} m above the waterline", model.parameter_values({n: -h for n in names}))
            for h in (30.0, 40.0, 50.0)]
    xnames = [n for n in model.parameters.names if n.startswith("sails.sail") and n.endswith("position[0]")]
    x0 = {n: model.parameter_values()[model.parameters.index(n)] for n in xnames}
    for shift in (-10.0, 10.0):
        rows.append(row(f"sails moved {abs(shift):g} m {'aft' if shift < 0 else 'forward'}",
                        model.parameter_values({n: v + shift for n, v in x0.items()})))
    for kn in (12.0, 18.0):
        initial = sc.initial.replace(velocity=dict(sc.initial.velocity, u=kn * KNOT))
        rows.append(row(f"initial speed {kn:g} kn (sails at {base_height:g} m)", initial=initial))
    rows.append(row("resistance: MMG R'_0 (the model-scale coefficient) instead of Holtrop-Mennen",
                    of=ShipModel(with_mmg_resistance("forced_heading_free"))))
    ratio = resistance_ratio("forced_heading_free")
    lines = ["", "## Sensitivity of the free-heading drift to the assumptions (no waves)", "",
             "| assumption | ψ at 300 s | ψ at 1200 s |", "| --- | --- | --- |"]
    lines += [f"| {name} | {a:.1f}° | {b:.1f}° |" for name, a, b in rows]
    heights = rows[:3]
    lines += [
        "",
        f"Paper: {degrees_text(PAPER_PSI_300)} at 300 s and {degrees_text(PAPER_PSI_1200)} at 1200 s. The "
        f"sail height moves the 1200 s heading by {max(h[2] for h in heights) - min(h[2] for h in heights):.1f}° "
        "over 30–50 m: it changes the heel, not the yaw balance; the sails' longitudinal position, the initial "
        f"speed and the resistance set-up move the drift markedly (the MMG R'_0 of the 7 m model gives "
        f"{ratio:.1f} times the full-scale Holtrop-Mennen resistance at {sc.initial.velocity['u'] / KNOT:g} kn: the "
        "ship is slower and, as the initial-speed rows show, a slower ship drifts less). None of these alone "
        f"brings the 1200 s heading to the paper's {degrees_text(PAPER_PSI_1200)}. One compiled model serves the "
        "first sweeps (the centres of effort are parameters).",
        "",
    ]
    return lines


def waves_sensitivity_section() -> list[str]:
    """The wave case against its own assumptions: viscous roll damping, mesh density, resistance."""
    name = "forced_heading_waves_free"
    sc = scenario(name)
    base = ShipModel(sc)
    i_roll = base.parameters.index(base.first_force("linear_damping").parameter("B", (3, 3)))
    b_roll = base.parameter_values()[i_roll]
    mesh = sc.force("nonlinear_hydrostatics").inputs.mesh
    given = read_yaml((scenarios_dir() / f"{name}.yaml").read_text())
    mesh_node = next(f for f in given["forces"] if f.get("model") == "nonlinear_hydrostatics")["mesh"]

    def row(label: str, model: ShipModel, p=None) -> tuple:
        return (label, *drift(model, p))

    rows = [
        row(
            f"as committed ({mesh_node['stations']} stations x {mesh_node['levels']} levels, "
            f"{len(mesh.faces)} panels, roll damping {b_roll:.0e} N m s, Holtrop-Mennen)".replace("e+0", "e"),
            base,
        )
    ]
    for f in (0.5, 2.0):
        p = base.parameter_values()
        p[i_roll] = f * b_roll
        rows.append(row(f"viscous roll damping x {f:g}", base, p))
    fine = scenario(
        name, set={"forces.nonlinear_hydrostatics.mesh.stations": 45, "forces.nonlinear_hydrostatics.mesh.levels": 9}
    )
    rows.append(row("finer hull mesh (45 stations x 9 levels)", ShipModel(fine)))
    rows.append(row("resistance: MMG R'_0 instead of Holtrop-Mennen", ShipModel(with_mmg_resistance(name))))
    lines = ["", "### Sensitivity of the wave case to its assumptions (heading free)", "",
             "| assumption | ψ at 300 s | ψ at 1200 s | max \\|roll\\| 600–1200 s |", "| --- | --- | --- | --- |"]
    lines += [f"| {label} | {a:.1f}° | {b:.1f}° | {r:.2f}° |" for label, a, b, r in rows]
    moves = [abs(r[2] - rows[0][2]) for r in rows[1:4]]
    lines += ["", f"The mesh density and the viscous roll damping move the 1200 s heading by at most {max(moves):.1f}° "
              "and hardly change the roll (its maximum is mostly the wind heel); the resistance set-up is, as in calm "
              f"water, the assumption that moves the heading most ({abs(rows[-1][2] - rows[0][2]):.0f}°).", ""]
    return lines
