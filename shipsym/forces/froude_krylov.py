"""Nonlinear hydrostatics and Froude-Krylov forces: pressure integrated over the instantaneous wetted hull.

The hull is a triangle mesh fixed in the body frame. At each evaluation the depth of every vertex below
the incident-wave surface, d = z + eta(x, y, t) (z NED, positive down), and the pressure
p = rho g z + p_dyn (Wheeler stretching: the dynamic pressure's depth decay is evaluated at d, so p = 0
on the incident surface) are computed; each triangle is clipped at d = 0 (0, 1, 2 or 3 wet vertices:
nothing, a triangle, a quadrilateral or the whole triangle) and the pressure, linear between its vertex
values, is integrated exactly over the wet part:

    F = -sum p_bar A n,   M_O = -(integral of p r dA) x n,   integral of p r dA = A/12 (sum p_i r_i + sum p_i sum r_i)

in body axes (normals and positions are constant there), then moved to G. Without waves this is the
nonlinear hydrostatic force. Everything is symbolic (if_else on the wet pattern), so it compiles into the
right-hand side. Planar panels and linear hydrostatic pressure make the hydrostatics exact for a
polyhedral hull (a box, at any heel).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..hull import HullForm, Mesh, hull_mesh
from . import register
from .base import ForceContext, ForceModel, ForceResult, Scope


def _sub_triangle(a, b, c, pa, pb, pc, n):
    """Force and moment (about the body origin) of a planar triangle under a linear pressure."""
    area = 0.5 * ca.norm_2(ca.cross(b - a, c - a))
    F = -n * area * (pa + pb + pc) / 3
    R = area / 12 * (pa * a + pb * b + pc * c + (pa + pb + pc) * (a + b + c))
    return F, -ca.cross(R, n)


def clipped_triangle_function() -> ca.Function:
    """(v0, v1, v2, n, d, p) -> (F, M): one triangle clipped at d = 0 and integrated."""
    v = [ca.SX.sym(f"v{i}", 3) for i in range(3)]
    n = ca.SX.sym("n", 3)
    d = ca.SX.sym("d", 3)
    p = ca.SX.sym("p", 3)
    wet = [d[i] > 0 for i in range(3)]
    nw = wet[0] + wet[1] + wet[2]
    odd = [ca.if_else(nw == 1, wet[i], 1 - wet[i]) for i in range(3)]

    def pick(values):
        # the odd vertex first, the others in cyclic order (0, 1, 2), (1, 2, 0) or (2, 0, 1)
        perms = [(0, 1, 2), (1, 2, 0), (2, 0, 1)]
        out = []
        for slot in range(3):
            out.append(ca.if_else(odd[0], values[perms[0][slot]], ca.if_else(odd[1], values[perms[1][slot]], values[perms[2][slot]])))
        return out

    vo, va, vb = pick(v)
    do, da, db = pick([d[0], d[1], d[2]])
    po, pa, pb = pick([p[0], p[1], p[2]])

    def cut(d1, d2):
        den = d1 - d2
        return d1 / ca.if_else(ca.fabs(den) > 1e-300, den, 1.0)

    P_oa = vo + cut(do, da) * (va - vo)
    P_ob = vo + cut(do, db) * (vb - vo)
    F1, M1 = _sub_triangle(vo, P_oa, P_ob, po, 0, 0, n)  # odd vertex wet
    F2a, M2a = _sub_triangle(P_oa, va, vb, 0, pa, pb, n)  # odd vertex dry: quadrilateral in two triangles
    F2b, M2b = _sub_triangle(P_oa, vb, P_ob, 0, pb, 0, n)
    F3, M3 = _sub_triangle(v[0], v[1], v[2], p[0], p[1], p[2], n)
    F = ca.if_else(nw == 3, F3, ca.if_else(nw == 2, F2a + F2b, ca.if_else(nw == 1, F1, ca.SX.zeros(3))))
    M = ca.if_else(nw == 3, M3, ca.if_else(nw == 2, M2a + M2b, ca.if_else(nw == 1, M1, ca.SX.zeros(3))))
    # never inlined: the right-hand side calls it once per triangle, so generated code stays small
    return ca.Function("clipped_triangle", [*v, n, d, p], [F, M], {"never_inline": True, "cse": True})


def always_wet_weights(V: np.ndarray, tri: np.ndarray, nrm: np.ndarray) -> np.ndarray:
    """6 x n_vertices W with [F; M_O] = -W p for triangles wet everywhere (linear pressure, exact)."""
    W = np.zeros((6, len(V)))
    a = V[tri]  # k x 3 x 3
    area = 0.5 * np.linalg.norm(np.cross(a[:, 1] - a[:, 0], a[:, 2] - a[:, 0]), axis=1)
    rsum = a.sum(axis=1)
    for c in range(3):
        idx = tri[:, c]
        np.add.at(W[0:3].T, idx, (area / 3)[:, None] * nrm)
        R = (area / 12)[:, None] * (a[:, c] + rsum)  # d(integral p r dA)/dp_c
        np.add.at(W[3:6].T, idx, np.cross(R, nrm))
    return W


def triangles(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Triangles (k x 3 vertex indices) of a quad/triangle mesh, without degenerate ones, and unit normals."""
    f = mesh.faces
    tri = np.vstack([f[:, [0, 1, 2]], f[:, [0, 2, 3]]])
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
    V = mesh.vertices
    nrm = np.cross(V[tri[:, 1]] - V[tri[:, 0]], V[tri[:, 2]] - V[tri[:, 0]])
    norm = np.linalg.norm(nrm, axis=1)
    keep = norm > 1e-12 * np.max(norm)
    return tri[keep], nrm[keep] / norm[keep, None]


