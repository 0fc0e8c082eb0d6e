"""Which plies of a REBO layer may touch: each half-layer against the half-layers above and below it.

The rule given to ``fe.contact.PenaltyContact``: a half-layer's nodes are tested
against the faces of its two neighbours, except the nodes that are closer to a
neighbour at rest than ``EXCLUDE`` thicknesses or half an element (along their
shared crease): that closeness is the fold itself, whose rounded crease keeps
the plies apart there.  The penalty's modulus is the compacted stack's of
``stiffness.curve`` (the modulus its stack model gives the solid).
"""

from __future__ import annotations

import numpy as np

from ....fe.contact import PenaltyContact, distance_at_rest
from ...curve import STACK_MODULUS_MPA
from .mesh import ShellMesh

EXCLUDE = 3.0          # thicknesses: nodes this close to a neighbour at rest are on its crease


def neighbour_plies(mesh: ShellMesh, thickness: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """(nodes, faces) of every half-layer against each neighbour half-layer (see module doc)."""
    # a node's band is its face's band (ring nodes belong to the face that owns them)
    per_band = 2 * mesh.spec.n_sides + 1
    node_band = mesh.node_face // per_band
    tri_band = mesh.tri_face // per_band
    n_bands = 2 * mesh.spec.n_layers
    out = []
    for b in range(n_bands):
        nodes = np.flatnonzero(node_band == b)
        for nb in (b - 1, b + 1):
            if 0 <= nb < n_bands:
                faces = np.flatnonzero(tri_band == nb)
                keep = distance_at_rest(mesh.xyz, mesh.tri, nodes, faces) > max(EXCLUDE * thickness,
                                                                                0.5 * mesh.row_height)
                out.append((nodes[keep], faces))
    return out


def ply_contact(mesh: ShellMesh, thickness: float, modulus_MPa: float = STACK_MODULUS_MPA) -> PenaltyContact:
    """Penalty contact between the neighbouring half-layers of one layer mesh."""
    return PenaltyContact(mesh.xyz, mesh.tri, thickness, modulus_MPa, neighbour_plies(mesh, thickness))
