"""The small-strain system of one shell mesh: assembly, its factorisation, the stiffness and the first bifurcation.

``LinearSystem`` holds a mesh of flat shell triangles (``elements``) of one
material and the crease springs that join its faces (``creases``), every node
with its 6 DOFs.  Unknowns are *reduced* DOFs, ``u_full = T @ u_red``: the
caller's kinematic map carries its supports exactly (held DOFs have no column;
a driven plate is one column, ``drive_col``, and a free twist another,
``twist_col``).  Assembly is vectorised: one COO build over all (E, 18, 18)
element matrices and all (P, 12, 12) crease springs, whose stiffness is the
crease law's at rest.

The reduced stiffness is symmetric positive definite once the rig holds the
spring, so a sparse Cholesky factorisation solves it: CHOLMOD through the small
``cholespy`` wheel when it is installed (``pip install ".[fast]"``, several
times faster), else SciPy's SuperLU with a symmetric ordering.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SpecError
from . import elements as el
from .creases import CreaseLines


@dataclass(frozen=True)
class Material:
    """A homogeneous isotropic sheet: Young's modulus (MPa), Poisson's ratio and thickness (mm)."""

    E_MPa: float
    nu: float
    thickness: float


class LinearSystem:
    """The reduced linear system of a shell mesh: nodes ``xyz`` (N, 3) mm, triangles ``tri`` (T, 3), one
    ``material``, crease springs ``lines``, and the kinematic map ``T`` (6N, n_red) of the supports, with the
    reduced column of the driven plate (``drive_col``) and of a free twist (``twist_col``, -1 if none)."""

    def __init__(self, xyz: np.ndarray, tri: np.ndarray, material: Material, lines: CreaseLines,
                 T: sp.csr_matrix, drive_col: int, twist_col: int = -1):
        self.xyz, self.tri, self.material, self.lines = xyz, tri, material, lines
        self.pa, self.pb, self.length, self.frame = lines.a, lines.b, lines.length, lines.frame
        self.rho, self.opening = lines.fold, lines.opening
        self.k_trans, self.k_rot = lines.law.stiffness(lines.fold)
        self.T, self.delta_col, self.psi_col, self.n_red = T, drive_col, twist_col, T.shape[1]

    @property
    def n_nodes(self) -> int:
        return len(self.xyz)

    def crease_blocks(self) -> tuple[np.ndarray, np.ndarray]:
        """(P, 12, 12) spring matrices of the crease pairs and their (P, 12) DOFs."""
        F = self.frame
        kt = np.einsum("pji,pj,pjk->pik", F, self.k_trans * self.length[:, None], F)
        kr = np.einsum("pji,pj,pjk->pik", F, self.k_rot * self.length[:, None], F)
        K6 = np.zeros((len(F), 6, 6))
        K6[:, :3, :3] = kt
        K6[:, 3:, 3:] = kr
        blocks = np.concatenate([np.concatenate([K6, -K6], 2), np.concatenate([-K6, K6], 2)], 1)
        dofs = np.concatenate([6 * self.pa[:, None] + np.arange(6), 6 * self.pb[:, None] + np.arange(6)], 1)
        return blocks, dofs

    @cached_property
    def element_data(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frames (E,3,3) and local membrane/bending matrices (E,9,9) of every triangle."""
        s = self.material
        R, xy, area = el.frames(self.xyz[self.tri])
        ne = len(area)
        Km, Kb = el.local_stiffness(xy, area, np.full(ne, s.E_MPa), np.full(ne, s.nu), np.full(ne, s.thickness))
        return R, Km, Kb

    def _entries(self):
        """(values, row DOF, column DOF) of every element and crease-spring matrix entry (full DOFs)."""
        R, Km, Kb = self.element_data
        Ke = el.to_global(el.expand(Km, Kb), R)
        dofs = (6 * self.tri[:, :, None] + np.arange(6)[None, None, :]).reshape(len(self.tri), 18)
        blocks, sd = self.crease_blocks()
        vals = np.concatenate([Ke.ravel(), blocks.ravel()])
        rows = np.concatenate([np.repeat(dofs, 18, axis=1).ravel(), np.repeat(sd, 12, 1).ravel()])
        cols = np.concatenate([np.tile(dofs, (1, 18)).ravel(), np.tile(sd, (1, 12)).ravel()])
        return vals, rows, cols

    def full_stiffness(self) -> sp.csr_matrix:
        """(6N, 6N) stiffness of the elements and the crease springs (N/mm, N mm/rad), no supports."""
        v, r, c = self._entries()
        return sp.csr_matrix((v, (r, c)), shape=(6 * self.n_nodes,) * 2)

    def reduced_stiffness(self) -> sp.csr_matrix:
        return (self.T.T @ self.full_stiffness() @ self.T).tocsr()

    def energy_parts(self, u: np.ndarray, elements: bool = True) -> tuple[np.ndarray, ...]:
        """Strain energy (N mm) of a nodal field ``u`` (N, 6): membrane and bending per triangle (T,), and the
        creases' translational and rotational energy per pair and mode (P, 3) in the (axis, chord, bisector)
        frame."""
        R, Km, Kb = self.element_data
        ul = el.to_local(R, u[self.tri]) * (1.0 if elements else 0.0)
        um, ub = ul[:, el.MEMBRANE_DOFS], ul[:, el.BENDING_DOFS]
        em = 0.5 * np.einsum("ei,eij,ej->e", um, Km, um)
        eb = 0.5 * np.einsum("ei,eij,ej->e", ub, Kb, ub)
        F = self.frame
        dt = np.einsum("pij,pj->pi", F, u[self.pb, :3] - u[self.pa, :3])
        dr = np.einsum("pij,pj->pi", F, u[self.pb, 3:] - u[self.pa, 3:])
        et = 0.5 * self.k_trans * self.length[:, None] * dt ** 2
        er = 0.5 * self.k_rot * self.length[:, None] * dr ** 2
        return em, eb, et, er


