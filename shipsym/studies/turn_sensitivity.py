"""Which coefficients the KVLCC2's turning indices depend on: the normalised sensitivities d ln(index) /
d ln(coefficient) of the ±35° turns to the MMG hull coefficients, the rudder and the propeller, exact (forward
AD through the run), and their ranking."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.sensitivity import Sensitivities, sensitivities
from ..loading.scenario_file import load_scenario
from .common import scenarios_dir

#: the turns tabled
TURNS = ("kvlcc2_turning_35_stbd.yaml", "kvlcc2_turning_35_port.yaml")
#: the indices tabled
OF = ("advance", "transfer", "tactical_diameter", "time_to_90", "speed_ratio")
#: the parameters, by the force models' keys (a pattern stands for all it matches)
WRT = {"mmg_hull": ("X_*", "Y_*", "N_*", "R_0"), "rudder": ("area", "t_R", "a_H", "x_H", "gamma_R_*", "epsilon"),
       "propeller": ("speed", "wake_fraction")}
#: the turn's horizon: past 180 deg of heading change
T_END = 700.0  # s


def turn_sensitivities(name: str) -> Sensitivities:
    sc = load_scenario(scenarios_dir() / name)
    sc = sc.replace(simulation=sc.simulation.replace(t_end=T_END))
    wrt = [sc.force(model).parameter(key) for model, keys in WRT.items() for key in keys]
    return sensitivities(sc, OF, wrt)


def turn_sensitivity_section(out: Path) -> list[str]:
    results = {name: turn_sensitivities(name) for name in TURNS}
    first = results[TURNS[0]]
    lines = [
        "",
        "## Which coefficients the turning indices depend on",
        "",
        "Normalised sensitivities d ln(index) / d ln(parameter) of the ±35° turns (`shipsym sensitivity`: forward "
        "AD through the RK4 run at 0.1 s, the event-time correction included; checked against central "
        "differences of independent runs in the tests), for every MMG hull coefficient, the rudder's "
        "interaction coefficients and area, the propeller speed and wake fraction (parameters with a zero "
        "value, or no effect, left out). A value of -0.4 means 1 % more of the parameter gives 0.4 % less of "
        "the index. The zig-zags are not tabled: their reversals are decided between steps, not located as "
        "events, so their overshoots are not differentiable functions of the parameters.",
        "",
        "| parameter | " + " | ".join(f"{q} (stbd)" for q in OF) + " | tactical diameter (port) |",
        "| --- | " + " | ".join("---" for _ in OF) + " | --- |",
    ]
    port = results[TURNS[1]]
    k_td = OF.index("tactical_diameter")
    order = np.argsort(-np.abs(np.nan_to_num(first.normalised[k_td])))
    for j in order:
        row = first.normalised[:, j]
        if max(np.abs(np.nan_to_num(row)).max(), abs(np.nan_to_num(port.normalised[k_td, j]))) < 5e-4:
            continue
        lines.append(f"| {first.wrt[j]} | " + " | ".join(f"{v:+.3f}" for v in row) +
                     f" | {port.normalised[k_td, j]:+.3f} |")
    for name, s in results.items():
        ranked = ", ".join(f"{n} ({v:+.2f})" for n, v in s.ranking("tactical_diameter")[:5])
        side = "starboard" if "stbd" in name else "port"
        lines += ["", f"Tactical diameter, {side} turn ({s.values[k_td]:.3f} Lpp): the five that matter most are "
                      f"{ranked}."]
    return lines
