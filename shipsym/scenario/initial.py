"""The `initial:` section of a scenario (or a mapping like it): DOF values, body velocities or DOF rates."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import ScenarioError
from .schema import Node
from .spec import BODY_VELOCITIES, DOF_NAMES, InitialSpec

#: the dimension of each DOF's value, by scenario name
DOF_DIMENSION = {"x": "length", "y": "length", "z": "length", "phi": "angle", "theta": "angle", "psi": "angle"}
_VELOCITY_DIMENSION = ("speed",) * 3 + ("angular_speed",) * 3


def read_initial(node: Node, forced: tuple[int, ...]) -> InitialSpec:
    """The `initial:` section: DOF values, body velocities or DOF rates (not both); none of a forced DOF."""
    dofs = {}
    for i, k in enumerate(DOF_NAMES):
        if node.has(k):
            if i in forced:
                raise ScenarioError(node.sub(k), f"{k} is forced: its initial value comes from the prescribed motion")
            dofs[k] = node.quantity(k, DOF_DIMENSION[k])
    velocity = rates = None
    if any(node.has(k) for k in BODY_VELOCITIES):
        velocity = {k: node.quantity(k, d, 0.0) for k, d in zip(BODY_VELOCITIES, _VELOCITY_DIMENSION)}
    rate_keys = [f"{k}_dot" for k in DOF_NAMES]
    if any(node.has(k) for k in rate_keys):
        if velocity is not None:
            raise ScenarioError(node.path, "give body velocities (u … r) or DOF rates (x_dot … psi_dot), not both")
        rates = {}
        for i, k in enumerate(rate_keys):
            if node.has(k):
                if i in forced:
                    raise ScenarioError(
                        node.sub(k), f"{DOF_NAMES[i]} is forced: its initial rate comes from the prescribed motion"
                    )
                rates[k] = node.quantity(k, "speed" if i < 3 else "angular_speed")
    node.finish()
    return InitialSpec(dofs, velocity, rates)


def parse_initial(data: Mapping[str, Any], forced: tuple[int, ...] = (), path: str = "initial") -> InitialSpec:
    """An initial state from a mapping like the YAML `initial:` section (values with units)."""
    return read_initial(Node(dict(data), path, Path(".")), forced)
