"""Serialise the workspace solid: STL in mm (z up), GLB in metres with +Y up.

STL has no units, so millimetres by convention; glTF is defined in metres
with +Y up, so the GLB is scaled by 1/1000 and rotated −90° about x
(``(x, y, z) → (x, z, −y)``, right-handed, volume preserved).
"""

from __future__ import annotations

import numpy as np

Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 1.0, 0.0],
                         [0.0, -1.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 1.0]])

FORMATS = ("stl", "glb")


def mesh_bytes(mesh, fmt: str) -> bytes:
    """The mesh (mm, z up) as ``stl`` (binary, mm) or ``glb`` (m, +Y up) bytes."""
    fmt = fmt.lower().lstrip(".")
    if fmt == "stl":
        return mesh.export(file_type="stl")
    if fmt == "glb":
        solid = mesh.copy()
        solid.apply_scale(1e-3)
        solid.apply_transform(Z_UP_TO_Y_UP)
        return solid.export(file_type="glb")
    raise ValueError(f"unknown mesh format {fmt!r}; use one of {', '.join(FORMATS)}")
