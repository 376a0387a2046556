"""The report's section on the optimal rudder against the forcing (300 s and 1200 s horizons) and the rudder
design study: the `shipsym.report_sections` entry point of this package."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from shipsym.extend import committed_scenario as scenario
from shipsym.extend import save_figure, scenarios_dir


def _signed(value: float) -> str:
    return f"{value:.0f}".replace("-", "−")


def effective_lever_arm(rudder, x_G: float) -> float:
    """The rudder's yaw moment about G over its side force: [(x_R + a_H x_H) L − x_G (1 + a_H)] / (1 + a_H), m."""
    c = rudder.inputs.coef
    return ((c["x_R"] + c["a_H"] * c["x_H"]) * rudder.inputs.L - x_G * (1 + c["a_H"])) / (1 + c["a_H"])


def _comparison_figure(c, horizon: float) -> Figure:
    res = c.ocp
    fig = Figure(figsize=(11, 7))
    axes = fig.subplots(2, 2, sharex=True)
    t = res.t
    axes[0, 0].plot(t, np.degrees(res.psi()), label="optimal rudder")
    axes[0, 0].axhline(0, color="k", ls="--", lw=0.8, label="forced ψ = 0")
    axes[0, 0].set_ylabel("ψ [deg]")
    axes[0, 1].plot(t, np.degrees(res.rudder_angle()))
    axes[0, 1].set_ylabel("optimal rudder angle δ [deg]")
    pr, ym = c.forced_by(side_force=True), c.forced_by(side_force=False)
    axes[1, 0].plot(t, (c.ocp_rudder("Y") - pr.rudder_Y) / 1e3, label="optimal rudder: Y_R − Y_R(δ = 0)")
    axes[1, 0].plot(t, pr.mu / 1e3, "--", label="μ, perfect-rudder forcing")
    axes[1, 0].set_ylabel("side force [kN]")
    axes[1, 1].plot(t, (c.ocp_rudder("N") - pr.rudder_N) / 1e6, label="optimal rudder: N_R − N_R(δ = 0)")
    axes[1, 1].plot(t, pr.extra_force_N / 1e6, "--", label="perfect-rudder forcing: χ_rd μ")
    axes[1, 1].plot(t, ym.mu / 1e6, ":", label="μ, pure-yaw-moment forcing")
    axes[1, 1].set_ylabel("yaw moment at G [MN m]")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(f"Optimal rudder vs forcing, {horizon:.0f} s horizon")
    return fig


def ocp_section(out: Path) -> list[str]:
    from .compare import compare_with_forcing
    from .design import design_figure, rudder_design, smallest_area
    from .heading import load_ocp_spec

    spec = load_ocp_spec(scenarios_dir() / "ocp_heading_wind.yaml")
    lines = ["", "## Optimal rudder versus forcing (heading 0°, wind on the sails, no waves)", ""]
    moment_agreement = []
    for horizon in (300.0, 1200.0):
        c = compare_with_forcing(spec, horizon)
        res = c.ocp
        lines += [
            f"### Horizon {horizon:.0f} s: IPOPT {res.status}, {res.iterations} iterations, {res.solve_time:.1f} s",
            "",
            "| quantity | optimal rudder (mean) | forcing (mean) | RMS difference |",
            "| --- | --- | --- | --- |",
        ]
        for name, a, b, rms in c.table:
            fmt = lambda v: "" if v != v else f"{v:.3g}"  # noqa: E731
            lines.append(f"| {name.replace('|', chr(92) + '|')} | {fmt(a)} | {fmt(b)} | {fmt(rms)} |")
            if "chi_rd mu" in name:
                moment_agreement.append(abs(a - b) / abs(b))
        lines.append("")
        save_figure(_comparison_figure(c, horizon), out / f"ocp_vs_forcing_{horizon:.0f}s.png")
    ship = scenario("forced_heading_perfect_rudder")
    rudder = ship.first_force("rudder")
    arm = effective_lever_arm(rudder, float(ship.vessel.cog[0]))
    chi_rd = float(ship.forcing.T_tau_mu[5, 0])
    lines += [
        "The optimal rudder's side force follows μ of the perfect-rudder forcing closely, and so does its yaw "
        f"moment about G with χ_rd μ (within {100 * max(moment_agreement):.1f} % on the means): both hold the heading "
        "with a side force at the stern and the hull takes up the same drift. The residual is the real rudder's "
        "effective lever arm: with Y_R = −(1 + a_H) F_N and N_R = −(x_R + a_H x_H) L F_N about midship, the moment "
        f"about G over the side force is [(x_R + a_H x_H) L − x_G (1 + a_H)] / (1 + a_H) = {_signed(arm)} m against "
        f"χ_rd = {_signed(chi_rd)} m; the rudder's drag X_R (absent from the forcing) slows the ship slightly. The "
        "pure-yaw-moment forcing needs a markedly larger moment, because without a side force the ship does not take "
        "up the drift whose hull yaw moment helps the rudder — the paper's point that a pure moment is a poor model "
        "of a rudder.",
        "",
    ]
    areas = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 112.5]
    results = rudder_design(scenarios_dir() / "ocp_heading_wind.yaml", areas)
    save_figure(design_figure(results, rudder.inputs.max_angle), out / "rudder_design.png")
    best = smallest_area(results)
    lines += [f"## Rudder design study ({spec.horizon:.0f} s, `shipsym rudder-design`)", "",
              "| area [m²] | (a) forcing: max \\|δ\\| [deg] | (b) OCP: max \\|δ\\| [deg] | OCP: max \\|ψ\\| [deg] |",
              "| --- | --- | --- | --- |"]
    for r in results:
        need = (f"{np.degrees(r.forcing_max_delta):.2f}" if np.isfinite(r.forcing_max_delta)
                else f"> {np.degrees(rudder.inputs.max_angle):.0f} (cannot deliver μ)")
        lines.append(f"| {r.area:g} | {need} | {np.degrees(r.ocp_max_delta):.2f} | "
                     f"{np.degrees(r.ocp_max_heading_error):.3f} |")
    both = [
        r
        for r in results
        if np.isfinite(r.forcing_max_delta) and r.ocp_max_delta < rudder.inputs.max_angle * (1 - 1e-3)
    ]
    gap = max((abs(np.degrees(r.forcing_max_delta - r.ocp_max_delta)) for r in both), default=float("nan"))
    limits = f"±{np.degrees(rudder.inputs.max_angle):.0f}° and {np.degrees(rudder.inputs.rate):.2f}°/s"
    lines += ["", f"Smallest area holding |ψ| ≤ 1° within {limits}: {best:g} m² (of those studied)." if best
              else "No studied area holds |ψ| ≤ 1°.", "",
              "Method (a) asks the rudder to deliver the forcing force exactly at every instant, heading error zero, "
              "including the start-up transient; method (b) lets the heading err within the 1° band and saturates the "
              "rudder for a while, so it accepts smaller rudders. Where both are within the limits they agree to "
              f"{gap:.2f}° at most: the perfect-rudder forcing force is what the real rudder has to deliver.", ""]
    return lines


def sections() -> list[tuple[str, str, object]]:
    """(title, the title of the section it comes before, section(out) -> lines) of the report's OCP part."""
    return [("optimal rudder and rudder design", "validation against the MMG standard method's manoeuvres",
             ocp_section)]
