"""Sweeps: one scenario run over many parameter sets (a full grid, a list of cases or random samples), keeping
per run what the study needs (manoeuvre indices, values at output times, extremes, time series if asked).

The scenario's model is built once per process and its loop prepared once (`prepare`); every run only sets
the parameter vector, so a sweep costs its runs and one build per worker.
"""
from __future__ import annotations

import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from ..core.model import ShipModel
from ..errors import AnalysisError, ScenarioError, ShipsymError
from ..loading.study_file import load_ship, open_study_file
from ..scenario.keys import Key, table
from ..scenario.schema import Node
from ..scenario.spec import Scenario
from ..scenario.units import parse_quantity
from ..scenario.yamlfile import path_argument
from ..solvers.base import TimeGrid, memory_budget
from .indices import INDEX_UNITS, LABELS
from .manoeuvres import indices

#: the most runs one sweep may have
MAX_RUNS = 1_000_000

SWEEP_SETS = {"simulation.solver*": "give the solver in the scenario; the sweep runs it as it is"}

SWEEP_KEYS = table(
    "sweep",
    "What varies: exactly one of grid, cases or samples; parameters by their model names (`rudder.area`, "
    "`mmg_hull.Y_v`), values with units or SI numbers.",
    grid=Key("a full grid: {parameter: [values] or {from, to, step}}, one dimension per parameter", "mapping",
             condition="one of grid, cases or samples"),
    cases=Key("a list of cases, each {parameter: value, …}", "list", condition="one of grid, cases or samples"),
    samples=Key("random samples {count, seed, uniform: {p: [low, high]}, normal: {p: {mean, std}}, "
                "multivariate: {names, mean, covariance}} (SI numbers in the multivariate normal)", "mapping",
                condition="one of grid, cases or samples"),
    integrator=Key("runs: one run per case (the scenario's solver); batch: turning circles or zig-zags "
                   "integrated together in one compiled call, DOPRI5 per case with the scenario's rtol, atol, the "
                   "indices' events (and a zig-zag's reversals) inside (keeps the indices only)", "string",
                   required=False, default="runs",
                   choices=("runs", "batch"), why_default="each case as `shipsym run` would run it"),
)
KEEP_KEYS = table(
    "keep",
    "What each run keeps.",
    indices=Key("the manoeuvre indices of a turning circle or zig-zag (with a rudder)", "boolean", required=False,
                default=True, why_default="what a manoeuvring sweep is for"),
    at=Key("values at output times: {variable: [times]}", "mapping", required=False, why_default="none"),
    extremes=Key("variables whose largest and smallest values are kept", "list", required=False,
                 why_default="none"),
    series=Key("variables kept as whole time series (memory: runs x outputs)", "list", required=False,
               why_default="none (only if asked)"),
)


@dataclass(frozen=True)
class SweepSpec:
    """A sweep file, read and checked."""

    name: str
    text: str
    path: Path
    ship: Scenario
    kind: str  #: grid, cases or samples
    names: tuple[str, ...]  #: the parameters that vary
    #: grid: the values of each parameter (SI); cases and samples: one row of values per run
    values: tuple[np.ndarray, ...]
    keep_indices: bool
    at: tuple[tuple[str, float], ...]  #: (variable, time s)
    extremes: tuple[str, ...]
    series: tuple[str, ...]
    #: the ship's model, built once when the file is read (its parameters check the values)
    model: ShipModel = field(repr=False, compare=False)
    #: the output times of every run, s
    times: np.ndarray = field(repr=False, compare=False)
    #: runs (one run per case) or batch (turning circles in one compiled call, `batch.TurningBatch`)
    integrator: str = "runs"

    @property
    def runs(self) -> int:
        return int(np.prod([len(v) for v in self.values])) if self.kind == "grid" else len(self.values[0])

    def case_values(self) -> np.ndarray:
        """runs x parameters: the values (SI) of every run, grid points in C order."""
        if self.kind == "grid":
            mesh = np.meshgrid(*self.values, indexing="ij")
            return np.stack([m.ravel() for m in mesh], axis=1)
        return np.stack(self.values, axis=1)


