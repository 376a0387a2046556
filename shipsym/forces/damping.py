"""Linear and quadratic damping at G, body axes: tau = -B_l V_u and tau_i = -sum_j B_q,ij |V_j| V_j."""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..schema import Node
from . import register
from .base import ForceContext, ForceModel, ForceResult, Scope

_DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def read_matrix_6x6(node: Node, translational: str, rotational: str) -> np.ndarray:
    """A 6x6 matrix from `diagonal: {surge: …, …, yaw: …}` (with units) or `matrix_si: [[…]]` (SI numbers).

    Off-diagonal SI entries mix units, so only the diagonal form takes units.
    """
    if node.has("matrix_si") == node.has("diagonal"):
        raise ScenarioError(node.path, "give exactly one of 'diagonal' (values with units) or 'matrix_si'")
    if node.has("matrix_si"):
        raw = node.raw("matrix_si")
        try:
            M = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise ScenarioError(node.sub("matrix_si"), "expected a 6x6 matrix of numbers (SI)") from None
        if M.shape != (6, 6):
            raise ScenarioError(node.sub("matrix_si"), f"expected a 6x6 matrix; got shape {M.shape}")
    else:
        diag = node.node("diagonal")
        M = np.diag([diag.quantity(k, translational if i < 3 else rotational, 0.0) for i, k in enumerate(_DOFS)])
        diag.finish()
    node.finish()
    return M


@register
class LinearDamping(ForceModel):
    kind = "linear_damping"

    def __init__(self, name, node, vessel):
        super().__init__(name, node, vessel)
        self.B = read_matrix_6x6(node, "linear_damping_force", "linear_damping_moment")

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        return ForceResult(-ca.mtimes(scope.matrix("B", self.B), ctx.V))


@register
class QuadraticDamping(ForceModel):
    kind = "quadratic_damping"

    def __init__(self, name, node, vessel):
        super().__init__(name, node, vessel)
        self.B = read_matrix_6x6(node, "quadratic_damping_force", "quadratic_damping_moment")

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        return ForceResult(-ca.mtimes(scope.matrix("B", self.B), ca.fabs(ctx.V) * ctx.V))
