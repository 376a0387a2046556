"""The names an extension package builds on, beside the top-level API (`ocp`, the optimal-control layer,
uses only these and `shipsym`'s own exports; a test checks it).

- compiled loops: `LoopBuild` (generated C, cached by source hash, upgraded to the optimised build when it is
  ready), `wait_for_background_builds`, `rk4_step` (one RK4 step of the augmented state as a CasADi function),
  `rk4_steps` (n steps over an interval, s to s; the heading of states is `model.heading(s)`);
- the rudder and its command types: `Rudder` (`with_command`), `RateCommand`, `AutopilotCommand`;
- study files: `open_study_file` (the guards of scenario files, name and description taken);
- results: `result_attributes`, `write_netcdf`, `checked_output`, `save_figure`; work in parallel:
  `parallel_map`; a stop a signal asked for: `check_stop`;
- the command line and the report: `register_command` is the contract of a `shipsym.commands` entry point
  (a function adding subparsers), `positive_seconds`, `announce` and `options_named` (the option that gave
  an argument named in the API's message) its helpers; `committed_scenario` and
  `scenarios_dir` read the committed scenarios a `shipsym.report_sections` entry point reproduces;
- units: `KNOT`, `DEGREE`;
- the model's names of the forcing's outputs: `forcing_force_name` ('mu_psi'), `extra_force_name` ('extra_force_N')
  (a force model's own are `rudder.output("Y")`, `rudder.state("delta")`, `rudder.parameter("area")`).

Names are imported on first use, so that registering a command does not load the numerics.
"""
from __future__ import annotations

from .lazy import lazy_exports

_NAMES = {
    "LoopBuild": ("shipsym.solvers.compiled", "LoopBuild"),
    "wait_for_background_builds": ("shipsym.solvers.compiled", "wait_for_background_builds"),
    "rk4_step": ("shipsym.solvers.rk4", "rk4_step"),
    "rk4_steps": ("shipsym.solvers.rk4", "rk4_steps"),
    "Rudder": ("shipsym.forces.rudder", "Rudder"),
    "RateCommand": ("shipsym.forces.rudder", "RateCommand"),
    "AutopilotCommand": ("shipsym.forces.rudder", "AutopilotCommand"),
    "open_study_file": ("shipsym.loading.study_file", "open_study_file"),
    "result_attributes": ("shipsym.io.results", "result_attributes"),
    "write_netcdf": ("shipsym.io.results", "write_netcdf"),
    "checked_output": ("shipsym.io.files", "checked_output"),
    "save_figure": ("shipsym.io.plotting", "save_figure"),
    "parallel_map": ("shipsym.parallel", "parallel_map"),
    "check_stop": ("shipsym.stopping", "check"),
    "positive_seconds": ("shipsym.commands.common", "positive_seconds"),
    "announce": ("shipsym.commands.common", "announce"),
    "options_named": ("shipsym.commands.common", "options_named"),
    "committed_scenario": ("shipsym.studies.common", "scenario"),
    "scenarios_dir": ("shipsym.studies.common", "scenarios_dir"),
    "KNOT": ("shipsym.scenario.units", "KNOT"),
    "DEGREE": ("shipsym.scenario.units", "DEGREE"),
    "lazy_exports": ("shipsym.lazy", "lazy_exports"),
    "forcing_force_name": ("shipsym.names", "forcing_force_name"),
    "extra_force_name": ("shipsym.names", "extra_force_name"),
}

__all__ = sorted(_NAMES)


__getattr__ = lazy_exports("shipsym.extend", globals(), _NAMES)