def _parameter_value(model: ShipModel, name: str, value: Any, where: str) -> float:
    if name not in model.parameters.names:
        import difflib

        near = difflib.get_close_matches(name, model.parameters.names, n=1)
        raise ScenarioError(where, f"the ship has no parameter {name!r}" + (f"; did you mean {near[0]!r}?" if near
                                                                            else ""))
    _refuse_bare_number(model, name, value, where)
    try:
        return model.parameters.checked(model.parameters.index(name), value)
    except ScenarioError as exc:
        raise ScenarioError(where, exc.message) from None


def _refuse_bare_number(model: ShipModel, name: str, value: Any, where: str) -> None:
    """A sweep file follows the scenario files' rule: a value of a parameter with a unit carries its unit (`100
    rpm`, not 100, which ran as 100 rad/s); a bare 0 and dimensionless parameters' numbers are taken as they are."""
    unit = model.parameters.units[model.parameters.index(name)]
    bare = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if bare and unit not in ("", "1") and value != 0:
        raise ScenarioError(where, f"{value!r}: a bare number; {name} is in {unit}: give the unit, e.g. "
                                   f"'{value:g} {unit}' (values with units, as in scenario files)")


def _at(path: str, key: Any) -> str:
    """The YAML path of `key` under `path` (an error's location)."""
    return ".".join((path, str(key)))


def _in_unit(model: ShipModel, name: str, value: Any, where: str) -> float:
    """A value with a unit (a bare number only for a dimensionless parameter), in the unit of parameter `name` (no
    range: a spread, a step)."""
    _refuse_bare_number(model, name, value, where)
    return model.parameters.in_si(model.parameters.index(name), value, where)


def _grid_values(model: ShipModel, node: Node, name: str) -> np.ndarray:
    where = node.sub(name)
    raw = node.data[name]
    if isinstance(raw, dict):
        extra = set(raw) - {"from", "to", "step"}
        if extra or len(raw) != 3:
            raise ScenarioError(where, "expected a list of values or {from, to, step}")
        lo, hi = (_parameter_value(model, name, raw[k], _at(where, k)) for k in ("from", "to"))
        step = _in_unit(model, name, raw["step"], _at(where, "step"))
        if not step > 0 or hi < lo:
            raise ScenarioError(where, f"expected from <= to and a positive step; got {lo:g}, {hi:g}, {step:g} (SI)")
        count = int(np.floor((hi - lo) / step + 1e-9)) + 1
        if count > MAX_RUNS:
            raise ScenarioError(where, f"{count:,} values: more than {MAX_RUNS:,}")
        return lo + step * np.arange(count)
    items = raw if isinstance(raw, list) else [raw]
    if not items:
        raise ScenarioError(where, "expected at least one value")
    return np.array([_parameter_value(model, name, v, f"{where}[{k}]") for k, v in enumerate(items)])


