"""FMI cross-check artefacts of an exported FMU: the folder layout and files of the Modelica Association's
FMI cross-check rules (`<fmi version>/<cs|me>/<platform>/shipsym/<version>/<model>/`: the FMU, `_ref.csv`, the
reference result computed by `shipsym run` with the FMU's own RK4 step, `_in.csv`, its inputs, `_ref.opt`, the
experiment, and `ReadMe.txt`), so that other tools can check that they import it correctly."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from ..core.model import ShipModel
from ..io.files import atomic_write
from ..scenario.spec import Scenario
from ..solvers.simulate import simulate
from ..version import __version__
from .export import PLATFORM, FmuOptions, co_simulation_scenario, identifier
from .variables import layout

#: the cross-check rules' largest CSV file, bytes
MAX_CSV_BYTES = 1_000_000
#: the relative tolerance the reference is given with (the rules' band around the reference signals)
REFERENCE_TOLERANCE = 1e-4


def _csv(names: list[str], rows: np.ndarray) -> str:
    head = ",".join(f'"{n}"' if n != "time" else n for n in names)
    return head + "\n" + "\n".join(",".join(f"{v:.12g}" for v in row) for row in rows) + "\n"


def reference_rows(model: ShipModel) -> tuple[list[str], np.ndarray]:
    """The reference result: time, the states and the Euler angles at the output times, thinned to the rules'
    file size."""
    res = simulate(model)
    names = list(model.state_names) + [n for n in ("phi", "theta", "psi") if n not in model.state_names]
    table = np.column_stack([res.t] + [res[n] for n in names])
    row_bytes = 14 * table.shape[1]
    every = max(1, int(np.ceil(table.shape[0] * row_bytes / (0.9 * MAX_CSV_BYTES))))
    keep = np.r_[np.arange(0, table.shape[0] - 1, every), table.shape[0] - 1]
    return ["time"] + names, table[keep]


def write_cross_check(scenario: Scenario, fmu: str | Path, directory: str | Path,
                      options: FmuOptions = FmuOptions()) -> list[Path]:
    """The cross-check folders of `fmu` (exported from `scenario` with `options`) under `directory`."""
    from ..io.files import checked_folder

    checked_folder(directory, "directory")
    scn = co_simulation_scenario(scenario)
    model = ShipModel(scn)
    lay = layout(model, options.model_exchange, options.co_simulation)
    ident = identifier(scn.name)
    names, rows = reference_rows(model)
    sim = scn.simulation
    inputs = [v for v in lay.variables if v.causality == "input"]
    in_rows = np.array([[sim.t_start] + [v.start for v in inputs], [sim.t_end] + [v.start for v in inputs]])
    texts = {
        f"{ident}_ref.csv": _csv(names, rows),
        f"{ident}_in.csv": _csv(["time"] + [v.name for v in inputs], in_rows),
        f"{ident}_ref.opt": (f"StartTime, {sim.t_start!r}\nStopTime, {sim.t_end!r}\nStepSize, {sim.output_step!r}\n"
                             f"RelTol, {REFERENCE_TOLERANCE!r}\n"),
        "ReadMe.txt": (f"{scn.name}: exported by shipsym {__version__} (shipsym fmu).\n{scn.description.strip()}\n"
                       f"The reference result is shipsym run's fixed-step RK4 with the FMU's internal step "
                       f"({sim.dt:g} s); the inputs are held at their start values.\n"),
    }
    written = []
    kinds = [k for k, on in (("cs", options.co_simulation), ("me", options.model_exchange)) if on]
    for kind in kinds:
        folder = (Path(directory) / f"{options.fmi_version}.0" / kind / PLATFORM[options.fmi_version] / "shipsym"
                  / __version__ / ident)
        folder.mkdir(parents=True, exist_ok=True)
        target = folder / f"{ident}.fmu"
        atomic_write(target, lambda tmp: shutil.copyfile(fmu, tmp))
        written.append(target)
        for name, text in texts.items():
            atomic_write(folder / name, lambda tmp, text=text: Path(tmp).write_text(text))
            written.append(folder / name)
    return written
