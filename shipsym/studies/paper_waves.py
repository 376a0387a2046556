"""The paper's §3.3 in wind and waves: nonlinear Froude-Krylov, radiation, diffraction (cf. Figs. 5–7)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..names import extra_force_name, forcing_force_name
from ..io.plotting import save_figure
from .common import PAPER_PSI_1200, PAPER_PSI_300, degrees_text, heading_deg, mean_over, run_case, scenario, value_at
from .figures import forces_figure, motions_figure


def waves_section(out: Path) -> list[str]:
    free = run_case("forced_heading_waves_free", out)
    yaw = run_case("forced_heading_waves_yaw_moment", out)
    rud = run_case("forced_heading_waves_perfect_rudder", out)
    save_figure(motions_figure({"heading free": free, "heading forced (yaw moment)": yaw},
                               "Heading free vs forced to 0° in wind and waves (cf. paper Fig. 5)"),
                out / "fig5_waves_heading_free_vs_forced.png")
    save_figure(motions_figure({"pure yaw moment": yaw, "perfect rudder (χ_rd = −170 m)": rud},
                               "Forced heading in wind and waves: two T_τμ (cf. paper Fig. 6)"),
                out / "fig6_waves_forced_heading_motions.png")
    save_figure(forces_figure({"pure yaw moment": yaw, "perfect rudder (χ_rd = −170 m)": rud},
                              "Forced heading in wind and waves: extra force (cf. paper Fig. 7)"),
                out / "fig7_waves_forced_heading_extra_force.png")
    psi = heading_deg(free).to_dataset(name="psi")
    waves = scenario("forced_heading_waves_free").environment.waves
    H, T, direction = (
        2 * float(waves.amplitude[0]),
        2 * np.pi / float(waves.omega[0]),
        np.degrees(float(waves.direction[0])),
    )
    panels = int(value_at(free, "nonlinear_hydrostatics_panels", 0.0))
    late = dict(time=slice(600, 1200))
    return [
        "",
        f"## §3.3 in wind and waves (regular wave T = {T:g} s, H = {H:g} m towards {direction:g}°)",
        "",
        f"Nonlinear hydrostatics and Froude-Krylov on the parametric hull mesh ({panels} triangles), radiation "
        "(state space fitted to the committed Capytaine database) and diffraction (Eq. 36), plus a viscous roll "
        "damping (the radiation roll damping of a ship is small).",
        "",
        "| quantity | paper | shipsym |",
        "| --- | --- | --- |",
        f"| ψ at 300 s, heading free | {degrees_text(PAPER_PSI_300)} | {value_at(psi, 'psi', 300.0):.1f}° |",
        f"| ψ at 1200 s, heading free | {degrees_text(PAPER_PSI_1200)} | {value_at(psi, 'psi', 1200.0):.1f}° |",
        f"| max \\|ψ\\| with the heading forced | 0 | {np.degrees(np.abs(yaw.psi).max()):.1e}° |",
        f"| heave, standard deviation 600–1200 s (forced heading) | Fig. 5 | {float(yaw.z.sel(**late).std()):.3f} m |",
        f"| roll, max 600–1200 s (forced heading) | Fig. 5 | {np.degrees(float(np.abs(yaw.phi.sel(**late)).max())):.2f}° |",
        f"| pitch, max 600–1200 s (forced heading) | Fig. 5 | {np.degrees(float(np.abs(yaw.theta.sel(**late)).max())):.2f}° |",
        f"| mean yaw moment 600–1200 s (pure yaw moment) | Fig. 7 | {mean_over(yaw, extra_force_name('N'), 600, 1200) / 1e6:.2f} MN m |",
        f"| mean side force μ 600–1200 s (perfect rudder) | Fig. 7 | {mean_over(rud, forcing_force_name('psi'), 600, 1200) / 1e3:.1f} kN |",
        f"| max \\|y\\| difference, yaw moment vs perfect rudder | hardly visible | {float(np.abs(yaw.y - rud.y).max()):.1f} m |",
        "",
        "As without waves, the free heading drifts towards the wind faster than in the paper; the wave adds the "
        "first-order heave, roll and pitch motions but little mean yaw moment. The departures listed above (hull "
        "lines and resistance, sail height, initial speed) explain the difference; the hull mesh here is the "
        "parametric KVLCC2-like form, not the model's lines.",
        "",
    ]
