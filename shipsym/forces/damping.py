"""Linear and quadratic damping at G, body axes: tau = -B_l V_u and tau_i = -sum_j B_q,ij |V_j| V_j."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca

import numpy as np

from ..errors import ScenarioError
from ..scenario.schema import Node
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope, rigid_body_unit
from ..scenario.keys import Key, table

_DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def matrix_6x6_keys(title: str, translational: str, rotational: str, what: str,
                    condition: str = "one of diagonal or matrix_si", nonnegative: bool = True) -> dict[str, Key]:
    """The keys `diagonal` and `matrix_si` of a 6x6 matrix read by `read_matrix_6x6`."""
    return {
        "diagonal": Key(f"diagonal {what} with units {{surge, sway, heave, roll, pitch, yaw}}", "mapping",
                        required=False, condition=condition, keys=table(f"{title}.diagonal", **{
                            d: Key(f"{what} in {d}", translational if i < 3 else rotational, required=False,
                                   default=0.0, nonnegative=nonnegative, why_default=f"no {what} in that DOF")
                            for i, d in enumerate(_DOFS)})),
        "matrix_si": Key(f"6x6 {what} matrix at G in SI units (off-diagonal terms mix units)", "list",
                         required=False, condition=condition),
    }


def read_matrix_6x6(node: Node, translational: str, rotational: str, nonnegative: bool = False) -> np.ndarray:
    """A 6x6 matrix from `diagonal: {surge: …, …, yaw: …}` (with units) or `matrix_si: [[…]]` (SI numbers).

    Off-diagonal SI entries mix units, so only the diagonal form takes units.
    """
    if node.one_of("diagonal", "matrix_si", hint=" ('diagonal' takes values with units)") == "matrix_si":
        raw = node.raw("matrix_si")
        try:
            M = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise ScenarioError(node.sub("matrix_si"), "expected a 6x6 matrix of numbers (SI)") from None
        if M.shape != (6, 6):
            raise ScenarioError(node.sub("matrix_si"), f"expected a 6x6 matrix; got shape {M.shape}")
    else:
        diag = node.node("diagonal")
        # a negative diagonal would feed energy in: refused (an off-diagonal SI matrix is checked as a whole)
        M = np.diag([diag.quantity(k, translational if i < 3 else rotational, 0.0, nonnegative=nonnegative)
                     for i, k in enumerate(_DOFS)])
        diag.finish()
    node.finish()
    return M


def critical_damping(node: Node, vessel) -> np.ndarray:
    """Diagonal heave/roll/pitch damping as fractions zeta of critical: B_ii = 2 zeta sqrt(K_ii (M_ii + A_ii)).

    K comes from the vessel file's linear hydrostatics, M + A from the vessel's mass, inertia and added mass.
    """
    from .hydrostatics import LinearHydrostatics

    frac = node.node("critical_fraction")
    zeta = {k: frac.read(k) for k in ("heave", "roll", "pitch")}
    frac.finish()
    if "linear_hydrostatics" not in vessel.model_data:
        raise ScenarioError(frac.path, "needs the vessel file's linear_hydrostatics data for the stiffness")
    data, scaling, origins = vessel.model_data["linear_hydrostatics"]
    hydro = LinearHydrostatics.from_node("hydrostatics", Node(dict(data), frac.path, Path("."), scaling,
                                                              origins=origins), vessel)
    K = hydro.stiffness_numeric(vessel.rho, vessel.g, vessel.mass)
    M = np.diag([vessel.mass] * 3 + list(np.diag(vessel.inertia))) + vessel.added_mass
    B = np.zeros((6, 6))
    for i, key in ((2, "heave"), (3, "roll"), (4, "pitch")):
        if zeta[key] > 0 and not K[i, i] > 0:
            raise ScenarioError(frac.sub(key), f"a fraction of critical damping needs a positive restoring stiffness; "
                                f"the {key} stiffness is {K[i, i]:.4g} (a negative GM?)")
        B[i, i] = 2 * zeta[key] * np.sqrt(K[i, i] * M[i, i])
    return B


@dataclass(frozen=True)
class DampingInputs:
    B: np.ndarray  #: 6x6 at G, body axes, SI (N s/m … for linear, N s^2/m^2 … for quadratic damping)


class LinearDamping(ForceModel):
    kind = "linear_damping"
    Inputs = DampingInputs
    inputs: DampingInputs  #: the model's inputs, typed
    KEYS = table(
        "linear_damping", "Linear damping -B V at G (body axes), given as fractions of critical damping, a "
        "diagonal with units or a 6x6 SI matrix.",
        critical_fraction=Key("heave, roll, pitch damping as fractions zeta of critical, B_ii = 2 zeta "
                              "sqrt(K_ii (M_ii + A_ii)) with K from the vessel file's linear_hydrostatics",
                              "mapping", required=False, condition="one of critical_fraction, diagonal or matrix_si",
                              keys=table("critical_fraction", **{
                                  d: Key(f"fraction of critical damping in {d}", required=False, default=0.0,
                                         nonnegative=True, why_default="undamped DOF")
                                  for d in ("heave", "roll", "pitch")})),
        **matrix_6x6_keys("linear_damping", "linear_damping_force", "linear_damping_moment", "damping",
                          condition="one of critical_fraction, diagonal or matrix_si"),
    )
    exclusive_keys = (frozenset({"critical_fraction", "diagonal", "matrix_si"}),)

    @classmethod
    def parse(cls, node, vessel) -> DampingInputs:
        if node.has("critical_fraction"):
            B = critical_damping(node, vessel)
            node.finish()
            return DampingInputs(B)
        return DampingInputs(read_matrix_6x6(node, "linear_damping_force", "linear_damping_moment", nonnegative=True))

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        return ForceResult(-ca.mtimes(scope.matrix("B", self.inputs.B, rigid_body_unit("kg/s")), ctx.V))


class QuadraticDamping(ForceModel):
    kind = "quadratic_damping"
    Inputs = DampingInputs
    inputs: DampingInputs  #: the model's inputs, typed
    KEYS = table(
        "quadratic_damping", "Quadratic damping -B |V| V at G (body axes), a diagonal with units or a 6x6 SI matrix.",
        **matrix_6x6_keys("quadratic_damping", "quadratic_damping_force", "quadratic_damping_moment",
                          "quadratic damping"),
    )

    @classmethod
    def parse(cls, node, vessel) -> DampingInputs:
        return DampingInputs(
            read_matrix_6x6(node, "quadratic_damping_force", "quadratic_damping_moment", nonnegative=True)
        )

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        B = scope.matrix("B", self.inputs.B, rigid_body_unit("kg/m", column_power=2))
        return ForceResult(-ca.mtimes(B, ca.fabs(ctx.V) * ctx.V))
