"""The KVLCC2 from main particulars only (`shipsym vessel estimate`) beside its captive-test model (Yasukawa &
Yoshimura 2015) and the free-running tests: coefficients, ±35° turns, ±10°/10° and ±20°/20° zig-zags."""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..analysis.indices import LABELS
from ..analysis.manoeuvres import indices
from ..analysis.equilibrium import self_propulsion_speed
from ..core.model import ShipModel
from ..estimate.particulars import read_particulars
from ..estimate.regressions import mass_coefficient
from ..estimate.vessel import estimate_vessel, vessel_file_text
from ..loading.scenario_file import load_edited, load_scenario
from ..solvers.simulate import simulate
from .common import scenarios_dir
from .validation import PUBLISHED

#: the coefficients tabled, by force model
COEFFICIENTS = {
    "mmg_hull": ("m_x", "m_y", "J_z", "R_0", "X_vv", "X_vr", "X_rr", "X_vvvv", "Y_v", "Y_r", "Y_vvv", "Y_vvr",
                 "Y_vrr", "Y_rrr", "N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr"),
    "propeller": ("wake_fraction", "thrust_deduction"),
    "rudder": ("t_R", "a_H", "x_H", "gamma_R_negative", "gamma_R_positive", "l_R", "epsilon", "kappa", "f_alpha"),
}
#: the estimates tabled, by `--method`, and their column titles
METHODS = {"kijima": "Kijima et al.", "yoshimura": "Yoshimura & Masumoto", "clarke": "Clarke et al. (linear)"}
#: the manoeuvres: (full-scale scenario, edits that make it the one named in PUBLISHED)
MANOEUVRES = {
    "turning_35_stbd": ("kvlcc2_turning_35_stbd.yaml", {}),
    "turning_35_port": ("kvlcc2_turning_35_port.yaml", {}),
    "zigzag_10_stbd": ("kvlcc2_zigzag_10_stbd.yaml", {}),
    "zigzag_10_port": ("kvlcc2_zigzag_10_stbd.yaml", {"forces.rudder.command.first": "port"}),
    "zigzag_20_stbd": ("kvlcc2_zigzag_20_stbd.yaml", {}),
    "zigzag_20_port": ("kvlcc2_zigzag_20_stbd.yaml", {"forces.rudder.command.first": "port"}),
}


def _value(scenario, kind: str, key: str) -> float:
    f = scenario.force(kind)
    inputs = f.inputs
    if kind == "mmg_hull":
        return inputs.R0 if key == "R_0" else inputs.coef[key]
    if kind == "propeller":
        return {"wake_fraction": inputs.w_P0, "thrust_deduction": inputs.t_P}[key]
    return inputs.coef[key]


def hull_stability_index(c: dict[str, float], m: float, x_G: float) -> float:
    """The hull's own linear course-stability index C'_H = Y'_v (N'_r - m' x'_G) - N'_v (Y'_r - m' - m'_x) (MMG,
    at midship; rudder and propeller left out): larger is more course-stable."""
    return c["Y_v"] * (c["N_r"] - m * x_G) - c["N_v"] * (c["Y_r"] - m - c["m_x"])


def _runs(vessel: Path | None, rpm: float | None) -> dict[str, dict[str, float]]:
    out = {}
    for name, (file, edits) in MANOEUVRES.items():
        sets = dict(edits)
        if vessel is not None:
            sets |= {"vessel.file": str(vessel), "forces.propeller.speed": f"{rpm} rpm"}
        sc = load_edited(scenarios_dir() / file, set=sets) if sets else load_scenario(scenarios_dir() / file)
        out[name] = indices(simulate(ShipModel(sc), progress=False).to_dataset()).values
    return out


