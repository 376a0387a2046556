"""The paper's §3.3 as its authors' code most likely ran it, beside the MMG standard set-up, and what each of
the set-up choices does to the free-heading drift (the independent check's choices, recomputed by shipsym)."""
from __future__ import annotations

import numpy as np

from ..analysis.equilibrium import self_propulsion_speed
from ..core.model import ShipModel
from ..solvers.simulate import simulate
from .common import PAPER_PSI_1200, PAPER_PSI_300, degrees_text, heading_deg, paper_rudder_area, scenario, value_at
from ..scenario.units import KNOT

#: an independent 3-DOF check made for this project (its own MMG, Holtrop-Mennen and sail code): psi at 300/600/1200 s
INDEPENDENT = {
    "base": (-7.6, -51.7, -207.0), "no_coriolis": (-6.4, -36.0, -155.0), "rudder": (-6.5, -39.0, -165.0),
    "both": (-5.6, -28.0, -123.0), "paper": (-4.7, -19.0, -84.0), "induced": (-9.0, -59.0, -211.0),
    "fast": (-11.6, -73.0, -230.0), "flat": (-4.8, -33.0, -184.0),
}


def _psi(model: ShipModel, p=None, initial=None) -> tuple[float, float, float]:
    """ψ at 300, 600 and 1200 s (deg)."""
    psi = heading_deg(simulate(model, p=p, initial=initial, progress=False).to_dataset()).to_dataset(name="psi")
    return tuple(value_at(psi, "psi", t) for t in (300.0, 600.0, 1200.0))


def setup_sensitivity() -> list[tuple[str, str, tuple[float, float, float]]]:
    """(label, key of INDEPENDENT, ψ at 300/600/1200 s) for each set-up choice, from the MMG standard with the
    table's sail drag; the rudder area is a parameter of one compiled model, the initial speed an initial state."""
    base = {"forces.sails.induced_drag": False}
    std = ShipModel(scenario("forced_heading_free", add=base))
    no_cor = ShipModel(scenario("forced_heading_free", add={**base, "forces.mmg_hull.added_mass_coriolis": False}))
    area = paper_rudder_area(std.scenario)
    big = {std.first_force("rudder").parameter("area"): area}
    sc = std.initial
    fast = sc.replace(velocity=dict(sc.velocity, u=19.6 * KNOT))
    return [
        ("MMG standard, sails with the table's drag", "base", _psi(std)),
        ("without the added-mass Coriolis terms", "no_coriolis", _psi(no_cor)),
        (f"rudder {area:.1f} m² (paper Table 1)", "rudder", _psi(std, std.parameter_values(big))),
        ("both", "both", _psi(no_cor, no_cor.parameter_values(big))),
        (
            "both and the MMG R'_0 resistance: the paper set-up",
            "paper",
            _psi(ShipModel(scenario("forced_heading_free_paper_setup"))),
        ),
        (
            "with the ORC induced drag (h_eff 50 m): the committed set-up",
            "induced",
            _psi(ShipModel(scenario("forced_heading_free"))),
        ),
        (
            "sails flattened to 0.62 (sails with the table's drag)",
            "flat",
            _psi(std, std.parameter_values({std.first_force("sails").parameter("flat"): 0.62})),
        ),
        ("starting at 19.6 kn (sails with the table's drag)", "fast", _psi(std, initial=fast)),
    ]


def paper_setup_section() -> list[str]:
    """The set-up's description and what each of its choices does (its runs sit in the key-numbers table)."""
    sc = scenario("forced_heading_free_paper_setup")
    u0 = sc.initial.velocity["u"]
    rpm = sc.force("propeller").inputs.speed.constant * 30 / np.pi
    trim = self_propulsion_speed(ShipModel(sc), u0) * 30 / np.pi
    lines = [
        "",
        "## §3.3 as the authors' code most likely ran it",
        "",
        "`forced_heading_*_paper_setup.yaml` (the key-numbers table's 'paper set-up' column): no MMG added-mass "
        f"Coriolis terms (the authors' xdyn of 2023 had none), the rudder area of the paper's Table 1 "
        f"({paper_rudder_area(sc):.1f} m²), the MMG R'_0 resistance (its self-propulsion speed at {u0 / KNOT:g} kn with the "
        f"sails is {trim:.2f} rpm, the paper's {rpm:g} rpm: a hypothesis, not a fact) and the sails' table drag "
        "without induced drag; each choice and its evidence are in the scenarios' descriptions.",
        "",
    ]
    rows = setup_sensitivity()
    lines += ["### What each set-up choice does to the free-heading drift (no waves)", "",
              "| set-up | ψ at 300 s | ψ at 600 s | ψ at 1200 s | independent check (300 / 600 / 1200 s) |",
              "| --- | --- | --- | --- | --- |"]
    for label, key, (a, b, c) in rows:
        i = INDEPENDENT[key]
        lines.append(f"| {label} | {a:.1f}° | {b:.1f}° | {c:.1f}° | {i[0]:g}° / {i[1]:g}° / {i[2]:g}° |")
    worst = max(abs(r[2][k] - INDEPENDENT[r[1]][k]) for r in rows for k in range(3))
    paper_row = next(r for r in rows if r[1] == "paper")[2]
    lines += [
        "",
        f"shipsym and the independent check (its own 3-DOF MMG, Holtrop-Mennen and sail code) agree "
        f"within {worst:.1f}° on every row. No single choice reaches the paper's {degrees_text(PAPER_PSI_1200)} at "
        f"1200 s; the paper set-up gives {paper_row[2]:.0f}° ({paper_row[0]:.1f}° at 300 s against the paper's "
        f"{degrees_text(PAPER_PSI_300)}). The independent check finds the ship course-unstable to port with the rudder "
        "fixed, so that small differences in the yaw balance grow: the drift is a sensitive measure of the set-up.",
        "",
    ]
    return lines
