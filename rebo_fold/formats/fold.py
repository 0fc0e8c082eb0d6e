"""FOLD 1.1 JSON: the crease pattern, and the folded state when there is one.

Given a ``CreasePattern`` this writes the flat frame (``creasePattern``, mm).
Given an object with ``.pattern`` and ``.coords3d`` (a folded REBO) it adds
a ``file_frames`` entry of class ``foldedForm`` with the 3D coordinates and
the same topology.  Extra data sits under the ``rebo:`` namespace; a per-edge
field is named with the element prefix (``edges_rebo:class``), because FOLD
tools renumber every ``edges_...`` array when they edit edges, and only those.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from ..pattern.layout import PRINTED_SIDE_NOTE, CreasePattern
from ..tolerances import TOL
from ..version import __version__

EDGE_CLASS_KEY = "edges_rebo:class"
OLD_EDGE_CLASS_KEY = "rebo:edges_class"      # rebo_fold 0.1.0 files: read, never written


def edge_classes(data: dict[str, Any]) -> list[str] | None:
    """The crease class of every edge of a FOLD dict we wrote (either key), or None."""
    classes = data.get(EDGE_CLASS_KEY, data.get(OLD_EDGE_CLASS_KEY))
    return None if classes is None else list(classes)


def _coords(a: np.ndarray) -> list[list[float]]:
    return np.round(np.asarray(a, dtype=float), TOL.precision).tolist()


def _topology(pat: CreasePattern) -> dict[str, Any]:
    return {
        "edges_vertices": pat.edges_vertices.tolist(),
        "edges_assignment": pat.edges_assignment.tolist(),
        "edges_foldAngle": np.round(pat.edges_foldAngle, TOL.precision).tolist(),
        "faces_vertices": [list(f) for f in pat.faces_vertices],
    }


def fold_dict(obj: Any, frame_title: str | None = None) -> dict[str, Any]:
    pat: CreasePattern = obj.pattern if hasattr(obj, "coords3d") else obj
    data: dict[str, Any] = {
        "file_spec": 1.1,
        "file_creator": f"rebo_fold {__version__}",
        "file_title": "REBO crease pattern",
        "file_description": f"{pat.spec.describe()}. Units: mm, degrees. {PRINTED_SIDE_NOTE}.",
        "file_classes": ["singleModel"],
        "frame_title": "crease pattern",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D"],
        "frame_unit": "mm",
        "vertices_coords": _coords(pat.vertices_coords),
        **_topology(pat),
        EDGE_CLASS_KEY: pat.class_names().tolist(),
        "rebo:printed_side": pat.printed_side,
        "rebo:spec": pat.spec.to_dict(),
    }
    if hasattr(obj, "coords3d"):
        data["file_frames"] = [{
            "frame_title": frame_title or "folded rest state",
            "frame_classes": ["foldedForm"],
            "frame_attributes": ["3D"],
            "frame_parent": 0,
            "frame_inherit": True,
            "frame_unit": "mm",
            "vertices_coords": _coords(obj.coords3d),
            **_topology(pat),
        }]
    return data


def render_fold(obj: Any, frame_title: str | None = None, **_: Any) -> bytes:
    """FOLD JSON bytes of a crease pattern or a folded REBO (``frame_title`` names its 3D frame, e.g. a
    compressed state)."""
    return (json.dumps(fold_dict(obj, frame_title), separators=(",", ":"), allow_nan=False) + "\n").encode()
