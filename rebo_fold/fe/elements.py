"""Vectorised flat-shell triangle kernels: membrane with drilling rotations + DKT plate bending.

One element = 3 nodes x 6 DOFs (ux, uy, uz, rx, ry, rz), the layout OpenSees
uses, so that the reference engine's ShellDKGT element is the same element:

* membrane -- the generalised-conforming GT9 triangle (Long & Xu 1994) as
  ShellDKGT implements it: the constant-strain field plus a linear strain field
  driven by the corner drilling rotations (exact with a 3-point rule);
* bending -- the Discrete Kirchhoff Triangle (Batoz, Bathe & Ho 1980): slopes
  interpolated quadratically on the corners and mid-sides, Kirchhoff imposed at
  the corners and, in the tangential direction, along each edge; the normal
  slope varies linearly along an edge.  Curvature is linear, so the 3 mid-side
  points integrate the energy exactly.

Every function works on arrays of elements at once (no loop per element).
Local frame (as ShellDKGT): e1 along edge 1-2, e2 in plane by Gram-Schmidt
of edge 1-3, e3 = e1 x e2.
"""

from __future__ import annotations

import numpy as np

from . import vec3

GAUSS = np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]])   # mid-side points, weight A/3


def frames(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rotation (..., 3, 3) whose rows are e1, e2, e3; local 2D corners (..., 3, 2); area (...) of
    triangles with corners ``x`` (..., 3, 3)."""
    R, L, a, b = frame_components(np.moveaxis(x, (-1, -2), (0, 1)))
    xy = np.zeros(x.shape[:-1] + (2,))
    xy[..., 1, 0], xy[..., 2, 0], xy[..., 2, 1] = L, a, b
    return np.moveaxis(R, (0, 1), (-2, -1)), xy, 0.5 * L * b


def frame_components(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The frames of triangles with corners ``x`` (3 coordinates, 3 corners, *N), component-first (``vec3``):
    rows e1, e2, e3 (3, 3, *N), and the local corners -- corner 1 at the origin, corner 2 at (L, 0), corner 3
    at (a, b)."""
    v1, v2 = x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]
    L = vec3.norm(v1)
    e1 = v1 / L
    a = vec3.dot(v2, e1)
    w = v2 - a * e1
    b = vec3.norm(w)
    e2 = w / b
    return np.stack([e1, e2, vec3.cross(e1, e2)]), L, a, b


