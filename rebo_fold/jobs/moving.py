"""``motion``: the spring compressing, for a 3D view that moves.

Each layer's shape at a stroke comes from the physics shell model's linear
field (``physics.layer.stroke.unit_fields``): vertices at ``rest + s * per_mm``,
valid while the rotations stay small (``shape.max_stroke_mm``); past that the
mechanics has not computed a shape and none is drawn.  The strain-energy
density on each face is the same field's (``s**2`` times the unit value).
The force at a stroke is read off the curve of the model the user picked, to
the solid stack.  With ``stroke`` the job also writes the GLB of the spring
at that stroke, from the same field, so the download is what the view shows.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from ..outputs import JobResult, OutputSet
from . import bounds
from .inputs import Design, spec_warnings

SHAPE_LEVEL = 2           # the shell mesh of the shapes: the fast model's coarser level (seconds, not tens)
VALIDATION = ("shell model verified (an independent OpenSees model agrees within 1 %) but not validated: its "
              "K(45°)/K(25°) is 3.4 through the virtual paper test against the 1.90 measured (docs/physics.md)")
MOTION_UNITS = {"length": "mm", "force": "N", "energy": "mJ (N mm)",
                "energy_density_per_mm2": "mJ/mm^2 of sheet per mm^2 of stroke (times stroke^2 at a stroke)"}


@lru_cache(maxsize=16)
def _fields(design: Design) -> dict[str, Any]:
    from ..stiffness.physics.layer.stroke import unit_fields
    from ..stiffness.physics.model import DEFAULT_MODEL

    return unit_fields(design, DEFAULT_MODEL, level=SHAPE_LEVEL)


def motion(design: Design, *, model: Any = None, stroke: float | None = None, curve_points: int = 101,
           stem: str = "rebo", allow_large: bool = False) -> JobResult[Any]:
    """Per layer: rest vertices, their motion per mm of compression, triangles and the energy density per
    triangle per mm^2 of stroke; the range the shapes are valid for; the force-stroke curve of ``model``
    (default the paper's law) sampled at ``curve_points``; with ``stroke`` (mm) a GLB of that state."""
    import dataclasses

    from ..fold3d import fold as fold_design
    from ..fold3d.double import FoldedDouble
    from ..formats import render
    from ..formats.mesh3d import file_meta
    from ..validate import number, whole
    from .folded import FRAME_NOTE
    from .inputs import stiffness_model
    from .spring import stiffness

    curve_points = whole(curve_points, "curve_points", 2, 2001, example=101)
    shape_model = stiffness_model("physics")
    bounds.PHYSICS_DOFS.check(bounds.physics_dofs(design, dataclasses.replace(shape_model, level=SHAPE_LEVEL)),
                              allow_large)
    curve = stiffness(design, model=model, allow_large=allow_large)
    solid_stroke = float(curve.values.curve.solid_stroke)
    fields = _fields(design)
    max_stroke = min(f.max_stroke for f in fields.values())
    folded = fold_design(design)
    layers = []
    for layer in folded.layers:
        field = fields[layer.part]
        tri = layer.coords3d[layer.triangles]
        area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        face_area = np.bincount(layer.triangle_face, area, len(field.face_energy))
        density = field.face_energy / np.where(face_area > 0, face_area, np.inf)
        kind, _ = layer.face_kinds()
        layers.append({"part": layer.part, "vertices_mm": layer.coords3d.round(4), "per_mm": field.per_mm.round(6),
                       "triangles": layer.triangles, "triangle_kind": kind[layer.triangle_face],
                       "energy_density": density[layer.triangle_face], "force_per_mm_N": field.force_per_mm})
    stroke_mm, force = np.asarray(curve.values.curve.sample(curve_points))
    out = OutputSet("motion")
    state = None
    if stroke is not None:
        stroke = number(stroke, "stroke", 0.0, max_stroke, unit="mm", example=round(max_stroke / 2, 2))
        def at(layer: Any) -> Any:
            return dataclasses.replace(layer, coords3d=fields[layer.part].rest + stroke * fields[layer.part].per_mm)

        shown: Any = (dataclasses.replace(folded, outer=at(folded.outer), inner=at(folded.inner))
                      if isinstance(folded, FoldedDouble) else at(folded))
        name = f"{stem}-stroke{stroke:g}mm.glb"
        out.add(name, render(shown, "glb"), format="glb", profile="mesh", stroke_mm=stroke, **file_meta("glb"))
        state = {"stroke_mm": stroke, "force_N": float(np.interp(stroke, stroke_mm, force)), "file": name}
    shape_range = max_stroke if math.isfinite(max_stroke) else solid_stroke
    report: dict[str, Any] = {
        "units": MOTION_UNITS, "frame": FRAME_NOTE,
        "shape": {"source": f"linear (small-strain) displacement field of the physics shell model, mesh level "
                            f"{SHAPE_LEVEL}", "max_stroke_mm": shape_range,
                  "why_max": "rotations reach 0.1 rad: past it the linear shape is not the spring's, and no "
                             "other shape is drawn", "validation": VALIDATION},
        "solid_stroke_mm": solid_stroke, "rest_length_mm": float(curve.values.curve.rest_length),
        "curve": {"model": curve.report["model"]["name"],
                  "stiffness_N_per_m": float(curve.values.curve.stiffness), "stroke_mm": stroke_mm, "force_N": force},
        "layers": layers, "at_stroke": state,
    }
    return out.result(report, None, spec_warnings(design))
