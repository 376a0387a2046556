"""Nonlinear hydrostatics and Froude-Krylov forces: pressure integrated over the instantaneous wetted hull.

The hull is a triangle mesh fixed in the body frame. At each evaluation the depth of every vertex below
the incident-wave surface, d = z + eta(x, y, t) (z NED, positive down), and the pressure
p = rho g z + p_dyn (Wheeler stretching: the dynamic pressure's depth decay is evaluated at d, so p = 0
on the incident surface) are computed; each triangle is clipped at d = 0 (0, 1, 2 or 3 wet vertices:
nothing, a triangle, a quadrilateral or the whole triangle) and the pressure, linear between its vertex
values, is integrated exactly over the wet part:

    F = -sum p_bar A n,   M_O = -(integral of p r dA) x n,   integral of p r dA = A/12 (sum p_i r_i + sum p_i sum r_i)

in body axes (normals and positions are constant there), then moved to G. Without waves this is the
nonlinear hydrostatic force. Everything is symbolic (a branch on the wet pattern) and one function the
right-hand side calls (`pressure_loads_function`): it compiles with the right-hand side, its C one vertex's and
one triangle's formula in loops. Planar panels and linear hydrostatic pressure make the hydrostatics exact for a
polyhedral hull (a box, at any heel).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..hydro.hull import HullForm, Mesh, hull_mesh
from ..hydro.waves import Waves
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..scenario.keys import Key, table


def _sub_triangle(a, b, c, pa, pb, pc, n):
    """Force and moment (about the body origin) of a planar triangle under a linear pressure."""
    area = 0.5 * ca.norm_2(ca.cross(b - a, c - a))
    F = -n * area * (pa + pb + pc) / 3
    R = area / 12 * (pa * a + pb * b + pc * c + (pa + pb + pc) * (a + b + c))
    return F, -ca.cross(R, n)


def _triangle_case(n_wet: int) -> ca.Function:
    """(v0, v1, v2, n, d, p, w) -> [F; M] of one triangle with n_wet vertices below the surface (d > 0).

    w: the triangle's 6 x 3 weights of the vertex pressures when it is wet everywhere (`always_wet_weights`),
    column-major; the partly wet cases clip it at d = 0.
    """
    v = [ca.SX.sym(f"v{i}", 3) for i in range(3)]
    n, d, p, w = ca.SX.sym("n", 3), ca.SX.sym("d", 3), ca.SX.sym("p", 3), ca.SX.sym("w", 18)
    if n_wet == 0:
        out = ca.SX.zeros(6)
    elif n_wet == 3:
        out = -ca.mtimes(ca.reshape(w, 6, 3), p)
    else:
        # the odd vertex (the wet one of one, the dry one of two) first, the others in cyclic order
        wet = [d[i] > 0 for i in range(3)]
        odd = [wet[i] if n_wet == 1 else 1 - wet[i] for i in range(3)]
        perms = [(0, 1, 2), (1, 2, 0), (2, 0, 1)]

        def pick(values):
            return [
                ca.if_else(odd[0], values[perms[0][k]], ca.if_else(odd[1], values[perms[1][k]], values[perms[2][k]]))
                for k in range(3)
            ]

        vo, va, vb = pick(v)
        do, da, db = pick([d[0], d[1], d[2]])
        po, pa, pb = pick([p[0], p[1], p[2]])
        # do and da, db have opposite signs here: the denominators cannot vanish
        P_oa = vo + do / (do - da) * (va - vo)
        P_ob = vo + do / (do - db) * (vb - vo)
        if n_wet == 1:
            F, M = _sub_triangle(vo, P_oa, P_ob, po, 0, 0, n)
        else:  # the wet part is a quadrilateral: two triangles
            Fa, Ma = _sub_triangle(P_oa, va, vb, 0, pa, pb, n)
            Fb, Mb = _sub_triangle(P_oa, vb, P_ob, 0, pb, 0, n)
            F, M = Fa + Fb, Ma + Mb
        out = ca.vertcat(F, M)
    return ca.Function(f"triangle_{n_wet}_wet", [*v, n, d, p, w], [out], {"cse": True})


def clipped_triangle_function() -> ca.Function:
    """(v0, v1, v2, n, d, p, w) -> (F, M): one triangle clipped at d = 0 and integrated.

    Only the case at hand is evaluated (CasADi `conditional` on the number of wet vertices): at any
    instant most splash-zone triangles are all dry (nothing to do) or all wet (18 multiplications), and
    only the waterline ring is clipped.
    """
    cases = [_triangle_case(k) for k in range(4)]
    switch = ca.Function.conditional("triangle_by_wet_count", cases[:3], cases[3])
    args = [ca.MX.sym(f"v{i}", 3) for i in range(3)] + [ca.MX.sym("n", 3), ca.MX.sym("d", 3), ca.MX.sym("p", 3),
                                                       ca.MX.sym("w", 18)]
    d = args[4]
    n_wet = (d[0] > 0) + (d[1] > 0) + (d[2] > 0)
    out = switch(n_wet, *args)
    # never inlined: the right-hand side calls it once per triangle, and the switch stays a branch
    return ca.Function("clipped_triangle", args, [out[0:3], out[3:6]], {"never_inline": True})


def vertex_pressure_function(waves: Waves | None) -> ca.Function:
    """(v, x0, R, t, rho, g) -> (depth, p): a body-frame vertex's depth below the incident surface and its
    pressure (hydrostatic, plus the waves' dynamic pressure with Wheeler stretching), for the body at x0 (NED)
    with rotation R (body to NED); `pressure_loads_function` maps it over the mesh's vertices."""
    v, x0, R = ca.SX.sym("v", 3), ca.SX.sym("x0", 3), ca.SX.sym("R", 3, 3)
    t, rho, g = ca.SX.sym("t"), ca.SX.sym("rho"), ca.SX.sym("g")
    P = x0 + ca.mtimes(R, v)  # NED position of the vertex
    z = P[2]
    if waves is not None:
        depth = z + waves.elevation(P[0], P[1], t)
        # Wheeler stretching: the decay is evaluated at the depth below the incident surface
        p = rho * g * z + waves.dynamic_pressure(P[0], P[1], ca.fmax(depth, 0), t, 1.0) * rho
    else:
        depth, p = z, rho * g * z
    return ca.Function("vertex_pressure", [v, x0, R, t, rho, g], [depth, p], {"cse": True})


def pressure_loads_function(mesh: Mesh, waves: Waves | None, always_wet_below: float | None,
                            always_dry_above: float | None) -> tuple[ca.Function, int, int]:
    """(x0, R, t, rho, g) -> (F, M_O[, margin]): the pressure's force and moment on the hull in body axes for
    the body at x0 (NED) with rotation R, and the envelope margin when always-wet or always-dry panels are
    declared; with the mesh's panel count and the clipped (splash-zone) panels' count.

    One never-inlined MX function: the right-hand side calls it once, and its C holds one vertex's and one
    triangle's formula in loops (maps) and gathers the triangles' vertex values by index arrays, where the
    right-hand side's own expressions wrote every vertex, and every copy, out (the wave cases' model was 1.1 MB
    of C, now 0.6 MB, mostly the mesh's constants).
    """
    tri, nrm = triangles(mesh)
    V = mesh.vertices
    deep = np.zeros(len(tri), dtype=bool)
    if always_wet_below is not None:
        deep = np.all(V[tri, 2] > always_wet_below, axis=1)
    dry = np.zeros(len(tri), dtype=bool)
    if always_dry_above is not None:
        dry = np.all(V[tri, 2] < always_dry_above, axis=1)
    x0, R, t, rho, g = ca.MX.sym("x0", 3), ca.MX.sym("R", 3, 3), ca.MX.sym("t"), ca.MX.sym("rho"), ca.MX.sym("g")
    depth, p = vertex_pressure_function(waves).map(V.shape[0])(ca.DM(V.T), x0, R, t, rho, g)
    F_b, M_b = ca.MX.zeros(3), ca.MX.zeros(3)
    splash = ~deep & ~dry
    if np.any(splash):
        ts = tri[splash]
        args = [ca.DM(V[ts[:, k]].T) for k in range(3)] + [ca.DM(nrm[splash].T)]
        dmat = ca.vertcat(*[depth[0, ts[:, k].tolist()] for k in range(3)])
        pmat = ca.vertcat(*[p[0, ts[:, k].tolist()] for k in range(3)])
        F, M = clipped_triangle_function().map(len(ts))(*args, dmat, pmat,
                                                        ca.DM(triangle_weights(V, ts, nrm[splash]).T))
        F_b, M_b = ca.sum2(F), ca.sum2(M)
    margins = []  # depth of always-dry vertices, height of always-wet ones above the surface (<= 0 while valid)
    if np.any(deep):
        # always-wet triangles: force and moment are linear in the vertex pressures, one constant matrix
        W = always_wet_weights(V, tri[deep], nrm[deep])
        used = np.unique(tri[deep])
        # a deep vertex above the surface in an extreme motion gets no suction
        FM = -ca.mtimes(ca.DM(W[:, used]), ca.fmax(p[0, used.tolist()].T, 0))
        F_b, M_b = F_b + FM[0:3], M_b + FM[3:6]
        margins.append(ca.mmax(-depth[0, used.tolist()]))
    if np.any(dry):
        used = np.unique(tri[dry])
        margins.append(ca.mmax(depth[0, used.tolist()]))
    outs = [F_b, M_b] + ([ca.mmax(ca.vertcat(*margins))] if margins else [])
    fn = ca.Function("pressure_loads", [x0, R, t, rho, g], outs, {"never_inline": True})
    return fn, len(tri), int(np.sum(splash))


def triangle_weights(V: np.ndarray, tri: np.ndarray, nrm: np.ndarray) -> np.ndarray:
    """k x 18: each triangle's 6 x 3 W (column-major) with [F; M_O] = -W p when it is wet everywhere."""
    a = V[tri]
    area = 0.5 * np.linalg.norm(np.cross(a[:, 1] - a[:, 0], a[:, 2] - a[:, 0]), axis=1)
    rsum = a.sum(axis=1)
    W = np.zeros((len(tri), 6, 3))
    for c in range(3):
        W[:, 0:3, c] = (area / 3)[:, None] * nrm
        W[:, 3:6, c] = np.cross((area / 12)[:, None] * (a[:, c] + rsum), nrm)
    return W.transpose(0, 2, 1).reshape(len(tri), 18)


def always_wet_weights(V: np.ndarray, tri: np.ndarray, nrm: np.ndarray) -> np.ndarray:
    """6 x n_vertices W with [F; M_O] = -W p for triangles wet everywhere (linear pressure, exact)."""
    W = np.zeros((6, len(V)))
    per = triangle_weights(V, tri, nrm).reshape(len(tri), 3, 6)  # per triangle and vertex: a 6-vector
    for c in range(3):
        np.add.at(W.T, tri[:, c], per[:, c])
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


#: the keys of a `mesh:` mapping (read by `mesh_from_node`)
MESH_KEYS = table(
    "mesh",
    file=Key("a hull mesh file (STL, GDF, … in body axes, m), relative to the scenario file", "file",
             condition="one of file or parametric"),
    parametric=Key("a parametric hull sized by the vessel's particulars", "string", choices=("kvlcc2",),
                   condition="one of file or parametric"),
    stations=Key("stations of the parametric mesh", "integer", required=False, default=40, positive=True,
                 why_default="converged volume within 0.1 % (tests/hydro)"),
    levels=Key("waterlines of the parametric mesh", "integer", required=False, default=10, positive=True,
               why_default="converged volume within 0.1 % (tests/hydro)"),
    freeboard=Key("height of the parametric mesh above the waterline", "length", required=False, default=0.0,
                  nonnegative=True, why_default="cut at the calm waterline"),
)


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
        form = HullForm.from_particulars(vessel, mesh_node.sub("parametric")).solved()
        stations, levels = int(mesh_node.read("stations")), int(mesh_node.read("levels"))
        mesh = hull_mesh(form, stations, levels, mesh_node.read("freeboard"))
    mesh_node.finish()
    return mesh


@dataclass(frozen=True)
class NonlinearHydrostaticsInputs:
    mesh: Mesh  #: hull mesh, body axes, m
    #: triangles whose vertices all lie deeper than this (body z) are always wet: integrated without clipping
    always_wet_below: float | None
    #: triangles whose vertices all lie above this (body z, negative above the waterline) are always dry:
    #: skipped. Both assumptions are watched by the output `envelope_violation` (simulate warns)
    always_dry_above: float | None
    waves: Waves | None  #: incident waves (None: calm water, hydrostatics only)


class NonlinearHydrostatics(ForceModel):
    """Pressure integration over the instantaneous wetted surface; with the scenario's waves: Froude-Krylov."""

    kind = "nonlinear_hydrostatics"
    Inputs = NonlinearHydrostaticsInputs
    inputs: NonlinearHydrostaticsInputs  #: the model's inputs, typed
    KEYS = table(
        "nonlinear_hydrostatics", "Hydrostatic and Froude-Krylov forces integrated over the wetted hull mesh at "
        "the instantaneous position (and the incident waves' pressure).",
        mesh=Key("the hull mesh", "mapping", keys=MESH_KEYS),
        always_wet_below=Key("z below which panels are always wet (skips their test; faster)", "length",
                             required=False),
        always_dry_above=Key("z above which panels are always dry", "length", required=False),
        waves=Key("include the incident waves' pressure (Froude-Krylov) when the scenario has waves", "boolean",
                  required=False, default=True, why_default="the waves of the scenario act on the hull"),
    )

    @classmethod
    def parse(cls, node, vessel) -> NonlinearHydrostaticsInputs:
        mesh = mesh_from_node(node.node("mesh"), vessel)
        wet = node.read("always_wet_below")
        dry = node.read("always_dry_above")
        if wet is not None and dry is not None and dry >= wet:
            raise ScenarioError(node.sub("always_dry_above"), "must be above (less than) always_wet_below")
        use_waves = node.read("waves") and vessel.waves is not None
        node.finish()
        return NonlinearHydrostaticsInputs(mesh, wet, dry, vessel.waves if use_waves else None)

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        loads, n_panels, n_clipped = pressure_loads_function(self.inputs.mesh, self.inputs.waves,
                                                             self.inputs.always_wet_below, self.inputs.always_dry_above)
        F_b, M_b, *margin = loads(ctx.X[0:3], ctx.R, ctx.t, ctx.rho, ctx.g)
        tau = ctx.at_G(F_b, ca.DM.zeros(3), M_b)
        outputs = {"panels": (ca.DM(n_panels), "1"), "clipped_panels": (ca.DM(n_clipped), "1")}
        if margin:
            # > 0: an always-wet vertex is out of the water or an always-dry one under it, by so much;
            # < 0: the smallest margin
            outputs["envelope_violation"] = (margin[0], "m")
        return ForceResult(tau, outputs)
