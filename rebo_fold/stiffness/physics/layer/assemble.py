"""The REBO layer's linear system: its mesh, its sheet's crease law and the test rig, on ``fe.linear``.

Every mesh node keeps its 6 DOFs; the faces meet only through the crease line
springs of the sheet's crease law (``fe.creases``: zero-length, per unit length times each node's share of
the crease), so nothing is tied by penalty or elimination.  The glue tab's
elements sit on panel 0's own nodes (the mesh merges them).

Unknowns are *reduced* DOFs, ``u_full = T @ u_red``, which carries the rig
exactly: the bottom ring is held (translations; rotations too when the ends
are clamped), the top ring follows one rigid plate -- axial stroke ``delta``
and, when twist is free, a twist ``psi`` about the axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ....errors import SpecError
from ....fe.creases import CreaseLines, frames_between_faces
from ....fe.linear import LinearSystem, Material
from ..sheets.sheet import Sheet
from .mesh import ShellMesh

ENDS = ("clamped", "pinned")


@dataclass(frozen=True)
class Rig:
    """How the test plates hold the spring: ``twist`` "held" or "free"; ``ends`` "clamped" or "pinned"
    (pinned: the end rings may rotate about themselves, as a sheet pressed on a plate)."""

    twist: str = "held"
    ends: str = "clamped"

    def __post_init__(self) -> None:
        if self.twist not in ("held", "free"):
            raise SpecError("twist", f"= {self.twist!r} must be 'held' or 'free'", "twist = held")
        if self.ends not in ENDS:
            raise SpecError("ends", f"= {self.ends!r} must be 'clamped' or 'pinned'", "ends = clamped")

    def describe(self) -> str:
        return (f"bottom ring held, top ring on a rigid plate moved axially; twist {self.twist}; "
                f"end rings {self.ends}")


class System(LinearSystem):
    """The reduced linear system of one REBO layer mesh, sheet and rig (``fe.linear.LinearSystem``)."""

    def __init__(self, mesh: ShellMesh, sheet: Sheet, rig: Rig = Rig()):
        self.mesh, self.sheet, self.rig = mesh, sheet, rig
        m = mesh
        n = m.n_nodes
        # unique crease pairs (the glue tab doubles some: two plies fold there, so their lengths add)
        key = m.pair_a.astype(np.int64) * n + m.pair_b
        _, first, inv = np.unique(key, return_index=True, return_inverse=True)
        pa, pb = m.pair_a[first], m.pair_b[first]
        frame, opening = frames_between_faces(m.xyz, m.tri, m.tri_face, m.node_face, pa, pb, m.pair_axis[first])
        lines = CreaseLines(a=pa, b=pb, frame=frame, length=np.bincount(inv, weights=m.pair_length),
                            fold=m.pair_rho[first], opening=opening, law=sheet.crease_law())
        self.pclass = m.pair_class[first]
        T, drive, twist = self._rig_map()
        super().__init__(m.xyz, m.tri, Material(sheet.E_MPa, sheet.nu, sheet.thickness), lines, T, drive, twist)

    # -- kinematic map -------------------------------------------------------
    def _rig_map(self) -> tuple[sp.csr_matrix, int, int]:
        """T (6N, n_red), the plate's column and the twist's (-1 when held)."""
        m, rig = self.mesh, self.rig
        n = m.n_nodes
        bottom = m.ring(0)
        top = m.ring(2 * m.spec.n_layers)
        fixed = np.zeros((n, 6), dtype=bool)
        fixed[bottom, :3] = True
        on_plate = np.zeros((n, 6), dtype=bool)
        on_plate[top, :3] = True
        if rig.ends == "clamped":
            fixed[bottom, 3:] = True
            on_plate[top, 3:] = True
        free = ~(fixed | on_plate)
        col = np.full((n, 6), -1)
        col[free] = np.arange(int(free.sum()))
        n_free = int(free.sum())
        delta_col = n_free
        psi_col = n_free + 1 if rig.twist == "free" else -1
        n_red = n_free + (2 if rig.twist == "free" else 1)
        rows = [np.flatnonzero(free.ravel())]
        cols = [col[free]]
        vals = [np.ones(n_free)]
        rows.append(6 * top + 2)
        cols.append(np.full(len(top), delta_col))
        vals.append(np.ones(len(top)))
        if psi_col >= 0:
            x, y = m.xyz[top, 0], m.xyz[top, 1]
            rows += [6 * top, 6 * top + 1]
            cols += [np.full(len(top), psi_col)] * 2
            vals += [-y, x]
            if rig.ends == "clamped":
                rows.append(6 * top + 5)
                cols.append(np.full(len(top), psi_col))
                vals.append(np.ones(len(top)))
        r, c, v = (np.concatenate(z) for z in (rows, cols, vals))
        return sp.csr_matrix((v, (r, c)), shape=(6 * n, n_red)), delta_col, psi_col


    # -- energies --------------------------------------------------------------
    def energy_split(self, u_red: np.ndarray) -> dict[str, float]:
        """Strain energy (N mm) by mechanism: membrane (stretching), bending, creases (and the creases by
        mode: fold, opening along chord and bisector, shear along the axis, twist); and by ply kind."""
        return self.energy_of((self.T @ u_red).reshape(-1, 6))

    def energy_per_face(self, u: np.ndarray, n_faces: int) -> np.ndarray:
        """Strain energy (N mm) of ``u`` on each pattern face: its triangles', and half of each crease pair
        it borders (a crease's energy is shared by the two faces it joins)."""
        m = self.mesh
        em, eb, et, er = self.energy_parts(u)
        half = 0.5 * (et.sum(axis=1) + er.sum(axis=1))
        return (np.bincount(m.tri_face, em + eb, n_faces) + np.bincount(m.node_face[self.pa], half, n_faces)
                + np.bincount(m.node_face[self.pb], half, n_faces))

    def energy_of(self, u: np.ndarray, pairs: np.ndarray | None = None, elements: bool = True) -> dict[str, float]:
        """``energy_split`` of a nodal field ``u`` (N, 6); ``pairs`` (a mask) and ``elements`` pick the parts
        counted (a condensed solve adds its layers and the springs that link them)."""
        m = self.mesh
        em, eb, et, er = self.energy_parts(u, elements)
        if pairs is not None:
            et, er = et * pairs[:, None], er * pairs[:, None]
        ec = et.sum(axis=1) + er.sum(axis=1)
        out = {"stretching": float(em.sum()), "bending": float(eb.sum()), "creases": float(ec.sum()),
               "crease_fold": float(er[:, 0].sum()), "crease_opening": float(et[:, 1:].sum()),
               "crease_shear": float(et[:, 0].sum()), "crease_twist": float(er[:, 1:].sum())}
        from .mesh import KINDS
        for i, kind in enumerate(KINDS):
            sel = m.tri_kind == i
            out[f"{kind}_stretching"] = float(em[sel].sum())
            out[f"{kind}_bending"] = float(eb[sel].sum())
        from ....pattern.layout import CLASSES
        for ci in np.unique(self.pclass):
            out[f"crease_{CLASSES[ci]}"] = float(ec[self.pclass == ci].sum())
        return out
