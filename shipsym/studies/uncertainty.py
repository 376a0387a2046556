"""Uncertainty of the KVLCC2's turning indices from a captive programme with measurement noise: the virtual
towing tank's tests with a stated, seeded noise on the measured forces, the MMG hull coefficients identified
from them with their standard errors and correlations, and that covariance propagated to the 35° turn's
indices to first order and by Monte Carlo, as the programme adds tests (repeats with independent noise)."""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis.uncertainty import Propagation, covariance, propagate
from ..captive.identify import HULL_N, HULL_Y, Identification, identify
from ..captive.programme import load_captive_spec
from ..captive.run import run_programme
from ..io.plotting import save_figure
from ..loading.scenario_file import load_scenario
from ..scenario.spec import Scenario
from .common import scenarios_dir

#: the measurement noise: a standard deviation of this fraction of each force component's RMS over the
#: programme's steady tests (X, Y, N and the rudder dynamometer's F_N), Gaussian, independent between tests
NOISE = 0.02  # assumed: a plausible level for a towing-tank dynamometer at model scale
#: the seed of the noise (each repeat of the programme draws its own from it)
NOISE_SEED = 2023
#: the steady tests the noise is added to (the PMM harmonics are averages over many cycles: kept noise-free)
STEADY = ("static_drift", "static_rudder", "drift_rudder", "circular_motion")
#: the measured forces that get noise, and the non-dimensional copies that follow them
MEASURED = {"X": "X'", "Y": "Y'", "N": "N'", "rudder_normal_force": None}
#: the indices the study propagates to
INDICES = ("advance", "tactical_diameter", "time_to_90")
#: the prediction: the 35° turn to past its 180° heading change; its sensitivities by RK4 at the scenario's
#: 0.1 s, its Monte Carlo samples by the batch integrator (DOPRI5 at the scenario's rtol = atol = 1e-8)
PREDICTION_END = 700.0  # s


def noisy_programme(ds: xr.Dataset, repeats: int, level: float = NOISE, seed: int = NOISE_SEED) -> xr.Dataset:
    """The programme measured `repeats` times, each with independent Gaussian noise of `level` x the RMS of
    each measured force over the steady tests (one Dataset, the repeats one after another along `test`)."""
    steady = np.isin(ds["type"].values, STEADY)
    rng = np.random.default_rng(seed)
    L, d, rho = ds.attrs["lpp"], ds.attrs["draught"], ds.attrs["water_density"]
    q = 0.5 * rho * L * d * ds["speed"].values ** 2
    copies = []
    for _ in range(repeats):
        copy = ds.copy(deep=True)
        for name, prime in MEASURED.items():
            if name not in copy.variables:
                continue
            values = copy[name].values
            sigma = level * np.sqrt(np.mean(values[steady] ** 2))
            noise = np.where(steady, rng.normal(0.0, sigma, values.shape), 0.0)
            copy[name] = (copy[name].dims, values + noise, copy[name].attrs)
            if prime is not None:
                scale = q * L if name == "N" else q
                copy[prime] = (copy[prime].dims, copy[prime].values + noise / scale, copy[prime].attrs)
        copies.append(copy)
    out = xr.concat(copies, dim="test")
    return out.assign_coords(test=np.arange(out.sizes["test"]))


def hull_covariance(ident: Identification, scenario: Scenario) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The identified sway and yaw coefficients as model parameters: names, values and covariance (the Y and
    N groups are fitted separately to independent noise: block diagonal)."""
    hull = scenario.force("mmg_hull")
    names, values, blocks = [], [], []
    for group, keys in (("hull Y", HULL_Y), ("hull N", HULL_N)):
        g = ident.groups[group]
        assert g.names == keys
        names += [hull.parameter(k) for k in keys]
        values += [ident.hull[k].value for k in keys]
        blocks.append(covariance([ident.hull[k].std_error for k in keys], g.correlation))
    cov = np.zeros((len(names), len(names)))
    at = 0
    for b in blocks:
        cov[at:at + len(b), at:at + len(b)] = b
        at += len(b)
    return names, np.array(values), cov


@dataclass(frozen=True)
class Step:
    """One programme size: its tests, the identification and the propagation."""

    repeats: int
    tests: int
    identification: Identification
    propagation: Propagation


def prediction_scenario() -> Scenario:
    sc = load_scenario(scenarios_dir() / "kvlcc2_turning_35_stbd.yaml")
    return sc.replace(simulation=replace(sc.simulation, t_end=PREDICTION_END))


def uncertainty_study(repeats: tuple[int, ...] = (1, 2, 4), samples: int = 1000, level: float = NOISE,
                      workers: int = 2) -> list[Step]:
    """The programme measured 1, 2, 4 … times with noise; per size, the identified hull coefficients and their
    covariance propagated to the turn's indices."""
    spec = load_captive_spec(scenarios_dir() / "kvlcc2_captive.yaml")
    clean = run_programme(spec, workers=workers)
    scenario = prediction_scenario()
    steps = []
    for k, r in enumerate(repeats):
        ds = noisy_programme(clean, r, level, NOISE_SEED + k)
        ident = identify(ds, source=f"{spec.name} x {r} with {level:.0%} noise")
        names, values, cov = hull_covariance(ident, scenario)
        prop = propagate(scenario, INDICES, names, values, cov, samples=samples, seed=NOISE_SEED + k,
                         integrator="batch")
        steps.append(Step(r, int(ds.sizes["test"]), ident, prop))
    return steps