def _bc(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """b_i = y_j - y_k, c_i = x_k - x_j (i, j, k cyclic): d l_i/dx = b_i/2A, d l_i/dy = c_i/2A."""
    x, y = xy[..., 0], xy[..., 1]
    j, k = [1, 2, 0], [2, 0, 1]
    return y[:, j] - y[:, k], x[:, k] - x[:, j]


def membrane_dmatrix(E: np.ndarray, nu: np.ndarray, t: np.ndarray) -> np.ndarray:
    c = (E * t / (1 - nu ** 2))[:, None, None]
    D = np.zeros((len(c), 3, 3))
    D[:, 0, 0] = D[:, 1, 1] = 1.0
    D[:, 0, 1] = D[:, 1, 0] = nu
    D[:, 2, 2] = (1 - nu) / 2
    return c * D


def membrane_B(xy: np.ndarray, area: np.ndarray, point: np.ndarray) -> np.ndarray:
    """(E, 3, 9) strains (exx, eyy, gxy) from (u, v, rz) of the 3 corners at area coords ``point``."""
    b, c = _bc(xy)
    A2 = (2 * area)[:, None]
    l = point
    B = np.zeros((len(xy), 3, 9))
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        gb = (b[:, k] * l[j] - b[:, j] * l[k]) / (2 * A2[:, 0])
        gc = (c[:, k] * l[j] - c[:, j] * l[k]) / (2 * A2[:, 0])
        B[:, 0, 3 * i] = b[:, i] / A2[:, 0]
        B[:, 1, 3 * i + 1] = c[:, i] / A2[:, 0]
        B[:, 2, 3 * i] = c[:, i] / A2[:, 0]
        B[:, 2, 3 * i + 1] = b[:, i] / A2[:, 0]
        B[:, 0, 3 * i + 2] = b[:, i] * gb
        B[:, 1, 3 * i + 2] = c[:, i] * gc
        B[:, 2, 3 * i + 2] = c[:, i] * gb + b[:, i] * gc
    return B


def _dkt_slopes(xy: np.ndarray) -> np.ndarray:
    """(E, 12, 9): slopes (w,x, w,y) at corners 1-3 and mid-sides 12, 23, 31 from (w, rx, ry) per corner.

    With the right-hand rotation vector, w,x = -ry and w,y = rx (Kirchhoff).  Mid-side k of
    edge i->j: tangential slope from the cubic edge deflection, 3/(2L)(w_j - w_i) - (s_i + s_j).tau / 4;
    normal slope the mean of the corners'."""
    E = len(xy)
    S = np.zeros((E, 12, 9))
    for i in range(3):
        S[:, 2 * i, 3 * i + 2] = -1.0       # w,x = -ry
        S[:, 2 * i + 1, 3 * i + 1] = 1.0    # w,y = rx
    corner = S[:, :6].reshape(E, 3, 2, 9)
    for m, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        d = xy[:, j] - xy[:, i]
        L = np.linalg.norm(d, axis=1)
        tau = d / L[:, None]
        si_sj = corner[:, i] + corner[:, j]                      # (E, 2, 9)
        proj = np.einsum("ea,eb,ebk->eak", tau, tau, si_sj)
        mid = 0.5 * si_sj - 0.75 * proj
        mid[:, :, 3 * j] += 1.5 / L[:, None] * tau
        mid[:, :, 3 * i] -= 1.5 / L[:, None] * tau
        S[:, 6 + 2 * m: 8 + 2 * m] = mid
    return S


def bending_B(xy: np.ndarray, area: np.ndarray, point: np.ndarray, S: np.ndarray | None = None) -> np.ndarray:
    """(E, 3, 9) curvatures (w,xx, w,yy, 2 w,xy) from (w, rx, ry) of the corners at ``point``."""
    if S is None:
        S = _dkt_slopes(xy)
    b, c = _bc(xy)
    A2 = 2 * area
    l = point
    # quadratic shape functions: corners l_i (2 l_i - 1), mid-sides 4 l_i l_j (12, 23, 31)
    dN = np.zeros((6, 3))                                       # dN_a / dl_m
    for i in range(3):
        dN[i, i] = 4 * l[i] - 1
    for m, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        dN[3 + m, i] = 4 * l[j]
        dN[3 + m, j] = 4 * l[i]
    dNx = dN @ b.T / A2                                          # (6, E)
    dNy = dN @ c.T / A2
    G = np.zeros((len(xy), 3, 12))
    G[:, 0, 0::2] = dNx.T
    G[:, 1, 1::2] = dNy.T
    G[:, 2, 0::2] = dNy.T
    G[:, 2, 1::2] = dNx.T
    return G @ S


# local DOF positions in the 18-vector (u, v, w, rx, ry, rz per node)
MEMBRANE_DOFS = np.array([0, 1, 5, 6, 7, 11, 12, 13, 17])
BENDING_DOFS = np.array([2, 3, 4, 8, 9, 10, 14, 15, 16])


def local_stiffness(xy: np.ndarray, area: np.ndarray, E: np.ndarray, nu: np.ndarray,
                    t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Membrane and bending stiffness (E, 9, 9) each, in the local frame."""
    Dm = membrane_dmatrix(E, nu, t)
    Db = Dm * (t ** 2 / 12.0)[:, None, None]
    S = _dkt_slopes(xy)
    w = (area / 3.0)[:, None, None]
    Km = np.zeros((len(xy), 9, 9))
    Kb = np.zeros((len(xy), 9, 9))
    for point in GAUSS:
        Bm = membrane_B(xy, area, point)
        Bb = bending_B(xy, area, point, S)
        Km += w * np.einsum("eai,eab,ebj->eij", Bm, Dm, Bm)
        Kb += w * np.einsum("eai,eab,ebj->eij", Bb, Db, Bb)
    return Km, Kb


def expand(Km: np.ndarray, Kb: np.ndarray) -> np.ndarray:
    """Place membrane and bending blocks into the (E, 18, 18) local element matrix."""
    K = np.zeros((len(Km), 18, 18))
    K[:, MEMBRANE_DOFS[:, None], MEMBRANE_DOFS[None, :]] = Km
    K[:, BENDING_DOFS[:, None], BENDING_DOFS[None, :]] = Kb
    return K


def to_global(K_local: np.ndarray, R: np.ndarray) -> np.ndarray:
    """K_g = L^T K L with L = blockdiag(R x 6), applied block by block."""
    K5 = K_local.reshape(-1, 6, 3, 6, 3)
    return np.einsum("eji,eajbk,ekl->eaibl", R, K5, R, optimize=True).reshape(-1, 18, 18)


def to_local(R: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Element DOF vectors (E, 18) in each element's frame from global nodal values (E, 3, 6)."""
    return np.concatenate([np.einsum("eij,enj->eni", R, u[:, :, :3]),
                           np.einsum("eij,enj->eni", R, u[:, :, 3:])], axis=2).reshape(len(R), 18)


def shell_stiffness(x: np.ndarray, E: np.ndarray, nu: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Global (E, 18, 18) stiffness of flat shell triangles with corners ``x`` (E, 3, 3)."""
    R, xy, area = frames(x)
    Km, Kb = local_stiffness(xy, area, E, nu, t)
    return to_global(expand(Km, Kb), R)
