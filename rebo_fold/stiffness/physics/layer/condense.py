"""Small-strain K of an n-layer spring from one condensed layer: every layer is the same mesh.

The layers of a REBO are one mesh translated by the layer height (checked
node for node below), so the whole spring's stiffness is built from one
layer's:

1. the layer's interior is condensed onto its two boundary rings once
   (one sparse Cholesky factorisation, a solve with the rings' DOFs as
   right-hand sides): ``S`` over [bottom ring B, top ring T];
2. the crease springs that join layer k's top ring to layer k+1's bottom
   ring are added and T is eliminated: ``S'`` over [B_k, B_k+1];
3. layers are chained by doubling -- two chains share their middle ring,
   which is eliminated (dense) -- so n layers cost about log2(n) dense
   eliminations of one ring, and the last layer ends on its top ring;
4. the rig (bottom ring held, top ring on the rigid plate) acts on the
   chain's two end rings only.

The displacement field is recovered by running the chain backwards (the
interiors in one multi-column solve with the same factorisation), which
gives the energy split and the plate twist.  The result equals the direct
sparse solve of the whole mesh to round-off (``tests/test_physics_speed.py``).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ....fe.linear import Factor, SolveError
from ....pattern.spec import ReboSpec
from ..sheets.sheet import Sheet
from .assemble import Rig, System
from .mesh import build_mesh


def _dofs(nodes: np.ndarray) -> np.ndarray:
    return (6 * np.asarray(nodes)[:, None] + np.arange(6)).ravel()


def _eliminate(K: np.ndarray, keep: np.ndarray, drop: np.ndarray) -> tuple[np.ndarray, tuple]:
    """Schur complement of K onto ``keep`` (dense) and what recovers the dropped DOFs from the kept."""
    kd = K[np.ix_(keep, drop)]
    c = sla.cho_factor(K[np.ix_(drop, drop)], lower=False, check_finite=False)
    x = sla.cho_solve(c, kd.T, check_finite=False)
    S = K[np.ix_(keep, keep)] - kd @ x
    return 0.5 * (S + S.T), (c, kd)


def _recover(step: tuple, u_keep: np.ndarray) -> np.ndarray:
    c, kd = step
    return -sla.cho_solve(c, kd.T @ u_keep, check_finite=False)


@dataclass(eq=False)
class Layer:
    """One layer condensed onto its rings, and the springs linking it to the next layer."""

    spec: ReboSpec
    level: int
    sheet: Sheet
    seam: bool = True
    unit: System = field(init=False)
    pair: System = field(init=False)          # the two-layer system: its link springs and their energy

    def __post_init__(self) -> None:
        one = self.spec.replace(n_layers=1)
        self.unit = System(build_mesh(one, self.level, seam=self.seam), self.sheet)
        self.pair = System(build_mesh(self.spec.replace(n_layers=2), self.level, seam=self.seam), self.sheet)
        m1, m2 = self.unit.mesh, self.pair.mesh
        n1 = m1.n_nodes
        shifted = m1.xyz + [0.0, 0.0, self.spec.layer_height]
        if (m2.n_nodes != 2 * n1 or np.abs(m2.xyz[:n1] - m1.xyz).max() > 1e-9
                or np.abs(m2.xyz[n1:] - shifted).max() > 1e-9):
            raise SolveError("condensation", "the layers are not one mesh translated by the layer height")
        self.n1 = n1
        self.B, self.T = m1.ring(0), m1.ring(2)
        # link springs: pairs of the two-layer mesh that join layer 0 to layer 1
        self.link = (self.pair.pa < n1) != (self.pair.pb < n1)
        self._condense()

    def _condense(self) -> None:
        K = self.unit.full_stiffness().tocsr()
        ring = np.zeros(self.n1, dtype=bool)
        ring[self.B] = ring[self.T] = True
        self.interior = np.flatnonzero(~ring)
        bd = np.concatenate([_dofs(self.B), _dofs(self.T)])
        idof = _dofs(self.interior)
        Kii = K[idof][:, idof]
        self.K_ib = K[idof][:, bd].tocsc()
        self.factor = Factor(Kii.tocsc())
        X = self.factor.solve(self.K_ib.toarray())
        if not np.all(np.isfinite(X)):
            raise SolveError("condensation", "the layer's interior is singular")
        S = K[bd][:, bd].toarray() - self.K_ib.T @ X
        self.S = 0.5 * (S + S.T)                                 # over [B, T]
        # the link block over [T (this layer), B (next layer)]: the two-layer spring matrix, in its numbering
        blocks, dofs = self.pair.crease_blocks()
        sel = self.link
        L = sp.coo_matrix((blocks[sel].ravel(), (np.repeat(dofs[sel], 12, 1).ravel(),
                                                 np.tile(dofs[sel], (1, 12)).ravel())),
                          shape=(6 * 2 * self.n1,) * 2).tocsr()
        td, bd_next = _dofs(self.T), _dofs(self.B + self.n1)
        both = np.concatenate([td, bd_next])
        self.L = L[both][:, both].toarray()
        nb, nt = 6 * len(self.B), 6 * len(self.T)
        # S' over [B, B_next]: the layer, its link, T eliminated
        big = np.zeros((2 * nb + nt, 2 * nb + nt))
        big[: nb + nt, : nb + nt] = self.S
        big[nb:, nb:] += self.L
        self.nb, self.nt = nb, nt
        keep = np.r_[0:nb, nb + nt: 2 * nb + nt]
        self.S_link, self.t_step = _eliminate(big, keep, np.arange(nb, nb + nt))

    # -- a chain of layers: S over its two end rings, and how to recover the rings inside -------------
    def chain(self, n: int) -> Chain:
        """``n`` layers ending on the top ring of the last (the spring itself)."""
        if n == 1:
            return Chain(self.S, (), self)
        links = self._links(n - 1)
        return links.then(Chain(self.S, (), self))

    def _links(self, n: int) -> Chain:
        """``n`` linked layers, from the first one's bottom ring to the next one's bottom ring (doubling)."""
        unit = Chain(self.S_link, ("link",), self)
        out: Chain | None = None
        power = unit
        while n:
            if n & 1:
                out = power if out is None else out.then(power)
            n >>= 1
            if n:
                power = power.then(power)
        assert out is not None
        return out


@dataclass(eq=False)
class Chain:
    """A chain's condensed matrix over [first ring, last ring] and the tree that recovers its inside."""

    S: np.ndarray
    parts: tuple                 # ("link",) a linked layer, () a plain last layer, (a, b, step) two chains
    layer: Layer

    def then(self, other: Chain) -> Chain:
        nb = self.layer.nb
        na, nz = self.S.shape[0] - nb, other.S.shape[0] - nb       # end DOFs: a's first, other's last
        n = na + nb + nz
        K = np.zeros((n, n))
        K[: na + nb, : na + nb] += self.S
        K[na:, na:] += other.S
        keep = np.r_[0:na, na + nb: n]
        S, step = _eliminate(K, keep, np.arange(na, na + nb))
        return Chain(S, (self, other, step), self.layer)

    def rings(self, u_first: np.ndarray, u_last: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """(bottom ring, top ring) DOF values of every layer of the chain, bottom first."""
        if self.parts == ("link",):            # a linked layer: its T ring from its own B and the next B
            lay = self.layer
            u_t = _recover(lay.t_step, np.concatenate([u_first, u_last]))
            return [(u_first, u_t)]
        if self.parts == ():
            return [(u_first, u_last)]
        a, b, step = self.parts
        u_mid = _recover(step, np.concatenate([u_first, u_last]))
        return a.rings(u_first, u_mid) + b.rings(u_mid, u_last)


@dataclass(frozen=True)
class CondensedResult:
    stiffness: float            # N/m
    energy: dict                # N mm at unit stroke, as System.energy_split
    twist_per_mm: float
    dofs: int
    nodes: int
    elements: int
    backend: str


def condensed_stiffness(spec: ReboSpec, level: int, sheet: Sheet, rig: Rig = Rig(), seam: bool = True,
                        layer: Layer | None = None) -> CondensedResult:
    """Axial K (N/m) of ``spec``'s n layers from one condensed layer (see module doc)."""
    lay = layer or Layer(spec, level, sheet, seam)
    n = spec.n_layers
    chain = lay.chain(n)
    S = chain.S                                              # over [B_0, T_top]
    nb, nt = lay.nb, len(lay.T)
    size = nb + 6 * nt
    xyz_top = lay.unit.mesh.xyz[lay.T]
    # the rig on the two end rings: held, prescribed by the plate (stroke, twist) or free (pinned rotations)
    clamped = rig.ends == "clamped"
    free = np.zeros(0, dtype=int)
    if not clamped:
        rot = np.array([3, 4, 5])
        free = np.concatenate([(6 * np.arange(len(lay.B))[:, None] + rot).ravel(),
                               nb + (6 * np.arange(nt)[:, None] + rot).ravel()])
    t = np.zeros(size)
    t[nb + 6 * np.arange(nt) + 2] = 1.0                       # unit stroke (+z) of the top ring
    A = np.zeros((size, len(free) + (rig.twist == "free")))
    A[free, np.arange(len(free))] = 1.0
    if rig.twist == "free":
        A[nb + 6 * np.arange(nt), -1] = -xyz_top[:, 1]
        A[nb + 6 * np.arange(nt) + 1, -1] = xyz_top[:, 0]
        if clamped:
            A[nb + 6 * np.arange(nt) + 5, -1] = 1.0
    q = -np.linalg.solve(A.T @ S @ A, A.T @ (S @ t)) if A.shape[1] else np.zeros(0)
    u_ends = t + A @ q
    reaction = float(t @ S @ u_ends)
    if not reaction > 0 or not math.isfinite(reaction):
        raise SolveError("condensed solve", f"non-positive axial reaction {reaction:.3g} N/mm")
    twist = float(q[-1]) if rig.twist == "free" else 0.0
    energy = _energy(lay, chain, n, u_ends[:nb], u_ends[nb:])
    n_fixed = len(lay.B) * (6 if clamped else 3) + nt * (6 if clamped else 3)
    dofs = 6 * n * lay.n1 - n_fixed + (1 if rig.twist == "free" else 0)
    return CondensedResult(stiffness=reaction * 1000.0, energy=energy, twist_per_mm=twist, dofs=dofs,
                           nodes=n * lay.n1, elements=n * lay.unit.mesh.n_elements, backend=lay.factor.backend)


def _energy(lay: Layer, chain: Chain, n: int, u_bottom: np.ndarray, u_top: np.ndarray) -> dict[str, float]:
    """The energy split of the whole spring from its rings: each layer's interior recovered in one
    multi-column solve, then the layers' and the links' energies added."""
    rings = chain.rings(u_bottom, u_top)
    ub = np.column_stack([np.concatenate([b, t]) for b, t in rings])
    ui = -lay.factor.solve(lay.K_ib @ ub)
    if ui.ndim == 1:
        ui = ui[:, None]
    total: dict[str, float] = defaultdict(float)
    fields = []
    for k in range(n):
        u = np.zeros((lay.n1, 6))
        u[lay.B] = rings[k][0].reshape(-1, 6)
        u[lay.T] = rings[k][1].reshape(-1, 6)
        u[lay.interior] = ui[:, k].reshape(-1, 6)
        fields.append(u)
        for key, v in lay.unit.energy_of(u).items():
            total[key] += v
    for k in range(n - 1):                                  # the springs between layer k and k + 1
        for key, v in lay.pair.energy_of(np.vstack([fields[k], fields[k + 1]]), pairs=lay.link,
                                         elements=False).items():
            total[key] += v
    return dict(total)