def estimate_section(out: Path) -> list[str]:
    particulars_file = scenarios_dir() / "vessels" / "kvlcc2_particulars.yaml"
    p = read_particulars(particulars_file)
    data = out / "data"
    data.mkdir(parents=True, exist_ok=True)
    files, warned = {}, {}
    for method in METHODS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # kept on the estimate and stated below
            v = estimate_vessel(p, method)
        warned[method] = v.warnings
        files[method] = data / f"kvlcc2_estimated_{method}.yaml"
        files[method].write_text(vessel_file_text(v), encoding="utf-8")
    captive = load_scenario(scenarios_dir() / "kvlcc2_turning_35_stbd.yaml")
    est = {m: load_edited(scenarios_dir() / "kvlcc2_turning_35_stbd.yaml", set={"vessel.file": str(f)})
           for m, f in files.items()}
    speed = captive.initial.velocity["u"]
    rpm = {m: self_propulsion_speed(ShipModel(sc), speed) * 30 / np.pi for m, sc in est.items()}
    titles = " | ".join(METHODS.values())
    lines = [
        "",
        "## The KVLCC2 from main particulars only (`shipsym vessel estimate`)",
        "",
        "`scenarios/vessels/kvlcc2_particulars.yaml` (Lpp, B, d, C_b, LCB, KG, rudder, propeller, 15.5 kn) → "
        "`shipsym vessel estimate`: hull derivatives by Kijima et al. (1990; `--method kijima`), by Yoshimura & "
        "Masumoto (2011; `--method yoshimura`, the fine hulls' regressions with cubic terms and their own "
        "interaction coefficients) or Kijima's with the linear ones by Clarke et al. 1983 (`--method clarke`); "
        "added masses by Clarke et al., surge derivatives by Yoshimura & Masumoto, interaction coefficients by "
        "Kijima et al. (except `yoshimura`), Fujii's f_alpha, Taylor's wake, R'_0 by Holtrop & Mennen at 15.5 kn. "
        "Beside the captive-test coefficients of `vessels/kvlcc2.yaml` (Yasukawa & Yoshimura 2015). Kijima's "
        "|v'|v' and |r'|r' terms are not tabled (no captive counterpart; his cubic terms are zero).",
        "",
        f"| coefficient | captive (YY2015) | {titles} | Kijima / captive |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    ratios = {}
    for kind, keys in COEFFICIENTS.items():
        for key in keys:
            c = _value(captive, kind, key)
            values = [_value(est[m], kind, key) for m in METHODS]
            ratio = values[0] / c if c != 0 and values[0] != 0 else float("nan")  # 0: not in Kijima's form
            ratios[key] = ratio
            lines.append(f"| {kind}.{key} | {c:.4g} | " + " | ".join(f"{x:.4g}" for x in values)
                         + (f" | {ratio:.2f} |" if np.isfinite(ratio) else " | — |"))
    m = mass_coefficient(p)
    x_G = captive.vessel.cog[0] / p.lpp
    index = {name: hull_stability_index({k: _value(s, "mmg_hull", k) for k in ("Y_v", "Y_r", "N_v", "N_r", "m_x")},
                                        m, x_G)
             for name, s in (("captive", captive), *est.items())}
    lines += [
        "",
        "Propeller at each model's self-propulsion point at 15.5 kn: captive "
        f"{captive.force('propeller').inputs.speed.constant * 30 / np.pi:.2f} rpm, "
        + ", ".join(f"{METHODS[m].split()[0]} {rpm[m]:.2f} rpm" for m in METHODS)
        + f" (the estimate's R'_0, {_value(est['kijima'], 'mmg_hull', 'R_0'):.4f}, is Holtrop & Mennen's "
        f"full-scale resistance; the captive {_value(captive, 'mmg_hull', 'R_0'):.3f} is the 7 m model's, whose "
        "skin friction is larger at its Reynolds number).",
        "",
        f"| manoeuvre | index | captive model | {titles} | free running (MARIN, model) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    runs = {"captive": _runs(None, None), **{mth: _runs(files[mth], rpm[mth]) for mth in files}}
    for name, published in PUBLISHED.items():
        for key, (_, free) in published.items():
            lines.append(f"| {name.replace('_', ' ')} | {LABELS[key]} | {runs['captive'][name][key]:.2f} | "
                         + " | ".join(f"{runs[m][name][key]:.2f}" for m in METHODS) + f" | {free:g} |")
    td = {k: runs[k]["turning_35_stbd"]["tactical_diameter"] for k in runs}
    over = {k: runs[k]["zigzag_10_stbd"]["first_overshoot"] for k in runs}
    lines += [
        "",
        f"The hull's own course-stability index C'_H = Y'_v (N'_r − m' x'_G) − N'_v (Y'_r − m' − m'_x) is "
        f"{index['captive']:.4f} with the captive coefficients, {index['kijima']:.4f} with Kijima's, "
        f"{index['yoshimura']:.4f} with Yoshimura & Masumoto's and {index['clarke']:.4f} with Clarke's: the "
        f"estimates make the hull more course-stable (Kijima's |Y'_v| is {ratios['Y_v']:.2f} times the captive "
        f"one), so the estimated ship turns wider (+35° tactical diameter {td['kijima']:.2f} L, "
        f"{td['yoshimura']:.2f} L and {td['clarke']:.2f} L against {td['captive']:.2f} L) and overshoots less "
        f"(10°/10° first overshoot {over['kijima']:.1f}°, {over['yoshimura']:.1f}° and {over['clarke']:.1f}° "
        f"against {over['captive']:.1f}°; the free-running model overshot more still; its values are the 7 m "
        "model's, at another Reynolds number and propeller loading, tabled as the reference the captive model "
        "reproduces at model scale in the validation section). The KVLCC2 (C_b "
        f"{p.block_coefficient:.2f}, C_b B/L {p.block_coefficient * p.beam / p.lpp:.3f}) is just inside the limits "
        "beyond which Kijima & Nakiri (2003) report imprecise predictions for full ships (C_b 0.83, C_b B/L 0.155) "
        "and far outside Yoshimura & Masumoto's fine hulls (C_b 0.51 … 0.65): their column is an extrapolation, "
        "shown for what it is, and the surge derivatives every method takes from them are extrapolated too. "
        "The warnings `vessel estimate` gives (written into each file): "
        + "; ".join(f"{m}: " + (" / ".join(w.split(" (used for")[0] for w in warned[m]) or "none")
                    for m in METHODS)
        + ". The estimate is a design-stage start, not a substitute for captive tests of a full hull.",
        "",
    ]
    return lines
