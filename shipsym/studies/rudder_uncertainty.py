"""Rudder design under coefficient uncertainty: the smallest rudder area whose 35° turn meets the IMO
MSC.137(76) turning criteria (advance <= 4.5 L, tactical diameter <= 5 L) with 95 % confidence, given the
uncertainty of the hull coefficients — from the noisy virtual captive programme (`uncertainty.py`), and an
assumed early-design uncertainty of the linear derivatives — against the area the nominal coefficients give.

At each area the turn's indices and their spread come from `propagate` (first order with the exact
sensitivities, and Monte Carlo); the confidence is one-sided (the criteria are upper limits): to first order
the 95 % bound is nominal + 1.645 sigma, by Monte Carlo the fraction of samples meeting both criteria.
The zig-zag criteria are not part of it: the zig-zag's reversals are decided between steps (not
differentiable), and below about 30 m² the KVLCC2's 10°/10° zig-zag does not reverse three times in 900 s.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.stats import norm

from ..analysis.uncertainty import Propagation, covariance, propagate
from ..captive.identify import identify
from ..captive.programme import load_captive_spec
from ..captive.run import run_programme
from ..core.model import ShipModel
from ..io.plotting import save_figure
from ..scenario.spec import Scenario
from .common import scenarios_dir
from .uncertainty import NOISE, NOISE_SEED, hull_covariance, noisy_programme, prediction_scenario

#: the IMO MSC.137(76) turning criteria: index -> upper limit (Lpp)
CRITERIA = {"advance": 4.5, "tactical_diameter": 5.0}
#: the confidence the design asks for (one-sided)
CONFIDENCE = 0.95
#: the rudder areas studied, m² (the KVLCC2's is 112.5 m²)
AREAS = (30.0, 35.0, 40.0, 45.0, 50.0, 60.0)
#: the early-design case: the linear derivatives' standard deviation, as a fraction of their values, uncorrelated
REGRESSION_SPREAD = 0.10  # assumed: the scatter of regression formulas about captive tests is of this order
LINEAR = ("Y_v", "Y_r", "N_v", "N_r")


@dataclass(frozen=True)
class AreaCase:
    area: float
    propagation: Propagation

    def first_order_bound(self) -> dict[str, float]:
        """The one-sided upper bound at CONFIDENCE of each criterion's index, to first order."""
        z = norm.ppf(CONFIDENCE)
        p = self.propagation
        return {q: float(p.nominal[i] + z * p.first_order_std[i]) for i, q in enumerate(p.of)}

    def monte_carlo_compliance(self) -> float:
        """The fraction of Monte Carlo samples meeting every criterion."""
        p = self.propagation
        ok = np.all([p.samples[:, i] <= CRITERIA[q] for i, q in enumerate(p.of)], axis=0)
        return float(np.mean(ok))


def _crossing_area(areas: np.ndarray, margin: np.ndarray) -> float:
    """The smallest area at which margin (limit - bound, increasing with area) becomes >= 0 (linear between the
    areas studied); NaN if none of them meets it, the smallest if all do."""
    ok = margin >= 0
    if not ok.any():
        return float("nan")
    k = int(np.argmax(ok))
    if k == 0:
        return float(areas[0])
    a0, a1, m0, m1 = areas[k - 1], areas[k], margin[k - 1], margin[k]
    return float(a0 + (a1 - a0) * (-m0) / (m1 - m0))


@dataclass(frozen=True)
class DesignCase:
    """One uncertainty case over the areas."""

    label: str
    cases: list[AreaCase]

    def smallest_area(self, which: str) -> float:
        """The smallest area meeting the criteria: `nominal`, `first_order` (95 % bound) or `monte_carlo`
        (95 % of the samples)."""
        areas = np.array([c.area for c in self.cases])
        if which == "monte_carlo":
            margin = np.array([c.monte_carlo_compliance() for c in self.cases]) - CONFIDENCE
        else:
            margins = []
            for c in self.cases:
                values = c.first_order_bound() if which == "first_order" else dict(
                    zip(c.propagation.of, c.propagation.nominal))
                margins.append(min(CRITERIA[q] - values[q] for q in CRITERIA))
            margin = np.array(margins)
        return _crossing_area(areas, margin)


def design_cases(scenario: Scenario, names: list[str], mean: np.ndarray, cov: np.ndarray, label: str,
                 areas=AREAS, samples: int = 500, seed: int = NOISE_SEED) -> DesignCase:
    """The turn at each rudder area with the coefficients' uncertainty propagated."""
    rudder = scenario.force("rudder")
    area = rudder.parameter("area")
    cases = []
    for k, a in enumerate(areas):
        prop = propagate(scenario, tuple(CRITERIA), [*names, area], [*mean, a], _with_fixed(cov), samples=samples,
                         seed=seed + k, integrator="batch")
        cases.append(AreaCase(a, prop))
    return DesignCase(label, cases)


def _with_fixed(cov: np.ndarray) -> np.ndarray:
    """The covariance with one more parameter known exactly (the rudder area, the design variable)."""
    out = np.zeros((len(cov) + 1, len(cov) + 1))
    out[:-1, :-1] = cov
    return out


