"""FOLD 1.1 re-read: fields, units, topology and fold-angle signs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rebo_fold.formats import render
from rebo_fold.formats.fold import edge_classes
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.spec import ReboSpec


@pytest.mark.parametrize("spec", [ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0)])
def test_fold_file(spec):
    pat = build_pattern(spec)
    d = json.loads(render(pat, "fold"))
    assert d["file_spec"] == 1.1 and d["file_creator"].startswith("rebo_fold")
    assert d["frame_classes"] == ["creasePattern"] and d["frame_unit"] == "mm"
    v, e = np.array(d["vertices_coords"]), np.array(d["edges_vertices"])
    assert v.shape == (len(pat.vertices_coords), 2) and np.allclose(v, pat.vertices_coords, atol=1e-6)
    assert len(d["edges_assignment"]) == len(e) == len(d["edges_foldAngle"]) == len(d["edges_rebo:class"])
    assign, angle = np.array(d["edges_assignment"]), np.array(d["edges_foldAngle"])
    assert set(assign) == {"B", "M", "V"}
    assert (angle[assign == "V"] > 0).all() and (angle[assign == "M"] < 0).all() and (angle[assign == "B"] == 0).all()
    assert len(d["faces_vertices"]) == len(pat.faces_vertices)
    assert "OUTSIDE" in d["file_description"] and d["rebo:printed_side"] == "outside"
    assert d["rebo:spec"]["cone_angle"] == spec.cone_angle


class _Folded:
    def __init__(self, pat):
        self.pattern, self.coords3d = pat, pat.rest_coords()


def test_fold_file_with_folded_frame_keeps_topology():
    pat = build_pattern(ReboSpec())
    d = json.loads(render(_Folded(pat), "fold"))
    frame = d["file_frames"][0]
    assert frame["frame_classes"] == ["foldedForm"] and frame["frame_parent"] == 0
    assert np.array(frame["vertices_coords"]).shape == (len(pat.vertices_coords), 3)
    assert frame["edges_vertices"] == d["edges_vertices"] and frame["faces_vertices"] == d["faces_vertices"]


def test_edge_classes_are_read_under_the_new_and_the_old_key():
    pat = build_pattern(ReboSpec())
    d = json.loads(render(pat, "fold"))
    assert "rebo:edges_class" not in d
    assert edge_classes(d) == pat.class_names().tolist()
    old = {k if k != "edges_rebo:class" else "rebo:edges_class": v for k, v in d.items()}
    assert edge_classes(old) == pat.class_names().tolist()
    assert edge_classes({"edges_vertices": []}) is None