def interval_figure(steps: list[Step]):
    """The 95 % intervals of the indices against the number of tests (first order and Monte Carlo)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.2))
    axes = fig.subplots(1, len(INDICES))
    tests = np.array([s.tests for s in steps])
    for i, (ax, name) in enumerate(zip(axes, INDICES)):
        nominal = np.array([s.propagation.nominal[i] for s in steps])
        fo = np.array([s.propagation.first_order_interval()[i] for s in steps])
        mc = np.array([s.propagation.monte_carlo_interval()[i] for s in steps])
        ax.errorbar(tests * 0.97, nominal, yerr=[nominal - fo[:, 0], fo[:, 1] - nominal], fmt="o", capsize=4,
                    label="first order (J Σ Jᵀ)")
        ax.errorbar(tests * 1.03, nominal, yerr=[nominal - mc[:, 0], mc[:, 1] - nominal], fmt="s", capsize=4,
                    label="Monte Carlo")
        ax.set(xscale="log", xlabel="captive tests", title=name.replace("_", " "))
        ax.minorticks_off()
        ax.set_xticks(tests, [str(t) for t in tests])
    axes[0].legend(fontsize=8)
    return fig


def uncertainty_section(out: Path) -> list[str]:
    steps = uncertainty_study()
    save_figure(interval_figure(steps), out / "kvlcc2_turn_uncertainty.png")
    first = steps[0].propagation
    lines = [
        "",
        "## Uncertainty of the turning indices from noisy captive tests",
        "",
        f"The virtual towing tank's programme (`scenarios/kvlcc2_captive.yaml`) with Gaussian measurement noise "
        f"of {NOISE:.0%} of each force component's RMS (X, Y, N and the rudder's F_N, over the steady tests; "
        f"seeded, {NOISE_SEED}), measured 1, 2 and 4 times (independent noise each time); `shipsym identify` "
        "fits the MMG hull coefficients with their standard errors and correlations, and the Y and N groups' "
        "covariance is propagated to the 35° turn to first order, J Σ Jᵀ with the exact sensitivities (RK4 at "
        f"0.1 s), and by Monte Carlo ({len(first.samples)} turns by the batch integrator, DOPRI5 at rtol = 1e-8), "
        "as the ITTC procedure 7.5-02-06-04 asks for predictions from captive tests "
        "(`kvlcc2_turn_uncertainty.png`):",
        "",
        "| tests | index | nominal | σ first order | σ Monte Carlo | 95 % first order | 95 % Monte Carlo |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for s in steps:
        p = s.propagation
        fo, mc, mc_std = p.first_order_interval(), p.monte_carlo_interval(), p.monte_carlo_std()
        for i, name in enumerate(p.of):
            lines.append(f"| {s.tests} | {name} | {p.nominal[i]:.4g} | {p.first_order_std[i]:.3g} | "
                         f"{mc_std[i]:.3g} | [{fo[i, 0]:.4g}, {fo[i, 1]:.4g}] | [{mc[i, 0]:.4g}, {mc[i, 1]:.4g}] |")
    k = INDICES.index("tactical_diameter")
    widths = [s.propagation.first_order_std[k] for s in steps]
    lines += [
        "",
        f"The tactical diameter's σ goes from {widths[0]:.3g} to {widths[-1]:.3g} Lpp from {steps[0].tests} to "
        f"{steps[-1].tests} tests (×{widths[0] / widths[-1]:.2f}; 1/√n would give ×"
        f"{np.sqrt(steps[-1].tests / steps[0].tests):.2f}). Where the two propagations differ beyond the Monte "
        f"Carlo's sampling error ({steps[0].tests} tests):",
        "",
    ]
    diffs = first.differences()
    lines += [f"- {d}" for d in diffs] if diffs else ["- nowhere: the indices are linear over the coefficients' spread"]
    return lines
