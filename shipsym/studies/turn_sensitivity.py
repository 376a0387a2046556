"""Which coefficients the KVLCC2's manoeuvre indices depend on: the normalised sensitivities d ln(index) /
d ln(coefficient) of the ±35° turns to the MMG hull coefficients, the rudder and the propeller (forward AD
through the RK4 run), and of the 10°/10° and 20°/20° zig-zags' overshoots to the coefficients that matter
(forward AD through the batch integrator, whose reversals are located as events), and their ranking."""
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
#: the zig-zags tabled, and the parameters (the turn's most important, and the sway derivatives)
ZIGZAGS = ("kvlcc2_zigzag_10_stbd.yaml", "kvlcc2_zigzag_20_stbd.yaml")
ZIGZAG_WRT = {"rudder": ("epsilon", "area", "gamma_R_positive", "gamma_R_negative", "a_H"),
              "mmg_hull": ("N_v", "N_r", "N_vvr", "Y_v", "Y_r"), "propeller": ("speed", "wake_fraction")}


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
        "## Which coefficients the manoeuvre indices depend on",
        "",
        "Normalised sensitivities d ln(index) / d ln(parameter) of the ±35° turns (`shipsym sensitivity`: forward "
        "AD through the RK4 run at 0.1 s, the event-time correction included; checked against central "
        "differences of independent runs in the tests), for every MMG hull coefficient, the rudder's "
        "interaction coefficients and area, the propeller speed and wake fraction (parameters with a zero "
        "value, or no effect, left out). A value of -0.4 means 1 % more of the parameter gives 0.4 % less of "
        "the index.",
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
    zig = {name: zigzag_sensitivities_of(name) for name in ZIGZAGS}
    angles = {name: f"{z.values[0]:g}" for name, z in zig.items()}
    labels = {name: f"{a}°/{a}°" for name, a in angles.items()}
    lines += ["", "The zig-zags' overshoots (starboard first), by forward AD through the batch integrator's DOPRI5 "
              "(the reversals located as events, the step control included; checked against central differences "
              "of the batch's runs in the tests):", "",
              "| parameter | " + " | ".join(f"{labels[n]} {q.replace('_', ' ')} ({s.values[i]:.2f}°)"
                                           for n, s in zig.items() for i, q in enumerate(s.of) if i) + " |",
              "| --- | " + " | ".join("---" for s in zig.values() for _ in s.of[1:]) + " |"]
    z0 = zig[ZIGZAGS[0]]
    for j in np.argsort(-np.abs(np.nan_to_num(z0.normalised[1]))):
        lines.append(f"| {z0.wrt[j]} | " + " | ".join(f"{s.normalised[i, j]:+.3f}" for s in zig.values()
                                                      for i in range(1, len(s.of))) + " |")
    ranked = ", ".join(f"{n} ({v:+.2f})" for n, v in z0.ranking("first_overshoot")[:5])
    lines += ["", f"10°/10° first overshoot: the five that matter most are {ranked}."]
    return lines


def zigzag_sensitivities_of(name: str) -> Sensitivities:
    sc = load_scenario(scenarios_dir() / name)
    wrt = [sc.force(model).parameter(key) for model, keys in ZIGZAG_WRT.items() for key in keys]
    return sensitivities(sc, ("rudder_angle", "first_overshoot", "second_overshoot"), wrt)
