"""The rest state as folded: creases whose natural angle has relaxed toward flat.

A crease that is folded and let go opens slowly: its natural (stress-free)
angle creeps back toward flat, logarithmically in time (Thiria & Adda-Bedia,
"Relaxation mechanisms in the unfolding of thin sheets", PRL 107, 025506,
2011; Farain, arXiv:1905.09220, measures the rate for Mylar and paper).  In a
folded spring the geometry holds every crease at its folded angle, so a
relaxed crease pushes on its faces and the spring settles into a
self-stressed rest state whose length is not the designed one.

Here the natural fold of every crease, as a deviation from flat, is
``(1 - r) * rho`` (``rho`` the folded deviation), ``r`` the sheet's
``crease_relaxation`` (0: the folded state is stress-free, every preset; the
paper gives no number).  The 180-degree folds (fin folds, the glue tab's
hinge) are held at their fold: their opening direction is a matter of ply
order, which the mesh does not carry, and either sign moves K by under 7 %
at r = 0.5 (25 deg) and the rest length by under 0.1 %.

The rest state is the equilibrium with the plate free (zero force), the
bottom ring held and the top ring kept level: the rest rotations are applied
in load steps and Newton's method solves the free DOFs and the plate's
height together (the plate row condensed on the free DOFs' factor).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ....fe.linear import SolveError

FLAT_FOLD = np.pi - 0.05         # rad: a crease folded further than this is a flat (180-degree) fold
LOAD_STEPS = 8
MAX_ITERATIONS = 25
TOL = 1e-9                       # N (and mm for the plate's height): the rest state's residual


@dataclass(frozen=True)
class RestState:
    """The self-stressed rest state of one mesh: positions, rotations and the plate's height."""

    x: np.ndarray
    R: np.ndarray
    change: float                # mm: the rest length minus the designed one (> 0: longer)
    relaxation: float            # r of the sheet
    iterations: int


def rest_rotations(system, relaxation: float) -> np.ndarray:
    """(P, 3) rest rotation of each crease spring in its frame: the fold opened by ``relaxation * rho``."""
    rest = np.zeros((len(system.pa), 3))
    bent = system.rho < FLAT_FOLD
    rest[:, 0] = np.where(bent, system.opening * relaxation * system.rho, 0.0)
    return rest


def relaxed_rest(solver, relaxation: float) -> RestState:
    """The rest state of ``solver``'s mesh with its creases relaxed by ``relaxation`` (see module doc)."""
    system = solver.system
    x, R = system.xyz.copy(), np.repeat(np.eye(3)[None], solver.n, axis=0)
    target = rest_rotations(system, relaxation)
    t = solver.stroke_dir
    s = 0.0
    total = 0
    solver.springs.reset()
    for k in range(1, LOAD_STEPS + 1):
        solver.springs.rest = target * (k / LOAD_STEPS)
        for _ in range(MAX_ITERATIONS):
            f, K = solver.internal(x, R)
            rq, rs = f[solver.free], float(t @ f)
            _, lu, _ = solver._factor(K)
            a = lu.solve(rq)
            kft = (K @ t)[solver.free]
            ds = -(rs - kft @ a) / solver._reaction_tangent(K, lu)
            du = t * ds
            du[solver.free] += -a - lu.solve(kft) * ds
            if not np.all(np.isfinite(du)):
                raise SolveError("rest state", f"the solve diverged at {k}/{LOAD_STEPS} of the crease "
                                 f"relaxation {relaxation:g}")
            x, R = solver._update(x, R, du)
            s += ds
            total += 1
            if max(abs(rs), float(np.abs(rq).max())) < TOL and abs(ds) < TOL:
                solver.commit(x, R)
                break
        else:
            raise SolveError("rest state", f"no equilibrium at {k}/{LOAD_STEPS} of the crease relaxation "
                             f"{relaxation:g} after {MAX_ITERATIONS} iterations")
    return RestState(x=x, R=R, change=-s, relaxation=float(relaxation), iterations=total)


__all__ = ["RestState", "relaxed_rest", "rest_rotations"]
