"""shipsym: a 6-DOF ship simulator on CasADi with the forcing method of Babarit & Charlou (2023).

The public API is what this module exports::

    import shipsym
    sc = shipsym.load_scenario("scenarios/kvlcc2_turning_35_stbd.yaml")   # frozen Scenario
    model = shipsym.ShipModel(sc)                                           # symbolic, built once
    res = shipsym.simulate(model, t_end=600.0, solver="dopri5", rtol=1e-8,
                           parameters={"rudder.area": 120.0})
    ds = res.to_dataset()                                                   # xarray.Dataset
    psi = res["psi"]                                                        # numpy array, by name

Every name but the errors is imported when first used, so that `import shipsym` stays quick. The studies on
the same model are exported too: `manoeuvre_indices(res)` (turning circle and zig-zag, IMO criteria),
`solve_equilibrium(model, …)`, `self_propulsion_point(model, speed)`, `linearise(eq)`,
`analyse_stability(scenario, …)`, `load_polar_spec(path)` and `compute_polar(spec)`, `load_sweep_spec(path)`
and `sweep(spec)`, `sensitivities(scenario, of, wrt)`, `propagate(…)`, `load_captive_spec(path)` and
`run_captive(spec)`, `read_measured(path)` and `identify(ds)`; a vessel from main particulars:
`read_particulars(path)`, `estimate_vessel(particulars)`, `vessel_file_text(estimate)` and `check_vessel(path,
speed)`; co-simulation: `export_fmu(scenario, path, FmuOptions(...))` (an FMI 2.0 or 3.0 FMU); the figures of
results (matplotlib `Figure` objects, no pyplot): `run_figure(ds)`, `polar_figure(ds)`, `captive_figure(ds)`,
`spiral_figure(…)`.

Everything else (subpackages `scenario`, `core`, `io`, `hydro`, `forces`, `estimate`, `solvers`, `loading`, `fmi`,
`analysis`, `captive`, `studies`, `verification`) is reachable for those who need it, but only these names are the
contract.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import (AnalysisError, DivergenceError, ExportError, ForcingError, ParameterError, ScenarioError,
                     ShipsymError, SolverError, VariableError)
from .lazy import lazy_exports
from .version import __version__

if TYPE_CHECKING:  # the same names, explicit for IDEs, type checkers and Sphinx (a test keeps them equal)
    from .analysis.equilibrium import self_propulsion_point, solve_equilibrium
    from .analysis.manoeuvres import indices as manoeuvre_indices
    from .analysis.polar import compute_polar, load_polar_spec
    from .analysis.sensitivity import sensitivities
    from .analysis.stability import analyse_stability, linearisations as linearise
    from .analysis.sweep import load_sweep_spec, sweep
    from .analysis.uncertainty import propagate
    from .captive.identify import identify
    from .captive.measured import read_measured
    from .captive.programme import load_captive_spec
    from .captive.run import run_programme as run_captive
    from .core.model import ShipModel
    from .estimate.particulars import read_particulars
    from .estimate.vessel import estimate_vessel, vessel_file_text
    from .fmi.export import export_fmu, FmuOptions
    from .io.plotting import captive_figure, polar_figure, run_figure, spiral_figure
    from .loading.scenario_file import load_scenario, parse_scenario
    from .scenario.spec import Scenario
    from .solvers.base import SimulationResult
    from .solvers.simulate import prepare, PreparedRun, simulate
    from .studies.vessel_check import check_vessel
    from . import solvers

#: the core of the API, imported on first use too (`import shipsym` does not load CasADi: `shipsym --help` and
#: an extension's command registration stay quick)
_CORE = {
    "ShipModel": ("shipsym.core.model", "ShipModel"),
    "Scenario": ("shipsym.scenario.spec", "Scenario"),
    "load_scenario": ("shipsym.loading.scenario_file", "load_scenario"),
    "parse_scenario": ("shipsym.loading.scenario_file", "parse_scenario"),
    "SimulationResult": ("shipsym.solvers.base", "SimulationResult"),
    "PreparedRun": ("shipsym.solvers.simulate", "PreparedRun"),
    "prepare": ("shipsym.solvers.simulate", "prepare"),
    "simulate": ("shipsym.solvers.simulate", "simulate"),
    "solvers": ("shipsym.solvers", None),
}
#: exported names imported on first use: name -> (module, attribute)
_STUDIES = {
    "manoeuvre_indices": ("shipsym.analysis.manoeuvres", "indices"),
    "solve_equilibrium": ("shipsym.analysis.equilibrium", "solve_equilibrium"),
    "self_propulsion_point": ("shipsym.analysis.equilibrium", "self_propulsion_point"),
    "linearise": ("shipsym.analysis.stability", "linearisations"),
    "analyse_stability": ("shipsym.analysis.stability", "analyse_stability"),
    "load_polar_spec": ("shipsym.analysis.polar", "load_polar_spec"),
    "compute_polar": ("shipsym.analysis.polar", "compute_polar"),
    "load_captive_spec": ("shipsym.captive.programme", "load_captive_spec"),
    "run_captive": ("shipsym.captive.run", "run_programme"),
    "read_measured": ("shipsym.captive.measured", "read_measured"),
    "identify": ("shipsym.captive.identify", "identify"),
    "load_sweep_spec": ("shipsym.analysis.sweep", "load_sweep_spec"),
    "sweep": ("shipsym.analysis.sweep", "sweep"),
    "sensitivities": ("shipsym.analysis.sensitivity", "sensitivities"),
    "propagate": ("shipsym.analysis.uncertainty", "propagate"),
    "read_particulars": ("shipsym.estimate.particulars", "read_particulars"),
    "estimate_vessel": ("shipsym.estimate.vessel", "estimate_vessel"),
    "vessel_file_text": ("shipsym.estimate.vessel", "vessel_file_text"),
    "check_vessel": ("shipsym.studies.vessel_check", "check_vessel"),
    "run_figure": ("shipsym.io.plotting", "run_figure"),
    "polar_figure": ("shipsym.io.plotting", "polar_figure"),
    "captive_figure": ("shipsym.io.plotting", "captive_figure"),
    "spiral_figure": ("shipsym.io.plotting", "spiral_figure"),
    "export_fmu": ("shipsym.fmi.export", "export_fmu"),
    "FmuOptions": ("shipsym.fmi.export", "FmuOptions"),
}


__getattr__ = lazy_exports("shipsym", globals(), {**_CORE, **_STUDIES})


__all__ = [
    "__version__",
    "analyse_stability",
    "AnalysisError",
    "captive_figure",
    "check_vessel",
    "compute_polar",
    "DivergenceError",
    "estimate_vessel",
    "export_fmu",
    "ExportError",
    "FmuOptions",
    "ForcingError",
    "identify",
    "linearise",
    "load_captive_spec",
    "load_polar_spec",
    "load_scenario",
    "load_sweep_spec",
    "manoeuvre_indices",
    "ParameterError",
    "parse_scenario",
    "polar_figure",
    "prepare",
    "PreparedRun",
    "propagate",
    "read_measured",
    "read_particulars",
    "run_captive",
    "run_figure",
    "Scenario",
    "ScenarioError",
    "self_propulsion_point",
    "sensitivities",
    "ShipModel",
    "ShipsymError",
    "simulate",
    "SimulationResult",
    "solve_equilibrium",
    "SolverError",
    "solvers",
    "spiral_figure",
    "sweep",
    "VariableError",
    "vessel_file_text",
]
