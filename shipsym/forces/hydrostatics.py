"""Linear hydrostatics about a stated equilibrium.

The static buoyancy rho g V acts upwards through G, so that it cancels the weight (gravity model) at
equilibrium and every restoring effect comes from the 6x6 stiffness matrix K about the reference point
P (default: the body origin O_b):

    [F; M] = -K [dz_P, dphi, dtheta] (columns 3–5 of K),  dz_P = z_P - z_eq, dphi = phi - phi_eq, …

The force is along the NED axes and the moments about the horizontal axes of the heading frame
(rotated by psi), which coincide with body axes at small heel and trim. K comes either from a full
matrix or from the waterplane:

    K33 = rho g A_wp,  K35 = K53 = -rho g A_wp x_F,  K44 = rho g V GM_T,
    K55 = rho g V GM_L + rho g A_wp x_F**2   (GM_L about the centre of flotation, moved to P)

with x_F the longitudinal position of the centre of flotation from P (positive forward; pitch
positive bow up). With `mesh:` the waterplane, volume, KB and BM come from a hull mesh (GM = KB + BM - KG).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope, rigid_body_unit
from ..scenario.keys import Key, point, table
from .froude_krylov import MESH_KEYS



def _yaw_rotation(c: ca.SX, s: ca.SX) -> ca.SX:
    """Heading frame to NED: rotation by psi about z, from cos(psi) and sin(psi)."""
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def waterplane_stiffness(K, rho, g, volume, awp, gmt, gml, xf):
    """The module docstring's K33, K35 = K53, K44, K55 written into K (numpy or CasADi), returned."""
    K[2, 2] = rho * g * awp
    K[2, 4] = K[4, 2] = -rho * g * awp * xf
    K[3, 3] = rho * g * volume * gmt
    K[4, 4] = rho * g * volume * gml + rho * g * awp * xf**2
    return K


@dataclass(frozen=True)
class LinearHydrostaticsInputs:
    volume: float | None  #: displaced volume, m^3 (None: mass / rho)
    reference: tuple[float, float, float]  #: reference point P, m, body axes
    z_eq: float  #: equilibrium z of P, m
    phi_eq: float  #: rad
    theta_eq: float  #: rad
    K: np.ndarray | None  #: a full 6x6 stiffness matrix (SI), or None: from `waterplane`
    waterplane: tuple[float, float, float, float] | None  #: (A_wp m^2, GM_T m, GM_L m, x_F m)


