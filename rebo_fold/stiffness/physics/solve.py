"""Solving the reduced system: small-strain stiffness by one sparse factorisation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .assemble import System


class SolveError(RuntimeError):
    pass


def factor(K: sp.spmatrix):
    """Sparse LU of a symmetric positive-definite matrix (SuperLU, symmetric ordering)."""
    return spla.splu(K.tocsc(), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})


@dataclass(frozen=True)
class LinearResult:
    stiffness: float            # N/m
    u_red: np.ndarray           # reduced displacement for a unit stroke (mm)
    twist_per_mm: float         # plate twist (rad per mm of stroke) when free, else 0


def linear_stiffness(system: System) -> LinearResult:
    """Axial K = reaction / stroke of the linear system (N/m)."""
    K = system.reduced_stiffness()
    d = system.delta_col
    free = np.ones(system.n_red, dtype=bool)
    free[d] = False
    idx = np.flatnonzero(free)
    Kff = K[idx][:, idx]
    kfd = K[idx, d].toarray().ravel()
    lu = factor(Kff)
    uf = lu.solve(-kfd)
    if not np.all(np.isfinite(uf)):
        raise SolveError("linear solve produced non-finite displacements (singular stiffness)")
    u = np.zeros(system.n_red)
    u[idx] = uf
    u[d] = 1.0
    reaction = float((K[d] @ u)[0])
    psi = float(u[system.psi_col]) if system.psi_col >= 0 else 0.0
    return LinearResult(stiffness=reaction * 1000.0, u_red=u, twist_per_mm=psi)
