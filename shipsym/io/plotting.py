"""Figures of a run: what matters for it — the track of a manoeuvre, the motions, the speed, the controls,
and the forcing's extra force and μ only when the run has a forcing (in the spirit of the paper's Figs. 3–4).

Figures are `matplotlib.figure.Figure` objects, made without pyplot (no backend is chosen or switched:
a script or notebook that imports shipsym keeps its own), and written with `save_figure`. Angles are
unwrapped and in degrees, forces in kN or MN, moments in kN·m or MN·m; round-off (a y of 1e-12 m) is shown
as the zero it is, and no axis carries an offset.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from .files import atomic_write
from ..scenario.units import KNOT
from ..names import EXTRA_FORCE, FORCE_COMPONENTS, force_of_kind, output_name, prescribed_name, state_variable_name

if TYPE_CHECKING:
    import xarray as xr

    from .results import RunTable

#: below these a motion is round-off, shown as zero (m, rad)
ROUND_OFF = {"m": 1e-9, "rad": 1e-9}


#: a figure that lays itself out (the run figure: fixed margins) carries this attribute; the others get
#: matplotlib's tight layout, which draws the figure once more (half a second for the run figure)
LAID_OUT = "_shipsym_laid_out"


def figure_writer(fig: Figure, dpi: int = 110):
    """A writer (tmp path -> None) of the figure as PNG, for `write_all`."""
    if not getattr(fig, LAID_OUT, False):
        fig.tight_layout()
    return lambda tmp: fig.savefig(tmp, dpi=dpi, format="png")


def save_figure(fig: Figure, path: str | Path, dpi: int = 110) -> None:
    """Write a figure as PNG, whole or not at all."""
    atomic_write(Path(path), figure_writer(fig, dpi))


def engineering(values: np.ndarray, unit: str) -> tuple[np.ndarray, str]:
    """Forces in N or N*m scaled to kN / MN (kN·m / MN·m) by their largest magnitude."""
    peak = float(np.nanmax(np.abs(values))) if values.size else 0.0
    base = "N·m" if unit in ("N*m", "N m", "N·m") else "N"
    for factor, prefix in ((1e6, "M"), (1e3, "k")):
        if peak >= factor:
            return values / factor, prefix + base
    return values, base


def _clean(values: np.ndarray, unit: str) -> np.ndarray:
    tiny = ROUND_OFF.get(unit)
    if tiny is not None and np.nanmax(np.abs(values)) < tiny:
        return np.zeros_like(values)
    return values


def _plain(ax) -> None:
    """No offset, and a constant series (to round-off) shown flat, not its round-off blown up to the axis."""
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")
    ax.grid(True, alpha=0.3)
    data = np.concatenate([np.asarray(line.get_ydata(), float) for line in ax.get_lines()] or [np.zeros(1)])
    data = data[np.isfinite(data)]
    if data.size:
        scale = float(np.max(np.abs(data)))
        if np.ptp(data) <= 1e-7 * max(scale, 1e-300):
            mid = float(np.mean(data))
            pad = 0.05 * abs(mid) if mid != 0 else 1.0
            ax.set_ylim(mid - pad, mid + pad)


def _motion(ds: "xr.Dataset | RunTable", name: str) -> tuple[np.ndarray, str]:
    unit = ds[name].attrs.get("units", "")
    values = _clean(ds[name].values, unit)
    if unit == "rad":
        return np.degrees(np.unwrap(values) if name == "psi" else values), "deg"
    return values, unit


def _variable(ds: "xr.Dataset | RunTable", kind: str, key: str, state: bool = False) -> str | None:
    """The name of a variable of the run's first force model of a kind (None if it has none such)."""
    owner = force_of_kind(ds.attrs, kind)
    if owner is None:
        return None
    name = state_variable_name(owner, key) if state else output_name(owner, key)
    return name if name in ds else None


def _is_manoeuvre(ds: "xr.Dataset | RunTable") -> bool:
    L = float(ds.attrs.get("vessel_lpp", 0.0))
    span = max(np.ptp(ds["x"].values), np.ptp(ds["y"].values))
    rudder = _variable(ds, "rudder", "delta", state=True)
    return rudder is not None and L > 0 and np.ptp(ds["y"].values) > 0.05 * L and span > 0


