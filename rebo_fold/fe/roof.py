"""A published shell benchmark for the path: the hinged cylindrical roof under a central point load.

Sze, Liu & Lo (2004), "Popular benchmark problems for geometric nonlinear
analysis of shells", Finite Elements in Analysis and Design 40, 1551-1569,
Section 3.8: a shallow cylindrical panel of radius 2540 mm, its straight edges
508 mm long and hinged (translations held), its curved edges free, 0.2 rad of
arc, E = 3102.75 MPa, nu = 0.3, loaded by P at its centre C.  At 12.7 mm thick
the path snaps through (the load passes a maximum and falls while C goes on
down); at 6.35 mm it also snaps back (C itself turns back up while the load
goes negative), which no control of C's deflection can follow.  Their
Tables 9a and 9d give P / P_max (P_max = 3000 N) against C's deflection W_C
along the path, from 16 x 16 and 24 x 24 S4R elements on a quarter
(``SZE_2004``).

Here the same quarter (symmetry planes through C) is meshed with this
package's flat shell triangles (DKT + GT9, ``elements``), made geometrically
nonlinear by the corotational formulation (``corotational``), and the path is
traced by arc-length continuation (``continuation.arc_length``) with C's
deflection as the control that may turn back; P is four times the quarter's
reaction at C.  ``tests/test_continuation.py`` compares the path with the
tables.  Units: mm, N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import elements as el
from .corotational import ElementSet, assemble_elements, exp_map

RADIUS, HALF_LENGTH, HALF_ANGLE = 2540.0, 254.0, 0.1     # mm, mm, rad
E_MPA, NU = 3102.75, 0.3
P_MAX = 3000.0                                             # N, the tables' reference load

# Tables 9a (12.7 mm) and 9d (6.35 mm) of Sze, Liu & Lo (2004): (P / P_max, W_C mm) in the order of the path
SZE_2004 = {
    12.7: np.array([
        [0.0877, 0.693], [0.1980, 1.638], [0.3473, 3.087], [0.4686, 4.477], [0.5647, 5.802], [0.6381, 7.057],
        [0.6908, 8.237], [0.7246, 9.339], [0.7412, 10.358], [0.7421, 11.293], [0.7286, 12.141],
        [0.7023, 12.903], [0.6649, 13.583], [0.6182, 14.188], [0.5643, 14.728], [0.5055, 15.217],
        [0.4442, 15.676], [0.3830, 16.125], [0.3245, 16.590], [0.2717, 17.094], [0.2272, 17.657],
        [0.1940, 18.299], [0.1750, 19.028], [0.1729, 19.852], [0.1905, 20.771], [0.2303, 21.780],
        [0.2950, 22.875], [0.3871, 24.049], [0.4443, 24.663], [0.5093, 25.293], [0.5826, 25.940],
        [0.6644, 26.601], [0.7551, 27.276], [0.8549, 27.964], [0.9643, 28.663], [1.0835, 29.374]]),
    6.35: np.array([
        [0.0517, 1.846], [0.1182, 5.271], [0.1583, 8.257], [0.1837, 10.799], [0.1914, 11.904],
        [0.1953, 12.892], [0.1950, 13.752], [0.1901, 14.472], [0.1806, 15.050], [0.1671, 15.501],
        [0.1323, 16.145], [0.0923, 16.602], [0.0504, 16.915], [0.0083, 17.008], [-0.0312, 16.697],
        [-0.0622, 15.780], [-0.0739, 15.206], [-0.0861, 14.767], [-0.1001, 14.520], [-0.1142, 14.451],
        [-0.1247, 14.862], [-0.1288, 15.778], [-0.1271, 16.961], [-0.1196, 18.320], [-0.1055, 19.817],
        [-0.0825, 21.420], [-0.0484, 23.100], [-0.0006, 24.824], [0.0626, 26.565], [0.1427, 28.302],
        [0.2403, 30.023], [0.3559, 31.720], [0.4898, 33.388], [0.6417, 35.024], [0.8114, 36.626],
        [1.0313, 38.450]]),
}


@dataclass(frozen=True)
class RoofPath:
    deflection: np.ndarray       # W_C, mm, along the path (it may turn back)
    load: np.ndarray             # P, N, on the whole roof
    stopped: str                 # why the continuation ended ("" at the deflection asked for)
    nodes: int
    elements: int


def roof_mesh(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The quarter: (node positions (N, 3), triangles (2 n^2, 3), held DOFs (N, 6), node C).  X along the
    axis (0 at C, the curved free edge at X = 254), the arc from C (0 rad) to the hinged edge (0.1 rad)."""
    X, a = np.meshgrid(np.linspace(0.0, HALF_LENGTH, n + 1), np.linspace(0.0, HALF_ANGLE, n + 1), indexing="ij")
    xyz = np.column_stack([X.ravel(), RADIUS * np.sin(a.ravel()), RADIUS * np.cos(a.ravel())])
    ids = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    p, q, r, s = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), ids[:-1, 1:].ravel()
    tri = np.concatenate([np.column_stack([p, q, r]), np.column_stack([p, r, s])])
    held = np.zeros((len(xyz), 6), dtype=bool)
    held[ids[:, -1], :3] = True                       # the hinged straight edge
    held[np.ix_(ids[0, :], np.array([0, 4, 5]))] = True   # symmetry X = 0: u_X, r_Y, r_Z
    held[np.ix_(ids[:, 0], np.array([1, 3, 5]))] = True   # symmetry through C along the axis: u_Y, r_X, r_Z
    return xyz, tri, held, int(ids[0, 0])


