"""Scenarios made from scenarios: DOFs held at their initial values by the forcing (the 3-DOF reduction, the
equilibrium's forced heading), and the columns of T_tau_mu named by shorthand (one table for every caller)."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..scenario.schema import Node
from ..scenario.spec import ForcingSpec, Scenario
from ..names import DOF_NAMES

#: the T_tau_mu column of each shorthand: a force along or a moment about one body axis at G
FORCE_SHORTHANDS = {
    "force_x": [1, 0, 0, 0, 0, 0], "force_y": [0, 1, 0, 0, 0, 0], "force_z": [0, 0, 1, 0, 0, 0],
    "moment_k": [0, 0, 0, 1, 0, 0], "moment_m": [0, 0, 0, 0, 1, 0], "moment_n": [0, 0, 0, 0, 0, 1],
}


def extra_force_column(item, path: str) -> tuple[list[float], str]:
    """A column of T_tau_mu from its YAML item (a shorthand, {side_force_at: x} or {vector: […]}) and its label."""
    if isinstance(item, str):
        if item not in FORCE_SHORTHANDS:
            raise ScenarioError(path, f"unknown shorthand {item!r}; expected one of {', '.join(FORCE_SHORTHANDS)}, "
                                "{side_force_at: <x>} or {vector: [6 numbers]}")
        return list(FORCE_SHORTHANDS[item]), item
    node = Node(item, path, Path("."))
    if node.has("side_force_at"):
        x = node.quantity("side_force_at", "length")
        node.finish()
        return [0, 1, 0, 0, 0, x], f"side force at x={x:g} m"
    vec = node.list("vector")
    node.finish()
    if len(vec) != 6:
        raise ScenarioError(f"{path}.vector", f"expected a 6-vector [X, Y, Z, K, M, N]; got {len(vec)} components")
    try:
        v = [float(c) for c in vec]
    except (TypeError, ValueError):
        raise ScenarioError(f"{path}.vector", "expected 6 numbers") from None
    if not any(v):
        raise ScenarioError(f"{path}.vector", "a zero column cannot force anything")
    return v, "vector [" + ", ".join(f"{c:g}" for c in v) + "]"


def hold_at_initial(scenario: Scenario, columns: Mapping[int, str]) -> Scenario:
    """The scenario with the DOFs of `columns` forced to their initial values, each by the T_tau_mu column of
    its shorthand (force_z, moment_n, …); DOFs the scenario already forces keep their motion and column."""
    from ..scenario.motions import Constant

    given = scenario.forcing
    motions = dict(given.motions) if given else {}
    by_dof = {d: (given.T_tau_mu[:, j], given.column_labels[j]) for j, d in enumerate(given.forced)} if given else {}
    for dof, shorthand in columns.items():
        if dof not in motions:
            motions[dof] = Constant(scenario.initial.dofs.get(DOF_NAMES[dof], 0.0))
            by_dof[dof] = (np.array(FORCE_SHORTHANDS[shorthand], dtype=float), shorthand)
    dofs = sorted(motions)  # columns pair with forced DOFs in DOF order
    forcing = ForcingSpec(motions, np.column_stack([by_dof[d][0] for d in dofs]), [by_dof[d][1] for d in dofs],
                          given.derivation if given else "closed_form", given.stabilisation if given else None)
    held = {DOF_NAMES[d] for d in columns}
    initial = scenario.initial.replace(dofs={k: v for k, v in scenario.initial.dofs.items() if k not in held})
    return scenario.replace(forcing=forcing, initial=initial)


def horizontal_only(scenario: Scenario) -> Scenario:
    """The scenario with heave, roll and pitch forced to their initial values (the 3-DOF MMG by forcing).

    T_tau_mu gets a vertical force, a roll and a pitch moment for them; other forced DOFs are kept.
    """
    held = hold_at_initial(scenario, {2: "force_z", 3: "moment_k", 4: "moment_m"})
    return held.replace(name=scenario.name + "_3dof")