def _samples(model: ShipModel, node: Node) -> tuple[tuple[str, ...], tuple[np.ndarray, ...]]:
    count = int(node.number("count", positive=True, integer=True))
    if count > MAX_RUNS:
        raise ScenarioError(node.sub("count"), f"more than {MAX_RUNS:,} samples")
    seed = node.number("seed", 0, integer=True, between=(0, 2**63 - 1))  # numpy's seeds: whole numbers >= 0
    rng = np.random.default_rng(int(seed))
    names: list[str] = []
    columns: list[np.ndarray] = []
    for name, bounds in node.node("uniform", {}).data.items():
        where = _at(node.sub("uniform"), name)
        if not isinstance(bounds, list) or len(bounds) != 2:
            raise ScenarioError(where, "expected [low, high]")
        lo, hi = (_parameter_value(model, name, b, f"{where}[{k}]") for k, b in enumerate(bounds))
        if not hi > lo:
            raise ScenarioError(where, "expected low < high")
        names.append(name)
        columns.append(rng.uniform(lo, hi, count))
    for name, spec in node.node("normal", {}).data.items():
        where = _at(node.sub("normal"), name)
        if not isinstance(spec, dict) or set(spec) != {"mean", "std"}:
            raise ScenarioError(where, "expected {mean, std}")
        mean = _parameter_value(model, name, spec["mean"], _at(where, "mean"))
        std = _in_unit(model, name, spec["std"], _at(where, "std"))  # a spread: the parameter's unit, not its range
        if not std >= 0:
            raise ScenarioError(_at(where, "std"), "expected a standard deviation >= 0")
        names.append(name)
        columns.append(rng.normal(mean, std, count))
    if node.has("multivariate"):
        mv = node.node("multivariate")
        mv_names = [str(n) for n in mv.list("names")]
        n = len(mv_names)
        try:  # SI numbers (YAML reads 1e-6 as text: float() takes it)
            mean = np.array([float(v) for v in mv.list("mean")])
            cov = np.array([[float(v) for v in row] for row in mv.list("covariance")])
        except (TypeError, ValueError):
            raise ScenarioError(mv.path, f"expected {n} means and a {n}x{n} covariance of SI numbers") from None
        if mean.shape != (n,) or cov.shape != (n, n):
            raise ScenarioError(mv.path, f"expected {n} means and a {n}x{n} covariance (SI)")
        if not np.allclose(cov, cov.T) or np.linalg.eigvalsh(0.5 * (cov + cov.T)).min() < -1e-12 * np.abs(cov).max():
            raise ScenarioError(mv.sub("covariance"), "expected a symmetric positive semi-definite matrix")
        for name in mv_names:
            _parameter_value(model, name, float(mean[mv_names.index(name)]), f"{mv.sub('names')}")
        draws = rng.multivariate_normal(mean, cov, count)
        names += mv_names
        columns += [draws[:, k] for k in range(n)]
        mv.finish()
    node.finish()
    if not names:
        raise ScenarioError(node.path, "no parameter is sampled: give uniform, normal or multivariate")
    if len(set(names)) < len(names):
        raise ScenarioError(node.path, "a parameter is sampled twice")
    return tuple(names), tuple(columns)


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read a sweep file (see ``scenarios/kvlcc2_rudder_sweep.yaml``).

    Parameters
    ----------
    path : str or os.PathLike
        The YAML file: ``ship`` (a scenario, with edits), ``sweep`` (grid, cases or samples of parameters by
        name, values with units) and ``keep`` (what each run keeps).

    Returns
    -------
    SweepSpec
        The ship, the parameter values (SI) and what to keep.
    """
    path = path_argument(path, "load_sweep_spec")
    text, top, name = open_study_file(path, "sweep")
    ship = load_ship(top, overridden=SWEEP_SETS)
    model = ShipModel(ship)
    sweep = top.node("sweep")
    sweep.schema = SWEEP_KEYS
    kind = sweep.one_of("grid", "cases", "samples")
    if kind == "grid":
        grid = sweep.node("grid")
        names = tuple(str(k) for k in grid.data)
        if not names:
            raise ScenarioError(grid.path, "expected at least one parameter")
        values = tuple(_grid_values(model, grid, n) for n in names)
    elif kind == "cases":
        cases = sweep.list("cases")
        if not cases or not all(isinstance(c, dict) and c for c in cases):
            raise ScenarioError(sweep.sub("cases"), "expected a list of {parameter: value} mappings")
        names = tuple(dict.fromkeys(str(k) for c in cases for k in c))
        defaults = model.parameter_values()
        rows = []
        for k, case in enumerate(cases):
            rows.append([_parameter_value(model, n, case[n], _at(f"{sweep.sub('cases')}[{k}]", n)) if n in case
                         else float(defaults[model.parameters.index(n)]) for n in names])
        values = tuple(np.array(col) for col in zip(*rows))
    else:
        names, values = _samples(model, sweep.node("samples"))
    integrator = sweep.string("integrator", "runs", choices=("runs", "batch"))
    sweep.finish()
    keep = top.node("keep", {})
    keep.schema = KEEP_KEYS
    keep_indices = keep.boolean("indices", True)
    at_node = keep.node("at", {})
    known = set(model.state_names) | {ch.name for ch in model.channels} | {"phi", "theta", "psi"}
    at = []
    for var, times in at_node.data.items():
        if var not in known:
            raise ScenarioError(at_node.sub(str(var)), "no such state or output variable")
        items = times if isinstance(times, list) else [times]
        at += [(str(var), parse_quantity(t, "time", f"{at_node.sub(str(var))}[{k}]")) for k, t in enumerate(items)]
    extremes = tuple(str(v) for v in keep.list("extremes", []))
    series = tuple(str(v) for v in keep.list("series", []))
    for key, variables in (("extremes", extremes), ("series", series)):
        for v in variables:
            if v not in known:
                raise ScenarioError(keep.sub(key), f"no such state or output variable: {v!r}")
    keep.finish()
    top.finish()
    sim = ship.simulation
    times = TimeGrid.between(sim.t_start, sim.t_end, sim.output_step).times
    spec = SweepSpec(name, text, path, ship, kind, names, values, keep_indices, tuple(at), extremes, series, model,
                     times, integrator)
    if integrator == "batch":
        if at or extremes or series or not keep_indices:
            raise ScenarioError(sweep.sub("integrator"), "the batch keeps the turning indices only: remove keep.at, "
                                "keep.extremes and keep.series (or use integrator: runs)")
        from .batch import batch_kind

        try:
            batch_kind(ship, model)
        except AnalysisError as exc:
            raise ScenarioError(sweep.sub("integrator"), f"{exc}: use integrator: runs") from None
    if spec.runs > MAX_RUNS:
        raise ScenarioError("sweep", f"{spec.runs:,} runs: more than {MAX_RUNS:,}")
    size = 8.0 * spec.runs * (len(series) * len(times) + len(at) + 2 * len(extremes) + len(INDEX_UNITS)
                              + len(names))
    if size > memory_budget():
        raise ScenarioError("keep", f"{spec.runs:,} runs would keep about {size / 1e9:.3g} GB, over the memory "
                                    f"budget of {memory_budget() / 1e9:g} GB (SHIPSYM_MEMORY_BUDGET): fewer runs "
                                    "or fewer series")
    step = sim.output_step
    for var, t in at:
        k = (t - sim.t_start) / step
        if not (sim.t_start - 1e-9 <= t <= sim.t_end + 1e-9) or abs(k - round(k)) > 1e-6:
            raise ScenarioError(_at("keep.at", var), f"{t:g} s is not an output time (every {step:g} s from "
                                                  f"{sim.t_start:g} s to {sim.t_end:g} s)")
    return spec


def _keep(spec: SweepSpec, res) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if spec.keep_indices:
        out.update(indices(res).values)
    for var, t in spec.at:
        k = int(np.argmin(np.abs(res.t - t)))
        out[f"{var}_at_{t:g}s"] = float(res[var][k])
    for var in spec.extremes:
        values = res[var]
        out[f"{var}_max"], out[f"{var}_min"] = float(np.max(values)), float(np.min(values))
    for var in spec.series:
        out[f"{var}_series"] = np.asarray(res[var], dtype=float)
    return out


def case_label(spec: SweepSpec, row: Sequence[float], k: int) -> str:
    """Which run this is, for its errors: its place and its parameters in their units (`case 3 of 18: rudder.area
    = 90 m^2, mmg_hull.Y_v = -0.33`)."""
    table = spec.model.parameters

    def shown(name: str, value: float) -> str:
        unit = table.units[table.index(name)]
        return f"{name} = {float(value):g}" + (f" {unit}" if unit not in ("", "1") else "")

    values = ", ".join(shown(n, v) for n, v in zip(spec.names, row))
    return f"{'grid point' if spec.kind == 'grid' else 'case'} {k} of {spec.runs} ({values})"


def _run_case(spec: SweepSpec, run, row: Sequence[float], k: int) -> dict[str, Any]:
    """One run's kept values; an error names the case (its place and parameters) before its own message."""
    try:
        return _keep(spec, run.run(parameters=dict(zip(spec.names, map(float, row)))))
    except ShipsymError as exc:
        message = f"{spec.name}: {case_label(spec, row, k)}: {exc}"
        raise (ScenarioError("", message) if isinstance(exc, ScenarioError) else type(exc)(message)) from None