class _Roof:
    """The quarter as an arc-length problem (``continuation``): state (x, R, W_C)."""

    def __init__(self, n: int, thickness: float):
        xyz, tri, held, c = roof_mesh(n)
        self.n_nodes, self.n_elements = len(xyz), len(tri)
        _R, xy, area = el.frames(xyz[tri])
        ones = np.ones(len(tri))
        Km, Kb = el.local_stiffness(xy, area, E_MPA * ones, NU * ones, thickness * ones)
        self.elements = ElementSet(xyz, tri, el.expand(Km, Kb))
        self.xyz = xyz
        self.control = np.zeros(6 * len(xyz))
        self.control[6 * c + 2] = -1.0                # C moves down
        held[c, 2] = True                             # ... by the control, not by equilibrium
        self.free = np.flatnonzero(~held.ravel())

    def internal(self, x: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, sp.csr_matrix]:
        f, (values, rows, cols) = assemble_elements(self.elements, x, R)
        return f, sp.csr_matrix((values, (rows, cols)), shape=(len(f),) * 2)

    def start(self):
        return self.xyz.copy(), np.repeat(np.eye(3)[None], self.n_nodes, axis=0), 0.0

    def evaluate(self, state):
        x, R, _w = state
        f, K = self.internal(x, R)
        self.f, self.K = f, K
        return f[self.free], K[self.free][:, self.free].tocsc(), (K @ self.control)[self.free]

    def update(self, state, dq, ds):
        x, R, w = state
        du = self.control * ds
        du[self.free] += dq
        d = du.reshape(-1, 6)
        return x + d[:, :3], np.einsum("nij,njk->nik", exp_map(d[:, 3:]), R), w + ds

    def factor(self, K):
        return spla.splu(K, permc_spec="MMD_AT_PLUS_A")

    def record(self, state, lu):
        return 4.0 * float(self.control @ self.f)       # the quarter carries a quarter of P


def roof_path(thickness: float, n: int = 16, deflection: float = 30.0, steps: int = 60) -> RoofPath:
    """The path of the roof ``thickness`` mm thick on an ``n`` x ``n`` quarter (two triangles a square) from
    rest until C has gone ``deflection`` mm down, in arc steps of about ``deflection / steps``."""
    from .continuation import arc_length

    problem = _Roof(n, thickness)
    _, Kff, g = problem.evaluate(problem.start())
    rate = problem.factor(Kff).solve(g)                             # -dq/dW_C at rest
    k0 = float(problem.control @ (problem.K @ problem.control)) - float(g @ rate)   # the quarter's dP/dW_C
    points, why = arc_length(problem, dl=deflection / steps, q_scale=float(np.linalg.norm(rate)),
                             s_max=deflection, max_steps=20 * steps, rtol=1e-9,
                             force_scale=abs(k0) * deflection)
    return RoofPath(deflection=np.array([0.0] + [p.s for p in points]),
                    load=np.array([0.0] + [p.out for p in points]), stopped=why, nodes=problem.n_nodes,
                    elements=problem.n_elements)


def distance_to_path(path: RoofPath, reference: np.ndarray) -> np.ndarray:
    """Each reference point's (rows of P / P_max, W_C mm) distance to the path's polyline in the (W_C, P)
    plane, in shares of the reference's ranges: how far the traced curve runs from the published one."""
    ref = np.column_stack([reference[:, 1], reference[:, 0] * P_MAX])
    scale = np.ptp(ref, axis=0)
    pts = np.column_stack([path.deflection, path.load]) / scale
    a, b = pts[:-1], pts[1:]
    out = []
    for p in ref / scale:
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
        out.append(float(np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1))))
    return np.array(out)


__all__ = ["P_MAX", "SZE_2004", "RoofPath", "distance_to_path", "roof_mesh", "roof_path"]
