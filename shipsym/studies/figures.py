"""The report's figures, in the spirit of the paper's Figs. 3–7: matplotlib `Figure` objects (no pyplot)."""
from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from ..scenario.units import DEGREE
from ..names import EXTRA_FORCE, output_name, prescribed_name

PER_DEGREE = 1 / DEGREE  # deg per rad

MOTIONS = [("x", "x [m]", 1), ("y", "y [m]", 1), ("z", "z [m]", 1), ("phi", "φ [deg]", PER_DEGREE),
           ("theta", "θ [deg]", PER_DEGREE), ("psi", "ψ [deg]", PER_DEGREE)]
FORCES = [("X", "N"), ("Y", "N"), ("Z", "N"), ("K", "N m"), ("M", "N m"), ("N", "N m")]


def _grid(title: str) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(11, 8))
    fig.suptitle(title)
    return fig, fig.subplots(3, 2, sharex=True)


def _finish(axes: np.ndarray) -> None:
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")


def motions_figure(runs: dict[str, xr.Dataset], title: str, prescribed: bool = False) -> Figure:
    """The six DOFs against time, one line per run (prescribed motions dashed)."""
    fig, axes = _grid(title)
    for ax, (var, label, scale) in zip(axes.T.ravel(), MOTIONS):
        for lab, ds in runs.items():
            val = np.degrees(np.unwrap(ds[var].values)) if var == "psi" else ds[var].values * scale
            ax.plot(ds.time, val, label=lab)
            if prescribed and prescribed_name(var) in ds:
                ax.plot(ds.time, ds[prescribed_name(var)].values * scale, "k--", lw=0.8, label=f"{lab}: prescribed")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    _finish(axes)
    return fig


def forces_figure(runs: dict[str, xr.Dataset], title: str) -> Figure:
    """The six components of the forcing's extra force against time."""
    fig, axes = _grid(title)
    for ax, (c, unit) in zip(axes.T.ravel(), FORCES):
        for lab, ds in runs.items():
            ax.plot(ds.time, ds[output_name(EXTRA_FORCE, c)], label=lab)
        ax.set_ylabel(f"τ̂ {c} [{unit}]")
        ax.grid(alpha=0.3)
    _finish(axes)
    return fig


def zigzag_figure(runs: dict[str, xr.Dataset], title: str) -> Figure:
    """Heading and rudder angle of zig-zag runs (the later runs dashed, so that equal lines stay visible)."""
    fig = Figure(figsize=(11, 6))
    fig.suptitle(title)
    ax_psi, ax_delta = fig.subplots(2, 1, sharex=True)
    for k, (lab, ds) in enumerate(runs.items()):
        style = {"ls": "-" if k == 0 else "--", "lw": 1.6 if k == 0 else 1.1}
        ax_psi.plot(ds.time, np.degrees(np.unwrap(ds.psi.values)), label=lab, **style)
        ax_delta.plot(ds.time, np.degrees(ds.rudder_delta.values), label=lab, **style)
    ax_psi.set_ylabel("ψ [deg]")
    ax_delta.set_ylabel("rudder angle δ [deg]")
    ax_delta.set_xlabel("time [s]")
    for ax in (ax_psi, ax_delta):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def ship_outline(L: float, B: float) -> np.ndarray:
    """A plan-view outline (body x forward, y starboard) of a full-form ship, for trajectory plots."""
    x = np.array([-0.5, -0.45, 0.35, 0.45, 0.5, 0.45, 0.35, -0.45, -0.5, -0.5]) * L
    y = np.array([-0.35, -0.5, -0.5, -0.4, 0.0, 0.4, 0.5, 0.5, 0.35, -0.35]) * B
    return np.vstack([x, y])


def trajectory_figure(runs: dict[str, xr.Dataset], L: float, B: float, title: str) -> Figure:
    """Plan view of the track in Lpp, with the ship's outline at twelve instants."""
    fig = Figure(figsize=(7, 7))
    ax = fig.subplots()
    outline = ship_outline(L, B)
    for lab, ds in runs.items():
        x, y, psi = ds.x.values, ds.y.values, ds.psi.values
        ax.plot(y / L, x / L, label=lab)
        for k in np.linspace(0, len(x) - 1, 12).astype(int):
            c, s = np.cos(psi[k]), np.sin(psi[k])
            pts = np.array([[c, -s], [s, c]]) @ outline
            ax.plot((y[k] + pts[1]) / L, (x[k] + pts[0]) / L, "k-", lw=0.6)
    ax.set_xlabel("y / Lpp (East)")
    ax.set_ylabel("x / Lpp (North)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    return fig
