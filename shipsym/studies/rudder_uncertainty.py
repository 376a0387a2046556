"""Rudder design under coefficient uncertainty: the smallest rudder area with which the KVLCC2 meets the IMO
MSC.137(76) criteria — the 35° turn's advance <= 4.5 L and tactical diameter <= 5 L, the 10°/10° and 20°/20°
zig-zags' overshoot limits — with 95 % confidence, given the uncertainty of the hull coefficients (from the
noisy virtual captive programme, `uncertainty.py`, and an assumed early-design uncertainty of the linear
derivatives), against the area the nominal coefficients give.

At each area the turn's indices and their spread come from `propagate` (first order with the exact
sensitivities, and Monte Carlo on the batch); the same Monte Carlo samples run both zig-zags on the batch
(reversals located as events). The confidence is one-sided (the criteria are upper limits): by Monte Carlo the
fraction of samples meeting every criterion; to first order the turn's 95 % bound (nominal + 1.645 sigma) with
the zig-zags at the nominal coefficients (a first-order bound of the zig-zags, from their batch sensitivities,
is not computed here: the Monte Carlo covers them).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.stats import norm

from ..analysis.batch import ZigzagBatch
from ..analysis.indices import ZIGZAG_INDICES
from ..analysis.indices import zigzag_limits
from ..analysis.uncertainty import Propagation, covariance, propagate
from ..captive.identify import identify
from ..captive.programme import load_captive_spec
from ..captive.run import run_programme
from ..core.model import ShipModel
from ..io.plotting import save_figure
from ..loading.scenario_file import load_scenario
from ..scenario.spec import Scenario
from .common import scenarios_dir
from .uncertainty import NOISE, NOISE_SEED, hull_covariance, noisy_programme, prediction_scenario

#: the IMO MSC.137(76) turning criteria: index -> upper limit (Lpp)
CRITERIA = {"advance": 4.5, "tactical_diameter": 5.0}
#: the confidence the design asks for (one-sided)
CONFIDENCE = 0.95
#: the rudder areas studied, m² (the KVLCC2's is 112.5 m²)
AREAS = (40.0, 50.0, 60.0, 80.0, 100.0, 120.0)
#: the early-design case: the linear derivatives' standard deviation, as a fraction of their values, uncorrelated
REGRESSION_SPREAD = 0.10  # assumed: the scatter of regression formulas about captive tests is of this order
LINEAR = ("Y_v", "Y_r", "N_v", "N_r")


#: the zig-zags whose IMO criteria the Monte Carlo checks too, and their horizon (small rudders reverse late)
ZIGZAGS = ("kvlcc2_zigzag_10_stbd.yaml", "kvlcc2_zigzag_20_stbd.yaml")
ZIGZAG_END = 1500.0  # s


@dataclass(frozen=True)
class AreaCase:
    area: float
    propagation: Propagation
    #: per Monte Carlo sample, whether each zig-zag met its IMO criteria (samples x ZIGZAGS; a zig-zag that did
    #: not reverse three times by ZIGZAG_END fails)
    zigzag_ok: np.ndarray
    #: at the nominal coefficients, each zig-zag criterion's relative margin (limit - value) / limit
    zigzag_margin: float

    def first_order_bound(self) -> dict[str, float]:
        """The one-sided upper bound at CONFIDENCE of each criterion's index, to first order."""
        z = norm.ppf(CONFIDENCE)
        p = self.propagation
        return {q: float(p.nominal[i] + z * p.first_order_std[i]) for i, q in enumerate(p.of)}

    def monte_carlo_compliance(self, zigzags: bool = True) -> float:
        """The fraction of Monte Carlo samples meeting every turning criterion (and every zig-zag's)."""
        p = self.propagation
        ok = np.all([p.samples[:, i] <= CRITERIA[q] for i, q in enumerate(p.of)], axis=0)
        if zigzags:
            ok &= np.all(self.zigzag_ok, axis=1)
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
                # relative margins (dimensionless: Lpp and deg alike); the zig-zags' at the nominal coefficients
                margins.append(min(min((CRITERIA[q] - values[q]) / CRITERIA[q] for q in CRITERIA), c.zigzag_margin))
            margin = np.array(margins)
        return _crossing_area(areas, margin)