class LinearHydrostatics(ForceModel):
    kind = "linear_hydrostatics"
    Inputs = LinearHydrostaticsInputs
    inputs: LinearHydrostaticsInputs  #: the model's inputs, typed
    KEYS = table(
        "linear_hydrostatics", "Linear restoring forces K (x - x_eq) about the equilibrium, from the waterplane "
        "data (or a mesh, or a 6x6 matrix), and the buoyancy that balances the weight.",
        displacement_volume=Key("displaced volume at equilibrium (buoyancy rho g V)", "volume", required=False,
                                default_varies=True, why_default="the mass over the water density"),
        reference_point=point("reference_point", "the point the stiffness is given about (body axes from O_b)"),
        equilibrium=Key("the equilibrium position {z, phi, theta}", "mapping", required=False, keys=table(
            "equilibrium",
            z=Key("heave of the body origin", "length", required=False, default=0.0,
                  why_default="the origin on the calm waterline"),
            phi=Key("heel", "angle", required=False, default=0.0, why_default="upright"),
            theta=Key("trim", "angle", required=False, default=0.0, why_default="even keel"))),
        mesh=Key("a hull mesh giving volume, waterplane and GM (KG from the vessel's G)", "mapping", required=False,
                 keys=MESH_KEYS),
        stiffness_matrix_si=Key("a 6x6 stiffness matrix, SI (N/m, N/rad, N m/m, N m/rad)", "list", required=False,
                                condition="instead of the waterplane data"),
        waterplane_area=Key("waterplane area A_wp", "area", positive=True,
                            condition="required without mesh or stiffness_matrix_si"),
        gm_transverse=Key("transverse metacentric height GM_T", "length",
                          condition="required without mesh or stiffness_matrix_si"),
        gm_longitudinal=Key("longitudinal metacentric height GM_L", "length",
                            condition="required without mesh or stiffness_matrix_si"),
        centre_of_flotation_x=Key("x of the centre of flotation (LCF) from O_b", "length", required=False,
                                  default=0.0, why_default="at midship"),
    )
    exclusive_keys = (frozenset({"stiffness_matrix_si", "waterplane_area", "gm_transverse", "gm_longitudinal",
                                 "centre_of_flotation_x", "mesh"}),)

    @classmethod
    def parse(cls, node, vessel) -> "LinearHydrostaticsInputs":
        volume = node.quantity("displacement_volume", "volume", None)
        if volume is not None and volume <= 0:
            raise ScenarioError(node.sub("displacement_volume"), "expected a positive volume")
        ref = node.node("reference_point", {})
        reference = tuple(ref.read(k) for k in ("x", "y", "z"))
        ref.finish()
        eq = node.node("equilibrium", {})
        z_eq, phi_eq, theta_eq = (
            eq.quantity("z", "length", 0.0),
            eq.read("phi"),
            eq.read("theta"),
        )
        eq.finish()
        K = waterplane = None
        if node.has("mesh"):
            # the waterplane and volume of a mesh: GM from KB + BM - KG, KG from the vessel's G
            from ..hydro.hull import mesh_hydrostatics
            from .froude_krylov import mesh_from_node

            mesh = mesh_from_node(node.node("mesh"), vessel)
            depth = float(np.max(mesh.vertices[:, 2]))
            h = mesh_hydrostatics(mesh, depth)
            kg = depth - float(vessel.cog[2])
            volume = h.volume
            waterplane = (h.waterplane_area, h.kb + h.bm_t - kg, h.kb + h.bm_l - kg, h.lcf)
        elif node.has("stiffness_matrix_si"):
            K = np.asarray(node.raw("stiffness_matrix_si"), dtype=float)
            if K.shape != (6, 6):
                raise ScenarioError(node.sub("stiffness_matrix_si"), f"expected a 6x6 matrix; got shape {K.shape}")
        else:
            waterplane = (
                node.quantity("waterplane_area", "area", positive=True),
                node.quantity("gm_transverse", "length"),
                node.quantity("gm_longitudinal", "length"),
                node.read("centre_of_flotation_x"),
            )
        node.finish()
        return LinearHydrostaticsInputs(volume, reference, z_eq, phi_eq, theta_eq, K, waterplane)

    def stiffness_numeric(self, rho: float, g: float, mass: float) -> np.ndarray:
        """K as numbers (for derived inputs such as a fraction of critical damping)."""
        if self.inputs.K is not None:
            return self.inputs.K
        vol = mass / rho if self.inputs.volume is None else self.inputs.volume
        return waterplane_stiffness(np.zeros((6, 6)), rho, g, vol, *self.inputs.waterplane)

    def stiffness(self, scope: Scope, rho: ca.SX, g: ca.SX, volume: ca.SX) -> ca.SX:
        """The 6x6 stiffness matrix K about the reference point."""
        if self.inputs.K is not None:
            return scope.matrix("K", self.inputs.K, rigid_body_unit("N/m"))
        awp_v, gmt_v, gml_v, xf_v = self.inputs.waterplane
        awp = scope.scalar("waterplane_area", awp_v)
        gmt = scope.scalar("gm_transverse", gmt_v)
        gml = scope.scalar("gm_longitudinal", gml_v)
        xf = scope.scalar("centre_of_flotation_x", xf_v)
        return waterplane_stiffness(ca.SX.zeros(6, 6), rho, g, volume, awp, gmt, gml, xf)

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        volume = (
            ctx.mass / ctx.rho
            if self.inputs.volume is None
            else scope.scalar("displacement_volume", self.inputs.volume)
        )
        P = scope.vector("reference_point", self.inputs.reference, "m")
        z_eq = scope.scalar("equilibrium_z", self.inputs.z_eq, "m")
        phi_eq = scope.scalar("equilibrium_phi", self.inputs.phi_eq, "rad")
        theta_eq = scope.scalar("equilibrium_theta", self.inputs.theta_eq, "rad")
        K = self.stiffness(scope, ctx.rho, ctx.g, volume)
        delta = ca.vertcat(ctx.position_of(P)[2] - z_eq, ctx.euler[0] - phi_eq, ctx.euler[1] - theta_eq)
        restoring = -ca.mtimes(K[:, 2:5], delta)
        buoyancy_ned = ca.vertcat(0, 0, -ctx.rho * ctx.g * volume)
        force_body = ca.mtimes(ctx.R.T, buoyancy_ned + restoring[0:3])
        moment_body = ca.mtimes(ctx.R.T, ca.mtimes(_yaw_rotation(ctx.trig.c_psi, ctx.trig.s_psi), restoring[3:6]))
        tau = ctx.at_G(force_body, P, moment_body)
        # the static buoyancy acts through G: remove the moment at_G gave it about G
        tau[3:6] -= ca.cross(P - ctx.r_G, ca.mtimes(ctx.R.T, buoyancy_ned))
        return ForceResult(tau, {"heave_offset": (delta[0], "m")})