def run_figure(ds: "xr.Dataset | RunTable") -> Figure:
    """The figure of a run: the track of a manoeuvre (or the motions), speed, rudder and propeller, and the
    forcing's extra force when there is one.

    Parameters
    ----------
    ds : xarray.Dataset or RunTable
        A run's Dataset (``res.to_dataset()`` or a results file), or its `RunTable`.

    Returns
    -------
    matplotlib.figure.Figure
        Not attached to pyplot: save it with ``fig.savefig(path)``.
    """
    t = ds["time"].values
    forced = bool(ds.attrs.get("forced_dofs", ""))
    panels: list[str] = []
    if _is_manoeuvre(ds):
        panels.append("track")
    panels += ["z", "phi", "theta", "psi", "speed"]
    rudder_angle = _variable(ds, "rudder", "delta", state=True)
    rudder_command = _variable(ds, "rudder", "delta_command")
    propeller_speed = _variable(ds, "propeller", "rps")
    if rudder_angle:
        panels.append("rudder")
    if propeller_speed:
        panels.append("propeller")
    extra = []
    if forced:
        extra = [c for c in FORCE_COMPONENTS if np.nanmax(np.abs(ds[output_name(EXTRA_FORCE, c)].values)) > 0]
        panels += [f"tau_hat {c}" for c in extra]
    rows = -(-len(panels) // 2)
    height = 2.3 * rows + 0.8  # in
    fig = Figure(figsize=(11, height))
    axes = np.atleast_2d(fig.subplots(rows, 2, squeeze=False)).ravel()
    # fixed margins (in inches, whatever the number of rows) instead of a tight layout, which draws it twice
    fig.subplots_adjust(left=0.085, right=0.985, bottom=0.45 / height, top=1 - 0.6 / height, wspace=0.3,
                        hspace=0.55)
    setattr(fig, LAID_OUT, True)
    for ax, panel in zip(axes, panels):
        if panel == "track":
            L = float(ds.attrs["vessel_lpp"])
            ax.plot(ds["y"].values / L, ds["x"].values / L)
            ax.set_xlabel("y / Lpp (East)")
            ax.set_ylabel("x / Lpp (North)")
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, alpha=0.3)
            continue
        if panel in ("z", "phi", "theta", "psi"):
            values, unit = _motion(ds, panel)
            ax.plot(t, values, label="simulated")
            if prescribed_name(panel) in ds:
                presc, _ = _motion(ds, prescribed_name(panel))
                ax.plot(t, presc, "k--", lw=0.9, label="prescribed")
                ax.legend(loc="best", fontsize=7)
            ax.set_ylabel(f"{ {'z': 'z', 'phi': 'φ', 'theta': 'θ', 'psi': 'ψ'}[panel]} [{unit}]")
        elif panel == "speed":
            ax.plot(t, np.hypot(ds["u"].values, ds["v"].values) / KNOT)
            ax.set_ylabel("speed [kn]")
        elif panel == "rudder":
            ax.plot(t, np.degrees(ds[rudder_angle].values), label="angle")
            if rudder_command:
                ax.plot(t, np.degrees(ds[rudder_command].values), "--", lw=0.9, label="command")
                ax.legend(loc="best", fontsize=7)
            ax.set_ylabel("rudder δ [deg]")
        elif panel == "propeller":
            ax.plot(t, ds[propeller_speed].values * 60)
            ax.set_ylabel("propeller [rpm]")
        else:
            c = panel.split(" ")[1]
            tau_hat = ds[output_name(EXTRA_FORCE, c)]
            values, unit = engineering(tau_hat.values, tau_hat.attrs.get("units", "N"))
            ax.plot(t, values, color="C3")
            ax.set_ylabel(f"τ̂ {c} [{unit}]")
        ax.set_xlabel("time [s]")
        _plain(ax)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    what = (["track"] if "track" in panels else []) + ["motions"] + (
        ["controls"] if {"rudder", "propeller"} & set(panels) else []) + (["forcing extra force"] if extra else [])
    fig.suptitle(
        f"{ds.attrs.get('scenario_name', '')}: "
        f"{', '.join(what[:-1]) + ' and ' + what[-1] if len(what) > 1 else what[0]}"
    )
    return fig


def plot_run(ds: "xr.Dataset | RunTable", path: str | Path) -> None:
    """The run's figure, written to `path` (PNG)."""
    save_figure(run_figure(ds), path)


