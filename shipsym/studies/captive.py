"""The virtual towing tank: the captive programme of the KVLCC2 model, the MMG coefficients
identified back from it, the turning circle they give, and the 6-DOF ship with radiation memory."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from ..analysis.indices import LABELS
from ..analysis.manoeuvres import indices
from ..captive.identify import HULL_N, HULL_X, HULL_Y, Identification, identify
from ..captive.programme import load_captive_spec
from ..captive.run import run_programme
from ..core.model import ShipModel
from ..forces.mmg_hull import U_REGULARISATION
from ..io.plotting import captive_figure, save_figure
from ..io.results import write_netcdf
from ..loading.scenario_file import load_edited, load_scenario
from ..solvers.simulate import simulate
from .common import scenarios_dir

RUDDER = ("t_R", "a_H", "x_H", "gamma_R_negative", "gamma_R_positive", "l_R")


def _vessel_models() -> dict:
    return yaml.safe_load((scenarios_dir() / "vessels" / "kvlcc2.yaml").read_text())["models"]


def _table(ident: Identification, other: Identification | None, labels: tuple[str, str]) -> list[str]:
    vessel = _vessel_models()
    head = f"| coefficient | vessel file | {labels[0]} | diff. |"
    rule = "| --- | --- | --- | --- |"
    if other is not None:
        head += f" {labels[1]} | diff. |"
        rule += " --- | --- |"
    lines = [head, rule]
    names = [("mmg_hull", n) for n in ("m_x", "m_y", "J_z") + HULL_X + HULL_Y + HULL_N] + [
        ("rudder", n) for n in RUDDER
    ]
    for block, name in names:
        ref = vessel[block][name]
        row = f"| {name} | {ref:g} |"
        for ident_ in (ident, other) if other is not None else (ident,):
            coefs = ident_.hull if block == "mmg_hull" else ident_.rudder
            value = coefs[name].value
            row += f" {value:.5g} | {100 * (value / ref - 1):+.3f} % |"
        lines.append(row)
    return lines


def captive_section(out: Path) -> list[str]:
    spec = load_captive_spec(scenarios_dir() / "kvlcc2_captive.yaml")
    ds = run_programme(spec)
    write_netcdf(ds, out / "data" / f"{spec.name}.nc")
    save_figure(captive_figure(ds), out / "kvlcc2_captive.png")
    ident = identify(ds, source=f"{spec.name}.nc")
    rad_spec = load_captive_spec(scenarios_dir() / "kvlcc2_captive_radiation.yaml")
    rad = run_programme(rad_spec)
    write_netcdf(rad, out / "data" / f"{rad_spec.name}.nc")
    save_figure(captive_figure(rad), out / "kvlcc2_captive_radiation.png")
    rad_ident = identify(rad, source=f"{rad_spec.name}.nc")
    kinds = {k: int((ds["type"].values == k).sum()) for k in dict.fromkeys(ds["type"].values)}
    drift = ds.isel(test=np.nonzero((ds["type"].values == "static_drift"))[0])
    big = drift.isel(test=int(np.argmax(np.abs(drift["drift_angle"].values))))
    lines = [
        "",
        "## Virtual towing tank: captive tests and identification",
        "",
        f"`scenarios/kvlcc2_captive.yaml` (`kvlcc2_captive.png`): {ds.sizes['test']} captive tests of the KVLCC2 "
        f"model (L = {spec.length:.2f} m) on the carriage by the forcing method — "
        + ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in kinds.items())
        + f" — heave and pitch free (at {np.degrees(float(big['drift_angle'])):.0f}° drift the model sinks "
        f"{1e6 * float(big['sinkage']):.3g} µm — the MMG model has no vertical hydrodynamic force — and trims "
        f"{np.degrees(float(big['trim'])):.4f}° under the moment of the lateral forces acting below G), roll held. The "
        "hydrodynamic force is the rig force with the model's rigid-body inertia taken off; `shipsym identify` "
        "fits the MMG coefficients back:",
        "",
    ]
    lines += _table(ident, rad_ident, ("identified, model", "identified, full scale with radiation"))
    worst = max(
        abs(c.value / _vessel_models()[b][n] - 1)
        for b, coefs in (("mmg_hull", ident.hull), ("rudder", ident.rudder))
        for n, c in coefs.items()
    )
    lines += [
        "",
        f"At model scale every coefficient comes back within {100 * worst:.3f} % (the MMG model regularises U "
        f"by {U_REGULARISATION:g} sqrt(gL), which is what is left); the free heave and pitch change nothing because the MMG "
        "hull force does not depend on sinkage or trim. With the committed ship's turning circle:",
        "",
    ]
    path = scenarios_dir() / "yy2015" / "kvlcc2_turning_35_stbd.yaml"
    original = indices(simulate(ShipModel(load_scenario(path)), progress=False).to_dataset()).values
    values = ident.values()
    add = {f"forces.mmg_hull.{k}": float(v) for k, v in values["mmg_hull"].items()}
    add.update({f"forces.rudder.{k}": float(v) for k, v in values["rudder"].items()})
    again = indices(simulate(ShipModel(load_edited(path, add=add)), progress=False).to_dataset()).values
    lines += ["| 35° turn, 7 m model | vessel file | identified coefficients | diff. |", "| --- | --- | --- | --- |"]
    for key in ("advance", "tactical_diameter"):
        lines.append(
            f"| {LABELS[key]} | {original[key]:.4f} | {again[key]:.4f} | {100 * (again[key] / original[key] - 1):+.4f} % |"
        )
    m_y = rad_ident.hull["m_y"].value
    shift = rad_ident.hull["X_vr"].value - _vessel_models()["mmg_hull"]["X_vr"]
    lines += [
        "",
        f"`scenarios/kvlcc2_captive_radiation.yaml` (`kvlcc2_captive_radiation.png`): the full-scale ship of "
        "`kvlcc2_radiation_calm.yaml`, whose sway and yaw added masses come from the Capytaine database "
        "(A(∞) and the state-space memory; the MMG m_y and J_z set to 0), heave and pitch free. The hull "
        f"and rudder coefficients come back as before except X'_vr, off by {shift:+.4f} = −m'_y "
        f"({-m_y:+.4f}): the radiation model, without forward-speed terms, exerts no added-mass Coriolis force "
        "+m_y v_m r, which the MMG model has and the identification takes off. The added masses now depend "
        "on the PMM frequency, as the BEM added mass does:",
        "",
        "| w' | w [rad/s] | m'_y (PMM) | m'_y (BEM A22) | J'_z (PMM) | J'_z (BEM A66) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    db = xr.open_dataset(scenarios_dir() / "hydrodb" / "kvlcc2.nc")
    L, d, rho = rad.attrs["lpp"], rad.attrs["draught"], rad.attrs["water_density"]
    U = float(rad["speed"][0])
    omega = db["omega"].values[:-1]
    bem = {dof: db["added_mass"].sel(influenced_dof=dof, radiating_dof=dof).values[:-1] for dof in ("Sway", "Yaw")}
    jz = dict(rad_ident.added_mass_by_frequency["J_z"])
    for w, my in rad_ident.added_mass_by_frequency["m_y"]:
        om = w * U / L
        b22 = np.interp(om, omega, bem["Sway"]) / (0.5 * rho * L**2 * d)
        b66 = np.interp(om, omega, bem["Yaw"]) / (0.5 * rho * L**4 * d)
        lines.append(f"| {w:g} | {om:.3f} | {my:.4f} | {b22:.4f} | {jz[w]:.5f} | {b66:.5f} |")
    first = float(omega[omega > 0].min())  # the database's lowest frequency above 0
    lines += ["", "The PMM values follow the database within the state-space fit's accuracy (the BEM column is "
                  f"interpolated linearly between the database's frequencies, 0 and {first:g} rad/s below "
                  f"w' = {first * L / U:.3g}); the MMG "
                  f"model's constant m'_y = {_vessel_models()['mmg_hull']['m_y']:g} lies near the low-frequency end. "
                  "Roll is held on the carriage in both programmes.", ""]
    lines += _heel(rad_spec, rad_ident)
    return lines


def _heel(spec, ident: Identification) -> list[str]:
    """The steady tests of a programme again with roll free too: the heel, and what it changes."""
    import dataclasses

    free = dataclasses.replace(spec, free=("z", "phi", "theta"), tests=tuple(t for t in spec.tests if not t.pmm),
                               path=None)
    ds = run_programme(free, workers=1)
    ds.attrs.update(m_x=ident.hull["m_x"].value, m_y=ident.hull["m_y"].value)  # no PMM here: the programme's
    heeled = identify(ds, added_mass=False, source="roll free")
    kinds = ds["type"].values
    drift = np.nonzero(kinds == "static_drift")[0]
    k_drift = drift[int(np.argmax(ds["drift_angle"].values[drift]))]
    cmt = np.nonzero(kinds == "circular_motion")[0]
    k_cmt = cmt[int(np.argmax(np.abs(ds["heel"].values[cmt])))]
    change = {n: abs(c.value / ident.hull[n].value - 1) for n, c in heeled.hull.items() if ident.hull[n].value}
    worst = max(change, key=change.get)
    linear = max(change[n] for n in ("Y_v", "Y_r", "N_v", "N_r"))
    worst_name = worst.replace("_", "'_", 1)  # Y_rrr -> Y'_rrr
    return [
        f"With roll free as well (the {ds.sizes['test']} steady tests again), the model heels "
        f"{np.degrees(float(ds['heel'][k_drift])):.2f}° at {np.degrees(float(ds['drift_angle'][k_drift])):.0f}° drift "
        f"and {np.degrees(float(ds['heel'][k_cmt])):.2f}° in the circular motion at r' = "
        f"{float(ds['yaw_rate'][k_cmt]):g}, β = {np.degrees(float(ds['drift_angle'][k_cmt])):.0f}° (the lateral forces "
        "act below G, `force_depth`). The identified hull coefficients move from the roll-held ones by at most "
        f"{100 * change[worst]:.2f} % ({worst_name}, a small one), the linear ones by "
        f"{100 * linear:.3f} % or less: the MMG hull and rudder forces have no heel terms, but in heeled body axes "
        "the carriage's yaw rate and drift are not exactly the body's (r = ψ̇ cos φ), which the identification, "
        "written in the carriage's β and r', absorbs.",
        "",
    ]
