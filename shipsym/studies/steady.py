"""Steady states, course stability and the sailing polar: the §3.3 ship linearised about its settled
straight course, its drift against the linear prediction, the calm-water KVLCC2's spirals, and the polar."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.equilibrium import solve_equilibrium
from ..analysis.polar import FURLED, NO_STEADY_STATE, RUDDER_LIMIT, compute_polar, load_polar_spec
from ..analysis.stability import (
    DIEUDONNE_FINE_STEP,
    analyse_stability,
    exponential_growth_rate,
    linear_response,
    LinearModel,
    linearisations,
    modal_amplitude,
    with_fixed_rudder,
)
from ..core.model import ShipModel
from ..io.plotting import polar_figure, save_figure, spiral_figure
from ..io.results import write_netcdf
from ..loading.scenario_file import load_scenario
from ..solvers.base import TimeGrid
from ..solvers.rk4 import RK4
from ..solvers.simulate import prepare, simulate
from .common import scenarios_dir
from ..scenario.units import KNOT

#: the window over which the drift's growth rate is fitted (the issue's "first 300 s")
FIT_WINDOW = 300.0  # s


def _drift_from_equilibrium(eq, lin, t_end: float):
    """The free §3.3 ship started in its straight-course steady state with the rudder at 0: heading change of
    the nonlinear run and of the linearised model (all modes) at 1 s intervals, and the run's amplitude of
    the course mode."""
    model = eq.model
    command = model.first_force("rudder").parameter("command_angle")
    p = eq.p.copy()
    p[model.parameters.index(command)] = 0.0
    grid = TimeGrid.between(0.0, t_end, 1.0)
    res = prepare(model, solver=RK4(dt=model.simulation.dt), grid=grid).run(p=p, s0=eq.s)
    t = grid.times
    psi = res["psi"] - eq["psi"]
    psi_lin = linear_response(lin, [-eq.solved[command], 0.0], t)[:, lin.states.index("psi")]
    S, Y = res.states, res.outputs
    linear = LinearModel(model)
    amplitude = modal_amplitude(lin, lin.modes[0], linear.states_of(S, Y) - linear.state_of(eq))
    return t, psi, psi_lin, amplitude


def _modes_table(lin, count: int) -> list[str]:
    lines = ["| mode | eigenvalue [1/s] | time to double / halve [s] | period [s] |", "| --- | --- | --- | --- |"]
    for m in lin.modes[:count]:
        ev = f"{m.eigenvalue.real:.4g}" + (f" ± {abs(m.eigenvalue.imag):.4g}i" if m.eigenvalue.imag else "")
        if m.eigenvalue.imag < 0:
            continue  # the conjugate is listed with its partner
        t2 = (f"doubles in {m.time_to_double:.0f}" if m.growth_rate > 0 else
              f"halves in {m.time_to_halve:.1f}" if m.growth_rate < 0 else "neutral")
        lines.append(f"| {m.name} | {ev} | {t2} | {m.period:.1f} |" if np.isfinite(m.period) else
                     f"| {m.name} | {ev} | {t2} | – |")
    return lines


def steady_section(out: Path) -> list[str]:
    free = with_fixed_rudder(load_scenario(scenarios_dir() / "forced_heading_free.yaml"))
    model = ShipModel(free)
    eq = solve_equilibrium(model, solve=("rudder",))
    (lin,) = linearisations(eq)
    c = lin.course
    nd = c.nondimensional()
    Y_v, N_r, K_nd, T_nd = c.derivatives["Y'_v"], c.derivatives["N'_r"], nd["K'"], nd["T'"]
    unstable = lin.modes[0]
    t, psi, psi_lin, amplitude = _drift_from_equilibrium(eq, lin, FIT_WINDOW)
    fit_run, fit_lin = exponential_growth_rate(t, psi), exponential_growth_rate(t, psi_lin)
    fit_mode = exponential_growth_rate(t, amplitude)
    half = t <= FIT_WINDOW / 2
    fit_mode_early = exponential_growth_rate(t[half], amplitude[half])
    scenario_run = ShipModel(load_scenario(scenarios_dir() / "forced_heading_free.yaml"))
    res = simulate(scenario_run, t_end=FIT_WINDOW, progress=False)
    fit_scenario = exponential_growth_rate(res.t, res["psi"])
    at = [100, 200, 300]
    command = eq.model.first_force("rudder").parameter("command_angle")
    lines = [
        "",
        "## Steady states, course stability and the sailing polar",
        "",
        "`shipsym equilibrium`, `shipsym stability` and `shipsym polar` on the same symbolic model: Newton on its "
        "exact Jacobian, the linearisation by CasADi's exact derivatives.",
        "",
        "### The §3.3 ship about its settled straight course",
        "",
        f"`forced_heading_free.yaml` (10 m/s wind from the port beam, 99 rpm): the straight course at heading 0° is "
        f"a steady state at {eq['u'] / KNOT:.2f} kn with the rudder at {np.degrees(eq.solved[command]):.3f}° "
        f"(drift {np.degrees(np.arctan2(-eq['v'], eq['u'])):.3f}°, heel {np.degrees(eq['phi']):.3f}°; relative residual "
        f"{eq.residual:.0e}). With the rudder held there, its linearisation (states z, φ, θ, ψ, u, v, w, p, q, r, "
        f"rudder angle) has these modes:",
        "",
    ]
    lines += _modes_table(lin, len(lin.modes))
    lines += [
        "",
        f"The sway–yaw (course) mode grows at {unstable.growth_rate:.5f} 1/s (doubling in "
        f"{unstable.time_to_double:.0f} s); the 3-DOF criterion agrees: C' = {c.C_prime:.4f} < 0 "
        f"(Y'_v {Y_v:.4f}, N'_r {N_r:.4f} at G), "
        f"Nomoto K' = {K_nd:.3f}, T' = {T_nd:.2f} (negative: unstable). The slow real mode at "
        f"{lin.modes[1].eigenvalue.real:.5f} 1/s is the heading's weathervane response to the wind (ψ is a state "
        "because the sails' force depends on it).",
        "",
        "Does the linearisation predict the drift? The free ship started in that steady state with the rudder "
        "back at 0° (the paper's case, from its settled speed), against the linear response of the same "
        "linearisation to the rudder step (all modes):",
        "",
        "| t [s] | ψ nonlinear [deg] | ψ linearised [deg] |",
        "| --- | --- | --- |",
    ]
    for k in at:
        lines.append(f"| {k} | {np.degrees(psi[k]):.2f} | {np.degrees(psi_lin[k]):.2f} |")
    lines += [
        "",
        f"An exponential a + b e^(λt) fitted over the first {FIT_WINDOW:.0f} s gives λ = {fit_run:.5f} 1/s for the "
        f"nonlinear run and {fit_lin:.5f} 1/s for the linearised model ({100 * (fit_lin / fit_run - 1):+.1f} %): the "
        f"linearisation predicts the drift. The heading's fitted λ is not the eigenvalue "
        f"({unstable.growth_rate:.5f} 1/s) because over 300 s the growing mode has not yet outgrown the "
        "others (the weathervane and surge modes, time constants of a few hundred seconds). The run's "
        "departure projected on the course mode (its left eigenvector) isolates it: that amplitude grows at "
        f"{fit_mode:.5f} 1/s over the first {FIT_WINDOW:.0f} s ({100 * (fit_mode / unstable.growth_rate - 1):+.1f} % "
        f"from the eigenvalue; {fit_mode_early:.5f} 1/s over the first {FIT_WINDOW / 2:.0f} s, "
        "before the nonlinearity of a growing turn slows it). The scenario itself "
        f"starts at 15 kn, not the settled {eq['u'] / KNOT:.1f} kn, and accelerates while it drifts: its first "
        f"{FIT_WINDOW:.0f} s fit λ = {fit_scenario:.5f} 1/s.",
        "",
    ]
    lines += _calm_spirals(out)
    lines += _polar(out)
    return lines


def _calm_spirals(out: Path) -> list[str]:
    sc = load_scenario(scenarios_dir() / "kvlcc2_turning_35_stbd.yaml")
    rudder = sc.force("rudder")
    rows = []
    analyses = {}
    for factor in (1.0, 2.0):
        edited = sc.with_force(rudder.replace(geom={**rudder.inputs.geom, "area": rudder.inputs.geom["area"] * factor}))
        a = analyses[factor] = analyse_stability(edited, spiral=True)
        sides = {lin.side: lin for lin in a.linearisations}
        rows.append((factor, sides, a))
    U = analyses[1.0].equilibrium["u"]
    save_figure(
        spiral_figure(
            analyses[1.0].reverse,
            analyses[1.0].dieudonne,
            f"KVLCC2 in calm water, {U / KNOT:.1f} kn approach: spiral tests",
        ),
        out / "kvlcc2_spiral.png",
    )
    lines = ["### Course stability of the KVLCC2 in calm water", "",
             f"`kvlcc2_turning_35_stbd.yaml`'s ship on a straight course at {U / KNOT:.1f} kn (MMG R'_0). The straight "
             "course sits on a kink of the MMG model (γ_R and the propeller wake switch at β = 0), so each side has "
             "its own linearisation; the spirals test what the criterion says (`kvlcc2_spiral.png`).", "",
             "| rudder area | side | C' | course mode [1/s] | Nomoto K' | Nomoto T' | reverse-spiral loop [deg] | "
             "Dieudonné loop [deg] |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for factor, sides, a in rows:
        for side in ("starboard", "port"):
            lin = sides[side]
            nd = lin.course.nondimensional()
            K_nd, T_nd = nd["K'"], nd["T'"]
            course = max((m for m in lin.modes if "sway" in m.name), key=lambda m: m.growth_rate)
            lines.append(f"| {factor:g} × {rudder.inputs.geom['area']:.1f} m² | {side} | {lin.course.C_prime:+.5f} | "
                         f"{course.growth_rate:+.5f} | {K_nd:.2f} | {T_nd:.2f} | "
                         f"{np.degrees(a.reverse.loop_width):.3f} | {np.degrees(a.dieudonne.loop_width):.3f} |")
    a1 = rows[0][2]
    unstable = [side for side, lin in rows[0][1].items() if not lin.course.stable]
    doubled_stable = all(lin.course.stable for lin in rows[1][1].values())
    verdict = ("course-stable" if not unstable else "course-unstable to " + " and to ".join(unstable) +
               (" only" if len(unstable) == 1 else ""))
    lines += [
        "",
        f"The KVLCC2 is {verdict} (C' < 0 on the unstable side; γ_R is {rudder.inputs.coef['gamma_R_negative']:g} "
        f"for β_R < 0 against {rudder.inputs.coef['gamma_R_positive']:g}): a hysteresis loop of "
        f"{np.degrees(a1.reverse.loop_width):.2f}° in the reverse spiral (exact, from steady states) and "
        f"{np.degrees(a1.dieudonne.loop_width):.2f}° in the simulated Dieudonné spiral ({DIEUDONNE_FINE_STEP:g}° "
        "steps, so its jumps overshoot the loop's edges). With twice the rudder area "
        f"{'both sides are stable' if doubled_stable else 'a side is still unstable'} and the loops are "
        f"{np.degrees(rows[1][2].reverse.loop_width):.3f}° and {np.degrees(rows[1][2].dieudonne.loop_width):.3f}°.",
        "",
    ]
    return lines


def _polar(out: Path) -> list[str]:
    spec = load_polar_spec(scenarios_dir() / "kvlcc2_sails_polar.yaml")
    ds = compute_polar(spec)
    write_netcdf(ds, out / "data" / f"{spec.name}.nc")
    save_figure(polar_figure(ds), out / "kvlcc2_sails_polar.png")
    st = ds["status"].values
    lines = [
        "### Sailing polar of the §3.3 ship",
        "",
        f"`scenarios/kvlcc2_sails_polar.yaml` (`kvlcc2_sails_polar.png`): {ds.sizes['tws']} TWS × {ds.sizes['twa']} "
        f"TWA × {ds.sizes['condition']} conditions, {st.size} steady states, largest residual "
        f"{float(ds['residual'].max()):.0e}; {int((st == FURLED).sum())} with the sails furled (they would cost "
        f"power: head winds, or a following wind slower than the ship), {int((st == RUDDER_LIMIT).sum())} beyond "
        f"the rudder's limit, {int((st == NO_STEADY_STATE).sum())} without a steady state (all at TWA "
        f"{', '.join(f'{np.degrees(a):.0f}°' for a in np.unique(ds['twa'].values[np.nonzero(st == NO_STEADY_STATE)[2]]))}: "
        "the sail table's lift changes side with the apparent wind from dead astern). Power saving at the service "
        "speed, and the speed at 99 rpm:",
        "",
    ]
    twas = [30, 60, 90, 120, 150]
    lines += ["| TWS [m/s] | " + " | ".join(f"saving at {a}° [%]" for a in twas) + " | " +
              " | ".join(f"speed at {a}°, 99 rpm [kn]" for a in (60, 90, 120)) + " |",
              "| --- " * (1 + len(twas) + 3) + "|"]
    for tws in (5.0, 10.0, 15.0, 20.0):
        saving = [100 * float(ds["power_saving"].sel(condition="15.5 kn", tws=tws, twa=np.radians(a))) for a in twas]
        speed = [float(ds["speed"].sel(condition="99 rpm", tws=tws, twa=np.radians(a))) / KNOT for a in (60, 90, 120)]
        lines.append(f"| {tws:g} | " + " | ".join(f"{v:.1f}" for v in saving) + " | " +
                     " | ".join(f"{v:.2f}" for v in speed) + " |")
    best = ds["power_saving"].sel(condition="15.5 kn")
    i, j = np.unravel_index(np.nanargmax(best.values), best.shape)
    bare = float(ds["power_without_sails"].sel(condition="15.5 kn").values[i, j])
    lines += [
        "",
        f"Without sails the ship needs {bare / 1e6:.1f} MW at 15.5 kn (B-series K_Q); the largest saving, "
        f"{100 * float(best.values[i, j]):.0f} %, is at TWS {float(ds.tws[i]):g} m/s, TWA "
        f"{np.degrees(float(ds.twa[j])):.0f}°, with {np.degrees(float(ds['rudder_angle'].sel(condition='15.5 kn').values[i, j])):.1f}° "
        f"of rudder and {np.degrees(float(ds['drift_angle'].sel(condition='15.5 kn').values[i, j])):.2f}° of leeway.",
        "",
    ]
    return lines
