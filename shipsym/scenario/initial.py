"""The `initial:` section of a scenario (or a mapping like it): DOF values, body velocities or DOF rates."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import ScenarioError
from .keys import Key, table
from .schema import Node
from .spec import InitialSpec
from ..names import BODY_VELOCITIES, DOF_NAMES

#: the dimension of each DOF's value, by scenario name
DOF_DIMENSION = {"x": "length", "y": "length", "z": "length", "phi": "angle", "theta": "angle", "psi": "angle"}
_VELOCITY_DIMENSION = ("speed",) * 3 + ("angular_speed",) * 3


_DOF_MEANINGS = {"x": "north position of O_b", "y": "east position of O_b", "z": "depth of O_b",
                 "phi": "heel (roll)", "theta": "trim (pitch)", "psi": "heading"}
#: the keys of `initial:`: DOF values, body velocities of G, or DOF rates (not both)
INITIAL_KEYS = table(
    "initial",
    "The state at t_start. A forced DOF takes its value and rate from its prescribed motion.",
    **{k: Key(f"{_DOF_MEANINGS[k]} at t_start", dim, condition="optional (absent: 0 m or 0 rad)")
       for k, dim in DOF_DIMENSION.items()},
    **{k: Key(f"{k} (body axes, of G) at t_start", dim, required=False, default=0.0, why_default="at rest")
       for k, dim in zip(BODY_VELOCITIES, _VELOCITY_DIMENSION)},
    **{f"{k}_dot": Key(f"rate of {k} at t_start, instead of the body velocities",
                       "speed" if i < 3 else "angular_speed", condition="optional, instead of u … r")
       for i, k in enumerate(DOF_NAMES)},
)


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
