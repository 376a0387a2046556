"""A constant force (body or NED axes) at a body point, plus a constant moment (body axes)."""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..scenario.keys import Key, point, table


@dataclass(frozen=True)
class ConstantForceInputs:
    force: tuple[float, float, float]  #: N, in `frame`
    moment: tuple[float, float, float]  #: N m, body axes
    point: tuple[float, float, float]  #: m, body axes from the body origin
    frame: str  #: body or ned


class ConstantForce(ForceModel):
    kind = "constant_force"
    Inputs = ConstantForceInputs
    inputs: ConstantForceInputs  #: the model's inputs, typed
    KEYS = table(
        "constant_force", "A constant force and moment applied at a point, in body or NED axes.",
        force=Key("force {X, Y, Z}", "mapping", required=False, keys=table("force", **{
            c: Key(f"{c} component", "force", required=False, default=0.0, why_default="none in that axis")
            for c in ("X", "Y", "Z")})),
        moment=Key("free moment {K, M, N}", "mapping", required=False, keys=table("moment", **{
            c: Key(f"{c} component", "moment", required=False, default=0.0, why_default="none about that axis")
            for c in ("K", "M", "N")})),
        point=point("point", "where the force acts (body axes from O_b)"),
        frame=Key("axes of force and moment", "string", required=False, default="body", choices=("body", "ned"),
                  why_default="turns with the ship, as a towline or thruster"),
    )

    @classmethod
    def parse(cls, node, vessel) -> ConstantForceInputs:
        def triple(key: str, dimension: str, names: tuple[str, str, str]) -> tuple[float, float, float]:
            sub = node.node(key, {})
            out = tuple(sub.quantity(k, dimension, 0.0) for k in names)
            sub.finish()
            return out

        inputs = ConstantForceInputs(
            triple("force", "force", ("X", "Y", "Z")),
            triple("moment", "moment", ("K", "M", "N")),
            triple("point", "length", ("x", "y", "z")),
            node.read("frame"),
        )
        node.finish()
        return inputs

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        F = scope.vector("force", self.inputs.force, "N")
        M = scope.vector("moment", self.inputs.moment, "N*m")
        P = scope.vector("point", self.inputs.point, "m")
        F_body = ca.mtimes(ctx.R.T, F) if self.inputs.frame == "ned" else F
        return ForceResult(ctx.at_G(F_body, P, M))