def rudder_design_study(samples: int = 500, areas=AREAS, workers: int = 2) -> list[DesignCase]:
    """The two uncertainty cases: the identified coefficients of the noisy captive programme, and the assumed
    early-design spread of the linear derivatives."""
    scenario = prediction_scenario()
    scenario = scenario.replace(simulation=replace(scenario.simulation, t_end=900.0))  # small rudders turn slowly
    spec = load_captive_spec(scenarios_dir() / "kvlcc2_captive.yaml")
    ident = identify(noisy_programme(run_programme(spec, workers=workers), 1, NOISE, NOISE_SEED))
    names, values, cov = hull_covariance(ident, scenario)
    captive = design_cases(scenario, names, values, cov, f"captive tests (100, {NOISE:.0%} noise)", areas, samples)
    hull = scenario.force("mmg_hull")
    model = ShipModel(scenario)
    lin = [hull.parameter(k) for k in LINEAR]
    nominal = model.parameter_values()[[model.parameters.index(n) for n in lin]]
    spread = covariance(REGRESSION_SPREAD * np.abs(nominal), np.eye(len(lin)))
    early = design_cases(scenario, lin, nominal, spread,
                         f"early design (linear derivatives ± {REGRESSION_SPREAD:.0%})", areas, samples)
    return [captive, early]


def design_figure(cases: list[DesignCase]):
    """The advance and tactical diameter against the rudder area: nominal, 95 % bounds, the IMO limits."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.4))
    axes = fig.subplots(1, len(CRITERIA), sharex=True)
    for ax, (q, limit) in zip(axes, CRITERIA.items()):
        for case, style in zip(cases, ("-", "--")):
            areas = [c.area for c in case.cases]
            i = case.cases[0].propagation.of.index(q)
            nominal = [c.propagation.nominal[i] for c in case.cases]
            bound = [c.first_order_bound()[q] for c in case.cases]
            mc = [np.nanpercentile(c.propagation.samples[:, i], 100 * CONFIDENCE) for c in case.cases]
            if case is cases[0]:
                ax.plot(areas, nominal, "k-", label="nominal (identified coefficients)")
            ax.plot(areas, bound, style, label=f"95 % bound, {case.label}")
            ax.plot(areas, mc, "x", color=ax.lines[-1].get_color())
        ax.axhline(limit, color="r", lw=1, label="IMO limit")
        ax.set(xlabel="rudder area [m²]", ylabel=f"{q.replace('_', ' ')} / Lpp")
    axes[0].legend(fontsize=7)
    return fig


def rudder_uncertainty_section(out: Path) -> list[str]:
    cases = rudder_design_study()
    save_figure(design_figure(cases), out / "kvlcc2_rudder_area_uncertainty.png")
    lines = [
        "",
        "## Rudder area under coefficient uncertainty",
        "",
        "The smallest rudder area with which the KVLCC2's 35° turn meets the IMO turning criteria (advance ≤ 4.5 L, "
        f"tactical diameter ≤ 5 L) with {CONFIDENCE:.0%} confidence (one-sided), given the hull coefficients' "
        f"uncertainty, at areas {', '.join(f'{a:g}' for a in AREAS)} m² (linear between them; "
        "`kvlcc2_rudder_area_uncertainty.png`, crosses: the Monte Carlo's 95th percentiles). The uncertainty: "
        "the Y and N groups identified from the noisy virtual captive programme (previous section), and an "
        f"assumed early-design spread of ±{REGRESSION_SPREAD:.0%} (1 σ, uncorrelated) on Y'_v, Y'_r, N'_v and N'_r. "
        "The zig-zag criteria are not included (the reversals are decided between steps: not differentiable; "
        "below about 30 m² the 10°/10° zig-zag does not reverse three times in 900 s).",
        "",
        f"| uncertainty | nominal coefficients | {CONFIDENCE:.0%} first order | {CONFIDENCE:.0%} Monte Carlo |",
        # the captive case's nominal coefficients are the identified ones, the early design's the vessel file's
        "| --- | --- | --- | --- |",
    ]
    for case in cases:
        lines.append(f"| {case.label} | {case.smallest_area('nominal'):.1f} m² | "
                     f"{case.smallest_area('first_order'):.1f} m² | "
                     f"{case.smallest_area('monte_carlo'):.1f} m² |")
    lines += ["", "Per area (advance / Lpp, nominal and first-order 95 % bound; fraction of samples meeting both):",
              "", "| area | " + " | ".join(c.label for c in cases) + " |",
              "| --- | " + " | ".join("---" for _ in cases) + " |"]
    for k, a in enumerate(AREAS):
        cells = []
        for case in cases:
            c = case.cases[k]
            i = c.propagation.of.index("advance")
            cells.append(f"{c.propagation.nominal[i]:.3f}, {c.first_order_bound()['advance']:.3f}; "
                         f"{c.monte_carlo_compliance():.0%}")
        lines.append(f"| {a:g} m² | " + " | ".join(cells) + " |")
    return lines