def _zigzag_ok(batch: ZigzagBatch, names: list[str], rows: np.ndarray) -> tuple[np.ndarray, float]:
    """Whether each row's zig-zag meets its IMO criteria, and the first row's smallest relative margin."""
    table = batch.run(names, rows).indices
    get = {q: table[:, ZIGZAG_INDICES.index(q)] for q in ZIGZAG_INDICES}
    ok = np.ones(len(rows), dtype=bool)
    margin = np.inf
    for q, limit in zigzag_limits(float(get["rudder_angle"][0]), float(np.nanmean(get["length_time"]))).items():
        value = get[q]
        ok &= np.isfinite(value) & (value <= limit)
        margin = min(margin, (limit - value[0]) / limit if np.isfinite(value[0]) else -1.0)
    return ok, float(margin)


def design_cases(scenario: Scenario, names: list[str], mean: np.ndarray, cov: np.ndarray, label: str,
                 areas=AREAS, samples: int = 500, seed: int = NOISE_SEED) -> DesignCase:
    """The turn at each rudder area with the coefficients' uncertainty propagated, and the zig-zags of the same
    Monte Carlo samples (their criteria by Monte Carlo only)."""
    rudder = scenario.force("rudder")
    area = rudder.parameter("area")
    zigzags = []
    for name in ZIGZAGS:
        sc = load_scenario(scenarios_dir() / name)
        zigzags.append(ZigzagBatch(sc.replace(simulation=replace(sc.simulation, t_end=ZIGZAG_END))))
    cases = []
    for k, a in enumerate(areas):
        full_mean, full_cov = np.array([*mean, a]), _with_fixed(cov)
        prop = propagate(scenario, tuple(CRITERIA), [*names, area], full_mean, full_cov, samples=samples,
                         seed=seed + k, integrator="batch")
        # the same samples as the propagation drew (same generator, same call)
        draws = np.random.default_rng(seed + k).multivariate_normal(full_mean, full_cov, size=samples, method="eigh")
        oks, margins = zip(*(_zigzag_ok(z, [*names, area], np.vstack([full_mean, draws])) for z in zigzags))
        cases.append(AreaCase(a, prop, np.column_stack([o[1:] for o in oks]), min(margins)))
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
        "The smallest rudder area with which the KVLCC2 meets the IMO criteria — the 35° turn's advance ≤ 4.5 L and "
        "tactical diameter ≤ 5 L, the 10°/10° zig-zag's first and second overshoots (20° and 40° at its L/V of "
        f"40 s) and the 20°/20° zig-zag's first (25°) — with {CONFIDENCE:.0%} confidence (one-sided), given the hull "
        f"coefficients' uncertainty, at areas {', '.join(f'{a:g}' for a in AREAS)} m² (linear between them). "
        "The uncertainty: the Y and N groups identified from the noisy virtual captive programme (previous "
        f"section), and an assumed early-design spread of ±{REGRESSION_SPREAD:.0%} (1 σ, uncorrelated) on Y'_v, "
        "Y'_r, N'_v and N'_r. The Monte Carlo runs each sample's turn and both zig-zags on the batch integrator "
        f"(zig-zags to {ZIGZAG_END:g} s; one that has not reversed three times by then fails); the first-order "
        "column takes the turn's 95 % bound and the zig-zags at the nominal coefficients (no first-order bound of "
        "the zig-zags here: the Monte Carlo covers them). `kvlcc2_rudder_area_uncertainty.png`: the turning "
        "indices (crosses: the Monte Carlo's 95th percentiles).",
        "",
        f"| uncertainty | nominal coefficients | {CONFIDENCE:.0%} first order | {CONFIDENCE:.0%} Monte Carlo |",
        # the captive case's nominal coefficients are the identified ones, the early design's the vessel file's
        "| --- | --- | --- | --- |",
    ]

    def area(value: float) -> str:
        return f"{value:.1f} m²" if np.isfinite(value) else f"above {AREAS[-1]:g} m²"

    for case in cases:
        lines.append(f"| {case.label} | {area(case.smallest_area('nominal'))} | "
                     f"{area(case.smallest_area('first_order'))} | "
                     f"{area(case.smallest_area('monte_carlo'))} |")
    lines += ["", "Per area: the advance / Lpp (nominal, first-order 95 % bound); the fractions of samples meeting the "
              "turning criteria, and every criterion:",
              "", "| area | " + " | ".join(c.label for c in cases) + " |",
              "| --- | " + " | ".join("---" for _ in cases) + " |"]
    for k, a in enumerate(AREAS):
        cells = []
        for case in cases:
            c = case.cases[k]
            i = c.propagation.of.index("advance")
            cells.append(f"{c.propagation.nominal[i]:.3f}, {c.first_order_bound()['advance']:.3f}; "
                         f"{c.monte_carlo_compliance(zigzags=False):.0%}, {c.monte_carlo_compliance():.0%}")
        lines.append(f"| {a:g} m² | " + " | ".join(cells) + " |")
    return lines