class SolveError(SpecError):
    """A mechanics solve that failed; names the step (and the last converged stroke when there is one)."""

    def __init__(self, step: str, message: str, last_stroke: float | None = None):
        where = f" (last converged stroke {last_stroke:.3f} mm)" if last_stroke is not None else ""
        super().__init__("solve", f"{step}: {message}{where}", "a finer mesh level or a smaller step")
        self.step = step
        self.last_stroke = last_stroke


class Factor:
    """A reusable factorisation of an SPD sparse matrix; ``solve(b)`` for one or many right-hand sides."""

    def __init__(self, K: sp.spmatrix):
        self.n = K.shape[0]
        try:
            from cholespy import CholeskySolverD, MatrixType
        except ImportError:
            self._lu = spla.splu(K.tocsc(), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
            self.backend = "superlu"
        else:
            coo = K.tocoo()
            self._ch = CholeskySolverD(self.n, coo.row.astype(np.int32), coo.col.astype(np.int32),
                                       np.ascontiguousarray(coo.data, dtype=np.float64), MatrixType.COO)
            self.backend = "cholmod"

    def solve(self, b: np.ndarray) -> np.ndarray:
        b = np.ascontiguousarray(b, dtype=np.float64)
        if self.backend == "superlu":
            return self._lu.solve(b)
        x = np.zeros_like(b)
        self._ch.solve(b, x)
        return x


@dataclass(frozen=True)
class LinearResult:
    stiffness: float            # N/m
    u_red: np.ndarray           # reduced displacement for a unit stroke (mm)
    twist_per_mm: float         # plate twist (rad per mm of stroke) when free, else 0
    dofs: int
    backend: str


def _partition(system: LinearSystem):
    K = system.reduced_stiffness()
    d = system.delta_col
    idx = np.delete(np.arange(system.n_red), d)
    return K, d, idx


def linear_stiffness(system: LinearSystem) -> LinearResult:
    """Axial K = reaction / stroke of the linear system (N/m)."""
    K, d, idx = _partition(system)
    Kff = K[idx][:, idx]
    kfd = K[idx, d].toarray().ravel()
    f = Factor(Kff)
    uf = f.solve(-kfd)
    if not np.all(np.isfinite(uf)):
        raise SolveError("linear solve", "non-finite displacements: the stiffness matrix is singular")
    u = np.zeros(system.n_red)
    u[idx] = uf
    u[d] = 1.0
    reaction = float((K[d] @ u)[0])
    if not reaction > 0:
        raise SolveError("linear solve", f"non-positive axial reaction {reaction:.3g} N/mm")
    psi = float(u[system.psi_col]) if system.psi_col >= 0 else 0.0
    return LinearResult(stiffness=reaction * 1000.0, u_red=u, twist_per_mm=psi, dofs=len(idx), backend=f.backend)


def geometric_stiffness(system: LinearSystem, u_red: np.ndarray) -> sp.csr_matrix:
    """Reduced geometric (initial-stress) stiffness of the membrane forces of state ``u_red``.

    Per element, N = D_m eps at the centroid; K_G couples the translations of nodes
    i, j by A (grad N_i . N grad N_j) I_3, which is the same in every frame."""
    tri = system.tri
    R, xy, area = el.frames(system.xyz[tri])
    ul = el.to_local(R, (system.T @ u_red).reshape(-1, 6)[tri])
    s = system.material
    ne = len(area)
    Dm = el.membrane_dmatrix(np.full(ne, s.E_MPa), np.full(ne, s.nu), np.full(ne, s.thickness))
    Bm = el.membrane_B(xy, area, np.full(3, 1.0 / 3.0))
    N = np.einsum("eab,ebj,ej->ea", Dm, Bm, ul[:, el.MEMBRANE_DOFS])     # (E, 3): Nxx, Nyy, Nxy (N/mm)
    b, c = el._bc(xy)
    grad = np.stack([b, c], axis=2) / (2 * area)[:, None, None]           # (E, 3 nodes, 2)
    Nm = np.stack([np.stack([N[:, 0], N[:, 2]], 1), np.stack([N[:, 2], N[:, 1]], 1)], 1)
    g = area[:, None, None] * np.einsum("eia,eab,ejb->eij", grad, Nm, grad)   # (E, 3, 3)
    rows, cols, vals = [], [], []
    for d in range(3):
        rows.append(np.repeat(6 * tri + d, 3, axis=1).ravel())
        cols.append(np.tile(6 * tri + d, (1, 3)).ravel())
        vals.append(g.ravel())
    KG = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(6 * system.n_nodes,) * 2).tocsr()
    return (system.T.T @ KG @ system.T).tocsr()