def _run_chunk(work: tuple[str, int, list[list[float]]]) -> list[dict[str, Any]]:
    """Runs of a chunk of cases (in a worker process): the model built (or loaded from the cache) once."""
    from ..solvers.simulate import prepare

    path, first, rows = work
    spec = load_sweep_spec(path)
    run = prepare(spec.model)
    return [_run_case(spec, run, row, first + j) for j, row in enumerate(rows)]


def check_workers(workers: int) -> None:
    """Refuse a local pool of fewer than one process."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ScenarioError("workers", f"expected a whole number of processes, at least 1; got {workers!r}")


def sweep(spec: SweepSpec | str | Path, *, workers: int = 2, dask_address: str | None = None,
          progress: Callable[[int, int], None] | None = None,
          announce: Callable[[str], None] | None = None) -> "xr.Dataset":  # noqa: F821
    """Run a sweep and gather what each run keeps.

    Parameters
    ----------
    spec : SweepSpec or path
        From `load_sweep_spec`, or its file.
    workers : int
        Processes of the local pool (1: in this process).
    dask_address : str, optional
        A Dask scheduler instead.
    progress : callable, optional
        Called as ``progress(done, total)`` as chunks of runs finish.
    announce : callable, optional
        Hears the number of runs and the time estimate after the first run.

    Returns
    -------
    xarray.Dataset
        Grid: one dimension per parameter (coordinates in SI); cases and samples: a ``case`` dimension with
        the parameters as variables. Variables: the manoeuvre indices (units in their attributes), the values
        at times (``u_at_600s``), extremes (``phi_max``, ``phi_min``) and series (dims ..., ``time``).
    """
    from ..parallel import check_scheduler, parallel_map
    from ..solvers.simulate import prepare

    check_workers(workers)
    if not isinstance(spec, SweepSpec):
        spec = load_sweep_spec(spec)
    if dask_address:  # before any run: a sweep of two runs never asked the scheduler and exited 0
        if spec.integrator == "batch":
            raise ScenarioError("--dask", "the batch integrator runs its cases together in this process: drop "
                                          "--dask, or use integrator: runs")
        check_scheduler(dask_address)
    rows = spec.case_values()
    if spec.integrator == "batch":
        return _dataset(spec, _batch(spec, rows, progress, announce))
    run = prepare(spec.model)
    results = []
    for k, row in enumerate(rows[:2], start=1):  # the first run may wait for the loop's compilation; the second timed
        tic = time.perf_counter()
        results.append(_run_case(spec, run, row, k))
        per_run = time.perf_counter() - tic
    if announce is not None:
        announce(f"{spec.name}: {spec.runs:,} runs of {spec.ship.name}, about {per_run * spec.runs:.3g} s on one "
                 f"core ({per_run * 1e3:.3g} ms a run)")
    rest = [list(map(float, r)) for r in rows[2:]]
    if rest:
        if workers <= 1 and not dask_address:
            for k, row in enumerate(rest, start=3):
                results.append(_run_case(spec, run, row, k))
                if progress is not None and (k % max(1, spec.runs // 10) == 0 or k == spec.runs):
                    progress(k, spec.runs)
        else:
            size = max(1, int(np.ceil(len(rest) / (4 * max(workers, 1)))))
            chunks = [(str(spec.path), 3 + k, rest[k:k + size]) for k in range(0, len(rest), size)]
            for part in parallel_map(_run_chunk, chunks, dask_address=dask_address, workers=workers,
                                     progress=progress):
                results.extend(part)
    return _dataset(spec, results)


def _batch(spec: SweepSpec, rows: np.ndarray, progress, announce) -> list[dict[str, Any]]:
    """The manoeuvre indices of every case by the batch integrator (`batch.TurningBatch`, `batch.ZigzagBatch`), in
    this process."""
    from .batch import batch_for

    batch = batch_for(spec.ship)
    tic = time.perf_counter()
    first = batch.run(spec.names, rows[:batch.batch])
    if announce is not None:
        per = (time.perf_counter() - tic) / len(first.rows)
        announce(f"{spec.name}: {spec.runs:,} manoeuvres of {spec.ship.name} in batches of {batch.batch}, about "
                 f"{per * spec.runs:.3g} s ({per * 1e3:.3g} ms a case)")
    parts = [first.indices]
    for start in range(batch.batch, len(rows), batch.batch):
        parts.append(batch.run(spec.names, rows[start:start + batch.batch]).indices)
        if progress is not None:
            progress(min(start + batch.batch, len(rows)), len(rows))
    table = np.vstack(parts)
    if np.isnan(table).any():
        bad = int(np.argmax(np.isnan(table).any(axis=1)))
        raise AnalysisError(f"case {bad} ({dict(zip(spec.names, rows[bad]))}): the manoeuvre is not complete by "
                            "t_end (a turn short of 180 deg, a zig-zag short of three reversals)")
    return [dict(zip(batch.indices, map(float, r))) for r in table]


def _dataset(spec: SweepSpec, results: list[dict[str, Any]]) -> "xr.Dataset":  # noqa: F821
    """What the runs kept, as one Dataset (dims by the sweep's kind; units from the model and the indices)."""
    import xarray as xr

    from ..io.results import result_attributes

    model = spec.model
    keys = list(results[0])
    units = {**INDEX_UNITS}
    unit_of = dict(zip(model.state_names, model.state_units)) | {ch.name: ch.unit for ch in model.channels}
    unit_of |= {"phi": "rad", "theta": "rad", "psi": "rad"}
    if spec.kind == "grid":
        shape = tuple(len(v) for v in spec.values)
        dims = tuple(spec.names)
        coords = {n: (n, v, {"units": model.parameters.units[model.parameters.index(n)]})
                  for n, v in zip(spec.names, spec.values)}
    else:
        shape = (spec.runs,)
        dims = ("case",)
        coords = {"case": np.arange(spec.runs)}
    data = {}
    for key in keys:
        values = np.array([r[key] for r in results])
        match = re.match(r"(.+?)(_at_.+s|_max|_min|_series)$", key)
        unit = units.get(key) or (unit_of.get(match.group(1), "") if match else "")
        long_name = LABELS.get(key, key.replace("_", " "))
        if key.endswith("_series"):
            data[key] = ((*dims, "time"), values.reshape(*shape, -1), {"units": unit, "long_name": long_name})
        else:
            data[key] = (dims, values.reshape(shape), {"units": unit, "long_name": long_name})
    if spec.series:
        coords["time"] = ("time", spec.times, {"units": "s"})
    if spec.kind != "grid":
        for n, v in zip(spec.names, spec.values):
            data[n] = (("case",), v, {"units": model.parameters.units[model.parameters.index(n)]})
    attrs = result_attributes("sweep", spec.name, spec.text)
    attrs.update({"sweep_kind": spec.kind, "swept_parameters": " ".join(spec.names), "runs": spec.runs})
    return xr.Dataset(data, coords=coords, attrs=attrs)
