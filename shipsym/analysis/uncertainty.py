"""Uncertainty of manoeuvring predictions from the uncertainty of the model's coefficients (as the ITTC
recommended procedure 7.5-02-06-04 frames it for predictions from captive tests): a covariance of
coefficients propagated to turning indices and outputs at times

- to first order: Sigma_I = J Sigma J^T, with J the exact sensitivities (`sensitivity.sensitivities`), the
  interval nominal ± z sigma;
- by Monte Carlo: samples of the coefficients from the multivariate normal, one run each, the interval
  between the sample quantiles;

and where the two differ (a nonlinear index, a skewed distribution) the comparison says so.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Sequence

import numpy as np
from scipy.stats import norm

from ..core.model import ShipModel
from ..errors import AnalysisError, DivergenceError, ScenarioError
from ..scenario.spec import Scenario
from ..solvers.simulate import prepare
from .indices import TRACK, TURNING_INDICES, Dual, turning_values
from .sensitivity import Sensitivities, sensitivities

def covariance(std: Sequence[float], correlation: np.ndarray) -> np.ndarray:
    """The covariance matrix of standard errors and their correlation matrix."""
    s = np.asarray(std, dtype=float)
    return np.asarray(correlation, dtype=float) * np.outer(s, s)


@dataclass(frozen=True)
class Propagation:
    """Coefficient uncertainty propagated to quantities, to first order and by Monte Carlo.

    Attributes
    ----------
    of : tuple of str
        The quantities (turning indices, outputs at times).
    names : tuple of str
        The uncertain parameters; ``mean`` their values (SI), ``covariance`` their covariance.
    nominal : numpy.ndarray
        The quantities at the mean.
    first_order_std : numpy.ndarray
        sqrt(diag(J Sigma J^T)).
    samples : numpy.ndarray
        The Monte Carlo results, one row per sample (NaN where a run failed: ``failed`` counts them).
    level : float
        The confidence level of the intervals (0.95).
    """

    of: tuple[str, ...]
    names: tuple[str, ...]
    mean: np.ndarray
    covariance: np.ndarray
    nominal: np.ndarray
    first_order_std: np.ndarray
    samples: np.ndarray
    level: float
    seed: int
    sensitivities: Sensitivities

    @property
    def failed(self) -> int:
        return int(np.sum(~np.all(np.isfinite(self.samples), axis=1)))

    @property
    def z(self) -> float:
        return float(norm.ppf(0.5 + self.level / 2))

    def first_order_interval(self) -> np.ndarray:
        """[low, high] per quantity: nominal ± z sigma."""
        return np.column_stack([self.nominal - self.z * self.first_order_std,
                                self.nominal + self.z * self.first_order_std])

    def monte_carlo_std(self) -> np.ndarray:
        return np.nanstd(self.samples, axis=0, ddof=1)

    def monte_carlo_interval(self) -> np.ndarray:
        """[low, high] per quantity: the sample quantiles (1 - level)/2 and (1 + level)/2."""
        q = [(1 - self.level) / 2 * 100, (1 + self.level) / 2 * 100]
        return np.nanpercentile(self.samples, q, axis=0).T

    def differences(self) -> list[str]:
        """One line per quantity where the Monte Carlo answer differs from the first-order one by more than three
        times its own sampling error: the standard deviation (error sigma / sqrt(2 (n - 1))), the median's shift
        from the nominal value (1.2533 sigma / sqrt(n)) or the interval's asymmetry about the median (about
        0.96 / sqrt(n) for a normal distribution at 95 %)."""
        n = int(np.sum(np.all(np.isfinite(self.samples), axis=1)))
        lines = []
        mc_std = self.monte_carlo_std()
        low, high = self.monte_carlo_interval().T
        median = np.nanmedian(self.samples, axis=0)
        for i, q in enumerate(self.of):
            sigma = self.first_order_std[i]
            if not sigma > 0:
                continue
            rel = mc_std[i] / sigma - 1
            shift = (median[i] - self.nominal[i]) / sigma
            asym = ((high[i] - median[i]) - (median[i] - low[i])) / (high[i] - low[i])
            found = []
            if abs(rel) > 3 / np.sqrt(2 * (n - 1)):
                found.append(f"sigma {rel:+.0%} against first order")
            if abs(shift) > 3 * 1.2533 / np.sqrt(n):
                found.append(f"median {shift:+.2f} sigma from the nominal value")
            if abs(asym) > 3 * 0.96 / np.sqrt(n):
                found.append(f"interval {asym:+.0%} asymmetric about the median")
            if found:
                lines.append(f"{q}: Monte Carlo " + ", ".join(found) + " (nonlinear over the coefficients' spread)")
        return lines

    def table(self) -> str:
        fo, mc = self.first_order_interval(), self.monte_carlo_interval()
        head = (f"{'quantity':<20}{'nominal':>11}{'sigma (1st)':>13}{'sigma (MC)':>12}"
                f"{f'{self.level:.0%} first order':>26}{f'{self.level:.0%} Monte Carlo':>26}")
        lines = [head]
        mc_std = self.monte_carlo_std()
        for i, q in enumerate(self.of):
            lines.append(f"{q:<20}{self.nominal[i]:>11.4g}{self.first_order_std[i]:>13.3g}{mc_std[i]:>12.3g}"
                         f"{f'[{fo[i, 0]:.4g}, {fo[i, 1]:.4g}]':>26}{f'[{mc[i, 0]:.4g}, {mc[i, 1]:.4g}]':>26}")
        lines.append(f"({len(self.samples)} Monte Carlo samples, seed {self.seed}, {self.failed} failed)")
        return "\n".join(lines)


def _sample_values(res, of: Sequence[str], lpp: float, rudder_output: str) -> np.ndarray:
    """The quantities of one run (the turning indices as `manoeuvre_indices` defines them)."""
    t = res.t
    out = []
    found = None
    for q in of:
        if "@" in q:
            var, when = q.split("@")
            k = int(np.argmin(np.abs(t - float(when.rstrip("s")))))
            out.append(float(res[var][k]))
            continue
        if found is None:
            found = turning_values(t, *(Dual.constant(res[n]) for n in TRACK), res[rudder_output], lpp)
        out.append(float(found[q].value))
    return np.array(out)


#: the most Monte Carlo samples one propagation draws (a sweep's MAX_RUNS: 1e12 asked for 7 TB)
MAX_SAMPLES = 1_000_000


def propagate(scenario: Scenario, of: Sequence[str], names: Sequence[str], mean: Sequence[float],
              cov: np.ndarray, *, samples: int = 1000, seed: int = 0, level: float = 0.95,
              integrator: str = "runs", progress: Callable[[int, int], None] | None = None) -> Propagation:
    """Propagate a covariance of parameters to quantities, to first order and by Monte Carlo.

    Parameters
    ----------
    scenario : Scenario
        The run (its RK4 with its ``dt``: the sensitivities and the samples use the same discretisation).
    of : sequence of str
        Turning indices or outputs at times, as `sensitivities` takes them.
    names : sequence of str
        The uncertain parameters (model names).
    mean : sequence of float
        Their values (SI): the prediction's nominal parameters.
    cov : numpy.ndarray
        Their covariance (SI), symmetric positive semi-definite.
    samples : int
        Monte Carlo samples (at least 100).
    seed : int
        The random generator's seed (the samples are reproducible).
    level : float
        Confidence level of the intervals.
    integrator : str
        ``runs``: each sample a run of the scenario's RK4 (the sensitivities' discretisation); ``batch``: the
        samples' turning circles integrated together (`batch.TurningBatch`, DOPRI5 at the scenario's rtol and
        atol; turning indices only).
    progress : callable, optional
        Called as ``progress(done, total)`` during the Monte Carlo runs.

    Returns
    -------
    Propagation
        Nominal values, first-order and Monte Carlo standard deviations and intervals, and their differences.
    """
    names = tuple(names)
    try:
        mean, cov = np.asarray(mean, dtype=float), np.asarray(cov, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError("covariance", "expected numbers (SI) for the means and the covariance") from None
    if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(cov))):
        raise ScenarioError("covariance", "expected finite means and a finite covariance (SI)")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples > MAX_SAMPLES:
        raise ScenarioError("samples", f"expected a whole number of Monte Carlo samples up to {MAX_SAMPLES:,}; got "
                                       f"{samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ScenarioError("seed", f"expected a whole number >= 0; got {seed!r}")
    if cov.shape != (len(names), len(names)) or mean.shape != (len(names),):
        raise ScenarioError("covariance", f"expected {len(names)} means and a {len(names)}x{len(names)} covariance; "
                            f"got {mean.shape[0] if mean.ndim else 0} and {cov.shape}")
    if not np.allclose(cov, cov.T, rtol=1e-10, atol=0) or np.linalg.eigvalsh((cov + cov.T) / 2).min() < \
            -1e-10 * max(1e-300, np.abs(cov).max()):
        raise ScenarioError("covariance", "not symmetric positive semi-definite")
    if samples < 100:
        raise ScenarioError("samples", f"at least 100 Monte Carlo samples; got {samples}")
    sim = scenario.simulation
    scn = scenario.replace(simulation=replace(sim, solver="rk4"))
    model = ShipModel(scn)
    sens = sensitivities(scn, of, names, parameters=dict(zip(names, mean)))
    if sens.wrt != names:
        raise ScenarioError("names", "give parameter names, not patterns, with a covariance")
    J = sens.derivatives
    fo_std = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", J, cov, J), 0.0))
    rng = np.random.default_rng(seed)
    draws = rng.multivariate_normal(mean, cov, size=samples, method="eigh")
    if integrator == "batch":
        results = _batch_samples(scenario, sens.of, names, draws)
        return _checked(Propagation(sens.of, names, mean, cov, sens.values, fo_std, results, level, seed, sens))
    if integrator != "runs":
        raise ScenarioError("integrator", f"expected runs or batch; got {integrator!r}")
    run = prepare(model, solver="rk4")
    lpp = scenario.vessel.particular("lpp", "vessel")
    rudder = model.find_force("rudder")
    command = rudder.output("delta_command") if rudder is not None else ""
    results = np.full((samples, len(sens.of)), np.nan)
    for k, row in enumerate(draws):
        try:
            res = run.run(parameters=dict(zip(names, row)))
            results[k] = _sample_values(res, sens.of, lpp, command)
        except (AnalysisError, DivergenceError):
            pass  # a sample that does not complete the manoeuvre: counted in `failed`
        if progress is not None and ((k + 1) % max(1, samples // 10) == 0 or k + 1 == samples):
            progress(k + 1, samples)
    return _checked(Propagation(sens.of, names, mean, cov, sens.values, fo_std, results, level, seed, sens))


def _checked(out: Propagation) -> Propagation:
    """Refuse a Monte Carlo where more than 1 % of the samples did not complete the manoeuvre."""
    if out.failed > 0.01 * len(out.samples):
        raise AnalysisError(f"{out.failed} of {len(out.samples)} Monte Carlo runs did not complete the manoeuvre: "
                            "the coefficients' spread is too wide for these indices")
    return out


def _batch_samples(scenario: Scenario, of: Sequence[str], names: Sequence[str], draws: np.ndarray) -> np.ndarray:
    """The samples' turning indices by the batch integrator (NaN where a turn did not complete)."""
    from .batch import TurningBatch

    missing = [q for q in of if q not in TURNING_INDICES]
    if missing:
        raise ScenarioError("of", f"the batch gives the turning indices only, not {', '.join(missing)}: use "
                            "integrator runs")
    table = TurningBatch(ShipModel(scenario)).run(names, draws).indices
    return table[:, [TURNING_INDICES.index(q) for q in of]]