def mesh_from_node(mesh_node, vessel) -> Mesh:
    """`mesh: {file: hull.stl}` (body axes, m) or `mesh: {parametric: kvlcc2, stations, levels, freeboard}`
    (the parametric hull sized by the vessel's particulars)."""
    if mesh_node.has("file"):
        path = mesh_node.path_to("file")
        if not path.is_file():
            raise ScenarioError(mesh_node.sub("file"), f"no such mesh file: {path}")
        mesh = Mesh.read(path)
    else:
        mesh_node.string("parametric", choices=("kvlcc2",))
        vp = vessel.particulars
        form = HullForm(lpp=vp.get("lpp", 320.0), beam=vp.get("beam", 58.0), draught=vp.get("draught", 20.8),
                        block_coefficient=vp.get("block_coefficient", 0.81)).solved()
        mesh = hull_mesh(form, int(mesh_node.number("stations", 40, positive=True, integer=True)),
                         int(mesh_node.number("levels", 10, positive=True, integer=True)),
                         mesh_node.quantity("freeboard", "length", 0.0))
    mesh_node.finish()
    return mesh


@register
class NonlinearHydrostatics(ForceModel):
    """Pressure integration over the instantaneous wetted surface; with the scenario's waves: Froude-Krylov."""

    kind = "nonlinear_hydrostatics"

    def __init__(self, name, node, vessel):
        super().__init__(name, node, vessel)
        self.mesh = mesh_from_node(node.node("mesh"), vessel)
        #: triangles whose vertices all lie deeper than this (body z) are always wet: integrated without clipping
        self.always_wet_below = node.quantity("always_wet_below", "length", None)
        self.use_waves = node.raw("waves", True) and vessel.waves is not None
        self.waves = vessel.waves if self.use_waves else None
        node.finish()

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        tri, nrm = triangles(self.mesh)
        V = self.mesh.vertices
        P = ca.repmat(ctx.X[0:3], 1, V.shape[0]) + ca.mtimes(ctx.R, ca.DM(V.T))  # NED positions of the vertices
        z = P[2, :]
        if self.waves is not None:
            eta = self.waves.elevation(P[0, :], P[1, :], ctx.t)
            depth = z + eta
            # Wheeler stretching: the decay is evaluated at the depth below the incident surface
            p = ctx.rho * ctx.g * z + self.waves.dynamic_pressure(P[0, :], P[1, :], ca.fmax(depth, 0), ctx.t, 1.0) * ctx.rho
        else:
            depth = z
            p = ctx.rho * ctx.g * z
        deep = np.zeros(len(tri), dtype=bool)
        if self.always_wet_below is not None:
            deep = np.all(V[tri, 2] > self.always_wet_below, axis=1)
        F_b, M_b = ca.SX.zeros(3), ca.SX.zeros(3)
        if np.any(~deep):
            t = tri[~deep]
            fn = clipped_triangle_function().map(len(t))
            args = [ca.DM(V[t[:, k]].T) for k in range(3)] + [ca.DM(nrm[~deep].T)]
            dmat = ca.vertcat(*[depth[0, t[:, k].tolist()] for k in range(3)])
            pmat = ca.vertcat(*[p[0, t[:, k].tolist()] for k in range(3)])
            F, M = fn(*args, dmat, pmat)
            F_b, M_b = ca.sum2(F), ca.sum2(M)
        if np.any(deep):
            # always-wet triangles: force and moment are linear in the vertex pressures, one constant matrix
            W = always_wet_weights(V, tri[deep], nrm[deep])
            used = np.unique(tri[deep])
            # a deep vertex above the surface in an extreme motion gets no suction
            FM = -ca.mtimes(ca.DM(W[:, used]), ca.fmax(p[0, used.tolist()], 0).T)
            F_b, M_b = F_b + FM[0:3], M_b + FM[3:6]
        tau = ctx.at_G(F_b, ca.DM.zeros(3), M_b)
        return ForceResult(tau, {"panels": (ca.DM(len(tri)), "1"), "clipped_panels": (ca.DM(int(np.sum(~deep))), "1")})
