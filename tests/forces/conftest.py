"""A small context to build and evaluate one force model alone, outside a whole ship."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from shipsym.core.kinematics import euler_angles, euler_trig, normalised, quaternion_from_euler, rotation_body_to_ned
from shipsym.core.parameters import Parameters
from shipsym.core.force_model import ForceContext, ForceModel, Scope
from shipsym.forces.registry import REGISTRY
from shipsym.scenario.schema import Node
from shipsym.scenario.spec import VesselSpec


def small_vessel(**particulars: float) -> VesselSpec:
    """A 1000 t box-like vessel (G at the origin) with the given particulars."""
    return VesselSpec(1.0e6, np.zeros(3), np.diag([1e8, 5e8, 5e8]), np.zeros((6, 6)), particulars=particulars)


def make_force(kind: str, data: dict, vessel: VesselSpec | None = None, name: str | None = None) -> ForceModel:
    """A force model from its YAML mapping (values with units), as the scenario loader makes it."""
    return REGISTRY[kind].from_node(
        name or kind, Node(dict(data), f"forces.{kind}", Path(".")), vessel or small_vessel()
    )


def evaluate_force(model: ForceModel, *, position=(0.0, 0.0, 0.0), euler=(0.0, 0.0, 0.0), velocity=(0.0,) * 6,
                   t: float = 0.0, vessel: VesselSpec | None = None, before: tuple[ForceModel, ...] = (),
                   states=()) -> tuple[np.ndarray, dict[str, float]]:
    """(tau at G, outputs) of one model at a state, its parameters at their values; `before`: models it reads."""
    vessel = vessel or small_vessel()
    p = Parameters()
    q_num = ca.DM(quaternion_from_euler(*euler)).full().ravel()
    X = ca.DM(np.concatenate([position, q_num]))
    V = ca.DM(velocity)
    q = normalised(X[3:7])
    ctx = ForceContext(t=ca.DM(t), X=X, V=V, q=q, R=rotation_body_to_ned(q), euler=euler_angles(q), trig=euler_trig(q),
                       r_G=ca.DM(vessel.cog), mass=ca.DM(vessel.mass), rho=ca.DM(vessel.rho), g=ca.DM(vessel.g))
    for other in before:
        ctx.results[other.name] = other.build(ctx, Scope(p, other.name), ca.DM(other.initial_states()))
    res = model.build(ctx, Scope(p, model.name), ca.DM(list(states) or model.initial_states()))
    fn = ca.Function("f", [p.vector], [res.tau, *[e for e, _ in res.outputs.values()]])
    out = fn(np.array(p.values, dtype=float))
    out = out if isinstance(out, (list, tuple)) else [out]
    tau = np.array(out[0]).ravel()
    return tau, {k: float(np.array(v).ravel()[0]) for k, v in zip(res.outputs, out[1:])}