def spiral_figure(reverse, dieudonne, title: str) -> Figure:
    """Spiral tests: r' = psi_dot L / U against the rudder angle (deg), the reverse spiral as a line and the
    Dieudonné steps as markers (down, then up), with the hysteresis loop widths.

    Parameters
    ----------
    reverse, dieudonne : Spiral or None
        From `analyse_stability` with ``spiral=True``.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot()
    if reverse is not None:
        ax.plot(np.degrees(reverse.rudder), reverse.rates_nondimensional, "k-",
                label=f"reverse spiral (loop {np.degrees(reverse.loop_width):.2f}°)")
    if dieudonne is not None:
        half = int(np.argmin(dieudonne.rudder))
        d, r = np.degrees(dieudonne.rudder), dieudonne.rates_nondimensional
        ax.plot(d[:half + 1], r[:half + 1], "v", color="tab:blue", mfc="none",
                label=f"Dieudonné, rudder decreasing (loop {np.degrees(dieudonne.loop_width):.2f}°)")
        ax.plot(d[half:], r[half:], "^", color="tab:red", mfc="none", label="Dieudonné, rudder increasing")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.axvline(0, color="0.7", lw=0.8)
    ax.set_xlabel("rudder angle δ [deg] (positive: to starboard)")
    ax.set_ylabel("non-dimensional course rate r' = ψ̇ L / U")
    ax.set_title(title)
    ax.legend(fontsize="small")
    _plain(ax)
    return fig


def polar_figure(ds: "xr.Dataset") -> Figure:
    """Sailing polars, a row per condition: speed (propeller speed held) or delivered power (ship speed held) and
    the power saving against the true wind angle on polar axes, one curve per true wind speed; rudder angle and
    drift angle against the wind angle. Furled points are hollow; points without a balanced state are marked.

    Parameters
    ----------
    ds : xarray.Dataset
        From `compute_polar`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = ds.sizes["condition"]
    fig = Figure(figsize=(17, 4.4 * n))
    twa = ds["twa"].values
    from matplotlib import colormaps

    colours = colormaps["viridis"](np.linspace(0, 0.95, ds.sizes["tws"]))
    for c, cond in enumerate(ds["condition"].values):
        sub = ds.sel(condition=cond)
        held_speed = np.isfinite(float(sub["held_ship_speed"]))
        first = (
            ("delivered_power", 1e-6, "delivered power [MW]") if held_speed else ("speed", 1 / KNOT, "ship speed [kn]")
        )
        panels = [
            first,
            ("power_saving", 100.0, "power saving [%]"),
            ("rudder_angle", 180 / np.pi, "rudder angle [deg]"),
            ("drift_angle", 180 / np.pi, "drift (leeway) angle [deg]"),
        ]
        for k, (name, factor, label) in enumerate(panels):
            polar = k < 2
            ax = fig.add_subplot(n, 4, 4 * c + k + 1, projection="polar" if polar else None)
            if polar:
                ax.set_theta_zero_location("N")
                ax.set_theta_direction(-1)
                ax.set_thetamin(0)
                ax.set_thetamax(360 if twa.max() > np.pi + 1e-9 else 180)
            x = twa if polar else np.degrees(twa)
            for i, tws in enumerate(ds["tws"].values):
                y = sub[name].values[i] * factor
                st = sub["status"].values[i]
                ax.plot(x, np.where(st <= 1, y, np.nan), "-", color=colours[i], lw=1,
                        label=f"{tws:g} m/s" if k == 0 else None)
                ax.plot(x[st == 0], y[st == 0], ".", color=colours[i], ms=4)
                ax.plot(x[st == 1], y[st == 1], "o", color=colours[i], mfc="none", ms=4)
                if not polar:
                    limited = st == 2
                    ax.plot(x[limited], y[limited], "x", color="red", ms=6)
                    ax.plot(x[st == 3], np.zeros((st == 3).sum()), "s", color="black", mfc="none", ms=5)
            ax.set_title(f"{cond}: {label}", fontsize="medium")
            if k == 0:  # the radial axis over the data's range: a speed that varies by 5 % stays visible
                values = sub[name].values[sub["status"].values <= 1] * factor
                if values.size and np.ptp(values) > 0:
                    pad = 0.05 * np.ptp(values)
                    ax.set_ylim(values.min() - pad, values.max() + pad)
            if not polar:
                ax.set_xlabel("true wind angle [deg] (0-180: wind from starboard)")
                ax.set_ylabel(label)
                ax.grid(True, alpha=0.3)
            if k == 0:
                ax.legend(title="TWS", fontsize="x-small", loc="lower left", bbox_to_anchor=(-0.35, -0.1))
    return fig


