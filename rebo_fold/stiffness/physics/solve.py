"""Solving the reduced system: small-strain stiffness and the first bifurcation.

The reduced stiffness is symmetric positive definite once the rig holds the
spring, so a sparse Cholesky factorisation solves it: CHOLMOD through the small
``cholespy`` wheel when it is installed (``pip install ".[fast]"``, several
times faster), else SciPy's SuperLU with a symmetric ordering.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ...errors import SpecError
from .assemble import System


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


def _partition(system: System):
    K = system.reduced_stiffness()
    d = system.delta_col
    idx = np.delete(np.arange(system.n_red), d)
    return K, d, idx


def linear_stiffness(system: System) -> LinearResult:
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


def geometric_stiffness(system: System, u_red: np.ndarray) -> sp.csr_matrix:
    """Reduced geometric (initial-stress) stiffness of the membrane forces of state ``u_red``.

    Per element, N = D_m eps at the centroid; K_G couples the translations of nodes
    i, j by A (grad N_i . N grad N_j) I_3, which is the same in every frame."""
    from . import elements as el

    m = system.mesh
    R, xy, area = el.frames(m.xyz[m.tri])
    ul = el.to_local(R, (system.T @ u_red).reshape(-1, 6)[m.tri])
    s = system.sheet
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
        rows.append(np.repeat(6 * m.tri + d, 3, axis=1).ravel())
        cols.append(np.tile(6 * m.tri + d, (1, 3)).ravel())
        vals.append(g.ravel())
    KG = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(6 * m.n_nodes,) * 2).tocsr()
    return (system.T.T @ KG @ system.T).tocsr()


@dataclass(frozen=True)
class Bifurcation:
    stroke: float            # mm of axial stroke at the first bifurcation (inf if none in compression)
    mode: np.ndarray         # reduced buckling mode (plate held)


def first_bifurcation(system: System, lin: LinearResult | None = None, modes: int = 3) -> Bifurcation:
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
