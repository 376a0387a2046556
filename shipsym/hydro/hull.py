"""A parametric KVLCC2-like hull and its panel mesh, with hydrostatics from the mesh.

Half-breadth y(x, z) = B/2 X(x) Z(z), x from midship (forward +), z down from the waterline:
- X = 1 on a parallel midbody [x_r, x_e]; towards the bow X = 1 - s^p_e (s: 0 at x_e, 1 at the forward
  perpendicular), towards the stern X = 1 - s^p_r — so bow and stern taper to the centreline;
- Z = 1 - (z / d)^q: near-rectangular sections (midship coefficient C_M = q / (q + 1)) rounded at the bilge.
Section areas are A(x) = B d C_M X(x); the entrance and run exponents are solved for the requested
block coefficient and longitudinal centre of buoyancy. The hull is meshed with quadrilateral panels on
both sides up to a freeboard (for nonlinear hydrostatics), and mesh files are written/read with meshio.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import AnalysisError


@dataclass(frozen=True)
class HullForm:
    """A parametric full-form hull: parallel midbody with tapered bow and stern, sized by its particulars."""

    lpp: float  #: m
    beam: float  #: m
    draught: float  #: m
    block_coefficient: float
    lcb: float  #: LCB forward of midship, fraction of Lpp
    #: the family's section shape (a full-form value, not one ship's particular)
    midship_coefficient: float = 0.98
    entrance: float = 0.18  #: length of the tapered bow, fraction of Lpp
    run: float = 0.30  #: length of the tapered stern, fraction of Lpp
    p_e: float = field(default=0.0, compare=False)
    p_r: float = field(default=0.0, compare=False)

    @classmethod
    def kvlcc2(cls) -> "HullForm":
        """The KVLCC2's particulars (Lpp 320 m, B 58 m, d 20.8 m, C_B 0.81, LCB 3.48 % forward of midship:
        Yasukawa & Yoshimura 2015, SIMMAN 2008), for tests and examples."""
        return cls(lpp=320.0, beam=58.0, draught=20.8, block_coefficient=0.81, lcb=0.0348)

    @classmethod
    def from_particulars(cls, vessel, path: str) -> "HullForm":
        """The form of a vessel's particulars lpp, beam, draught, block_coefficient and lcb_percent (a missing
        one is an error naming it)."""
        return cls(lpp=vessel.particular("lpp", path), beam=vessel.particular("beam", path),
                   draught=vessel.particular("draught", path),
                   block_coefficient=vessel.particular("block_coefficient", path),
                   lcb=vessel.particular("lcb_percent", path) / 100.0)

    @property
    def q(self) -> float:
        return self.midship_coefficient / (1 - self.midship_coefficient)

    def solved(self) -> "HullForm":
        """The form with entrance/run exponents and midbody position giving C_B and LCB."""
        L = self.lpp
        Le, Lr = self.entrance * L, self.run * L
        Lm = L - Le - Lr
        target_cp = self.block_coefficient / self.midship_coefficient

        def integrals(pe, pr):
            x_a = -L / 2  # aft perpendicular
            x_r, x_e = x_a + Lr, x_a + Lr + Lm
            area = Lm + Le * pe / (pe + 1) + Lr * pr / (pr + 1)
            # first moments: midbody, bow taper (1 - s^p over x_e..x_e+Le), stern taper (mirror)
            m_mid = Lm * (x_r + x_e) / 2
            m_bow = Le * (x_e * pe / (pe + 1) + Le * (0.5 - 1 / (pe + 2)))
            m_stern = Lr * (x_r * pr / (pr + 1) - Lr * (0.5 - 1 / (pr + 2)))
            return area, (m_mid + m_bow + m_stern) / area

        def eqs(v):
            pe, pr = np.exp(v)
            area, xb = integrals(pe, pr)
            return [area / L - target_cp, xb / L - self.lcb]

        from scipy.optimize import fsolve

        sol = fsolve(eqs, [np.log(2.0), np.log(2.0)], xtol=1e-13)
        pe, pr = np.exp(sol)
        if np.max(np.abs(eqs(sol))) > 1e-9:
            raise AnalysisError("no hull form for this C_B and LCB with these entrance and run lengths")
        return HullForm(self.lpp, self.beam, self.draught, self.block_coefficient, self.lcb, self.midship_coefficient,
                        self.entrance, self.run, float(pe), float(pr))

    def X(self, x: np.ndarray) -> np.ndarray:
        L = self.lpp
        x_a = -L / 2
        x_r, x_e = x_a + self.run * L, L / 2 - self.entrance * L
        s_bow = np.clip((x - x_e) / (self.entrance * L), 0, 1)
        s_stern = np.clip((x_r - x) / (self.run * L), 0, 1)
        return np.where(x > x_e, 1 - s_bow**self.p_e, np.where(x < x_r, 1 - s_stern**self.p_r, 1.0))

    def Z(self, z: np.ndarray) -> np.ndarray:
        """Vertical shape; above the waterline (z < 0) the sides are wall-sided."""
        zz = np.clip(np.asarray(z) / self.draught, 0, 1)
        return 1 - zz**self.q

    def half_breadth(self, x, z):
        return self.beam / 2 * self.X(x) * self.Z(z)


@dataclass
class Mesh:
    vertices: np.ndarray  #: n x 3 (body axes: x fwd, y stbd, z down; origin midship on the waterline)
    faces: np.ndarray  #: m x 4 vertex indices (quads; repeated index for triangles)

    def panels(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Centres, outward unit normals and areas of the panels (quads split in two triangles)."""
        v = self.vertices[self.faces]  # m x 4 x 3
        n1 = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        n2 = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 0])
        n = 0.5 * (n1 + n2)
        area = np.linalg.norm(n, axis=1)
        a1, a2 = 0.5 * np.linalg.norm(n1, axis=1), 0.5 * np.linalg.norm(n2, axis=1)
        c1 = v[:, [0, 1, 2]].mean(axis=1)
        c2 = v[:, [0, 2, 3]].mean(axis=1)
        w = np.where(area > 0, area, 1.0)
        centre = (c1 * a1[:, None] + c2 * a2[:, None]) / np.maximum(a1 + a2, 1e-300)[:, None]
        return centre, n / w[:, None], area

    def write(self, path: str | Path) -> None:
        """Write the mesh (format from the suffix: .stl, .obj, .vtk, … via meshio)."""
        import meshio

        tri = np.vstack([self.faces[:, [0, 1, 2]], self.faces[:, [0, 2, 3]]])
        tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
        meshio.write(str(path), meshio.Mesh(self.vertices, [("triangle", tri)]))

    @classmethod
    def read(cls, path: str | Path) -> "Mesh":
        import meshio

        m = meshio.read(str(path))
        faces = []
        for block in m.cells:
            if block.type == "triangle":
                faces.append(np.column_stack([block.data, block.data[:, 2]]))
            elif block.type == "quad":
                faces.append(block.data)
        return cls(np.asarray(m.points, float), np.vstack(faces).astype(int))


