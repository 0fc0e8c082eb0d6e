"""Folded 3D REBO: rest-state meshes, nested double layers, printable solids.

``fold(design)`` is the entry point.  For a ``ReboSpec`` it returns a
``FoldedRebo`` (one layer), for a ``DoubleSpec`` a ``FoldedDouble`` (both
layers, checked in 3D to nest).  Either holds its ``trimesh.Trimesh`` as
``.mesh`` (mm, z = tube axis), lists its layers in ``.layers``, thickens into
a printable solid with ``solidify(folded.layers)`` and reports its numbers
with ``measurements(folded, solid)``.  A ``FoldedRebo`` also carries
``.pattern`` and ``.coords3d``, which the FOLD exporter writes as the folded
frame.  trimesh and manifold3d load only when a mesh or solid is asked for.
"""

from __future__ import annotations

from ..pattern.double import DoubleSpec
from ..pattern.spec import ReboSpec
from .double import FoldedDouble, fold_double, fold_pair
from .measure import measurements
from .mesh import FoldedRebo, check_self_contacts, fold_layer
from .solid import CapOptions, Solid, solidify

Folded = FoldedRebo | FoldedDouble


def fold(design: ReboSpec | DoubleSpec, part: str = "single") -> Folded:
    """The folded rest state of a single or double-layer design."""
    if isinstance(design, DoubleSpec):
        return fold_double(design)
    return fold_layer(design, part)


__all__ = [
    "CapOptions",
    "Folded",
    "FoldedDouble",
    "FoldedRebo",
    "Solid",
    "check_self_contacts",
    "fold",
    "fold_double",
    "fold_layer",
    "fold_pair",
    "measurements",
    "solidify",
]