@dataclass(frozen=True)
class Bifurcation:
    stroke: float            # mm of axial stroke at the first bifurcation (inf if none in compression)
    mode: np.ndarray         # reduced buckling mode (plate held)


def first_bifurcation(system: LinearSystem, lin: LinearResult | None = None, modes: int = 3) -> Bifurcation:
    """Linearised buckling under displacement control: the smallest stroke lambda at which
    K + lambda K_G(unit stroke) is singular with the plate held (pre-buckling state linear)."""
    lin = lin or linear_stiffness(system)
    K, _, idx = _partition(system)
    KG = geometric_stiffness(system, lin.u_red)
    Kff = K[idx][:, idx].tocsc()
    Gff = KG[idx][:, idx].tocsc()
    f = Factor(Kff)
    Minv = spla.LinearOperator(Kff.shape, matvec=f.solve, dtype=float)
    try:
        mu, vec = spla.eigsh(Gff, k=modes, M=Kff, Minv=Minv, which="SA", tol=1e-8, maxiter=5000)
    except spla.ArpackNoConvergence as exc:
        raise SolveError("bifurcation", f"the buckling eigen-solve did not converge ({exc})") from None
    neg = mu < 0
    if not neg.any():
        return Bifurcation(stroke=float("inf"), mode=np.zeros(system.n_red))
    i = int(np.argmin(mu))
    u = np.zeros(system.n_red)
    u[idx] = vec[:, i]
    return Bifurcation(stroke=float(-1.0 / mu[i]), mode=u)