def hull_mesh(form: HullForm, n_x: int = 80, n_z: int = 16, freeboard: float = 0.0) -> Mesh:
    """Panels on both sides of the hull from the keel to z = -freeboard (stations clustered at the ends)."""
    L = form.lpp
    u = np.linspace(0, np.pi, n_x + 1)
    xs = -L / 2 * np.cos(u)
    zb = form.draught * np.sin(np.linspace(0, np.pi / 2, n_z + 1))  # waterline to keel, fine at the bilge
    zs = (
        np.concatenate(
            [np.linspace(-freeboard, 0, max(2, int(np.ceil(freeboard / (form.draught / n_z))) + 1))[:-1], zb]
        )
        if freeboard > 0
        else zb
    )
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    Y = form.half_breadth(X, Z)
    verts, faces = [], []
    for side in (1.0, -1.0):
        base = len(verts) and sum(len(v) for v in verts)
        verts.append(np.column_stack([X.ravel(), side * Y.ravel(), Z.ravel()]))
        nz = len(zs)
        for i in range(n_x):
            for j in range(nz - 1):
                a, b, c, d = i * nz + j, (i + 1) * nz + j, (i + 1) * nz + j + 1, i * nz + j + 1
                quad = [a, d, c, b] if side > 0 else [a, b, c, d]  # outward normals on both sides
                faces.append([base + k for k in quad])
    return Mesh(np.vstack(verts), np.array(faces))