def captive_figure(ds: "xr.Dataset") -> Figure:
    """The standard captive diagrams: X', Y', N' against the drift angle (static drift) and the rudder angle
    (static rudder), against r' for each drift angle (circular motion), and the PMM added masses against w'.

    Parameters
    ----------
    ds : xarray.Dataset
        From `run_captive`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(17, 8))
    kinds = ds["type"].values
    deg = 180 / np.pi

    def panel(k: int, title: str, xlabel: str):
        ax = fig.add_subplot(2, 4, k)
        ax.set_title(title, fontsize="medium")
        ax.set_xlabel(xlabel)
        ax.grid(True, alpha=0.3)
        return ax

    drift = kinds == "static_drift"
    for k, c in enumerate("XYN"):
        ax = panel(k + 1, f"static drift: {c}'", "drift angle β [deg]")
        order = np.argsort(ds["drift_angle"].values[drift])
        ax.plot(ds["drift_angle"].values[drift][order] * deg, ds[f"{c}'"].values[drift][order], "o-", ms=4)
    ax = panel(4, "static rudder: X', Y', N'", "rudder angle δ [deg]")
    rud = kinds == "static_rudder"
    order = np.argsort(ds["rudder_angle"].values[rud])
    for c in "XYN":
        ax.plot(ds["rudder_angle"].values[rud][order] * deg, ds[f"{c}'"].values[rud][order], "o-", ms=4, label=f"{c}'")
    if rud.any():
        ax.legend(fontsize="small")
    cmt = kinds == "circular_motion"
    betas = np.unique(ds["drift_angle"].values[cmt])
    from matplotlib import colormaps

    colours = colormaps["viridis"](np.linspace(0, 0.9, max(len(betas), 1)))
    for k, c in enumerate("YNX"):
        ax = panel(5 + k, f"circular motion: {c}'", "r' = r L / U")
        for b, colour in zip(betas, colours):
            sel = cmt & (ds["drift_angle"].values == b)
            order = np.argsort(ds["yaw_rate"].values[sel])
            ax.plot(ds["yaw_rate"].values[sel][order], ds[f"{c}'"].values[sel][order], "o-", ms=4, color=colour,
                    label=f"β {b * deg:g}°")
        if k == 0 and len(betas):
            ax.legend(fontsize="x-small")
    ax = panel(8, "PMM: added mass (solid), in phase (dashed)", "w' = w L / U")
    L, d, rho = ds.attrs["lpp"], ds.attrs["draught"], ds.attrs["water_density"]
    for k, (kind, c, name, scale, lin, lin_scale) in enumerate((
            ("pure_sway", "Y", "m'_y", 0.5 * rho * L**2 * d, "Y'_v", 0.5 * rho * L * d),
            ("pure_yaw", "N", "J'_z × 10", 0.05 * rho * L**4 * d, "N'_r", 0.5 * rho * L**3 * d),
            ("pure_surge", "X", "m'_x", 0.5 * rho * L**2 * d, None, 1.0))):
        sel = kinds == kind
        if sel.any() and f"{c}_quadrature" in ds:
            w = ds["frequency"].values[sel]
            order = np.argsort(w)
            m = -ds[f"{c}_quadrature"].values[sel] / ds["acceleration_amplitude"].values[sel] / scale
            ax.plot(w[order], m[order], "o-", ms=4, color=f"C{k}", label=name)
            if lin is not None:  # the in-phase part per unit velocity: the linear damping derivative
                U = ds["speed"].values[sel]
                D = ds[f"{c}_in_phase"].values[sel] / ds["velocity_amplitude"].values[sel] / (lin_scale * U)
                ax.plot(w[order], D[order], "s--", ms=4, color=f"C{k}", mfc="none", label=f"{lin} (in phase)")
    if ax.get_lines():
        ax.legend(fontsize="small")
    return fig