def box_mesh(L: float, B: float, d: float, freeboard: float = 0.0, n: int = 6) -> Mesh:
    """A rectangular box from z = -freeboard to the keel z = d (sides, ends and bottom; open top), outward normals."""
    xs, zs, ys = np.linspace(-L / 2, L / 2, n + 1), np.linspace(-freeboard, d, n + 1), np.linspace(-B / 2, B / 2, n + 1)
    verts: list[np.ndarray] = []
    faces: list[list[int]] = []

    def grid(P: np.ndarray) -> None:
        base = sum(len(v) for v in verts)
        verts.append(P.reshape(-1, 3))
        n0, n1 = P.shape[0], P.shape[1]
        for i in range(n0 - 1):
            for j in range(n1 - 1):
                faces.append(
                    [base + i * n1 + j, base + i * n1 + j + 1, base + (i + 1) * n1 + j + 1, base + (i + 1) * n1 + j]
                )

    X, Z = np.meshgrid(xs, zs, indexing="ij")
    grid(np.stack([X, np.full_like(X, B / 2), Z], -1))
    grid(np.stack([X, np.full_like(X, -B / 2), Z], -1)[:, ::-1])
    Xb, Yb = np.meshgrid(xs, ys, indexing="ij")
    grid(np.stack([Xb, Yb, np.full_like(Xb, d)], -1)[:, ::-1])
    Yt, Zt = np.meshgrid(ys, zs, indexing="ij")
    grid(np.stack([np.full_like(Yt, L / 2), Yt, Zt], -1)[:, ::-1])
    grid(np.stack([np.full_like(Yt, -L / 2), Yt, Zt], -1))
    return Mesh(np.vstack(verts), np.array(faces))


@dataclass
class Hydrostatics:
    volume: float
    waterplane_area: float
    kb: float  #: height of the centre of buoyancy above the keel
    lcb: float  #: x of the centre of buoyancy (from midship, forward +)
    lcf: float  #: x of the centre of flotation
    bm_t: float
    bm_l: float  #: about the centre of flotation


def mesh_hydrostatics(mesh: Mesh, draught: float) -> Hydrostatics:
    """Hydrostatics of the part of the mesh below the waterline z = 0, by the divergence theorem.

    The open top at z = 0 adds nothing to the volume integrals written with z n_z; the waterplane is the
    projection of the wetted panels on z = 0 (its area and moments are integrals of n_z over the hull).
    """
    c, n, a = mesh.panels()
    wet = c[:, 2] > 0
    c, n, a = c[wet], n[wet], a[wet]
    # V = ∫ z n_z dS (outward normal; z down, the lid at z = 0 contributes 0)
    V = np.sum(c[:, 2] * n[:, 2] * a)
    xb = np.sum(0.5 * c[:, 2] ** 2 * n[:, 2] * a * 0 + c[:, 0] * c[:, 2] * n[:, 2] * a) / V
    zb = np.sum(0.5 * c[:, 2] ** 2 * n[:, 2] * a) / V
    awp, xf, Ixx, Iyy_f = waterplane(mesh)
    return Hydrostatics(V, awp, draught - zb, xb, xf, Ixx / V, Iyy_f / V)


def waterplane(mesh: Mesh, tol: float = 1e-9) -> tuple[float, float, float, float]:
    """Area, centre of flotation x, and second moments (about the centreline and about the centre of
    flotation) of the waterline polygon: the mesh vertices on z = 0, starboard then port, by Green's theorem."""
    v = mesh.vertices[np.abs(mesh.vertices[:, 2]) < tol]
    stbd = np.unique(v[v[:, 1] >= 0][:, :2], axis=0)
    port = np.unique(v[v[:, 1] < 0][:, :2], axis=0)
    xm = 0.5 * (v[:, 0].min() + v[:, 0].max())
    # starboard from stern to bow, port back; points sharing an x (a flat transom or bow) in boundary order
    s_order = np.lexsort((np.where(stbd[:, 0] < xm, stbd[:, 1], -stbd[:, 1]), stbd[:, 0]))
    p_order = np.lexsort((np.where(port[:, 0] > xm, -port[:, 1], port[:, 1]), -port[:, 0]))
    poly = np.vstack([stbd[s_order], port[p_order]])
    x, y = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    A = 0.5 * np.sum(cr)
    sign = np.sign(A)
    A = abs(A)
    cx = sign * np.sum((x + x1) * cr) / (6 * A)
    Ixx = sign * np.sum((y**2 + y * y1 + y1**2) * cr) / 12  # ∫ y^2 dA
    Iyy = sign * np.sum((x**2 + x * x1 + x1**2) * cr) / 12  # ∫ x^2 dA
    return A, cx, Ixx, Iyy - A * cx**2


__all__ = ["HullForm", "Mesh", "hull_mesh", "mesh_hydrostatics", "Hydrostatics"]
