"""Mounting tabs: a new pattern whose outline stays one loop, whose tabs hang along the
axis at the rest state, and which every exporter draws unchanged."""

from __future__ import annotations

import io
import json
import math

import ezdxf
import numpy as np
import pytest
from shapely.geometry import Polygon

from rebo_fold.errors import SpecError
from rebo_fold.fold3d.mesh import triangulate
from rebo_fold.formats import render
from rebo_fold.pattern.layout import build_pattern, face_normals
from rebo_fold.pattern.mount_tabs import MountTabs, add_mount_tabs, tab_hinges
from rebo_fold.pattern.spec import ReboSpec

SPECS = [ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0), ReboSpec(n_sides=4, cone_angle=55, tuck=2),
         ReboSpec(n_layers=1, cone_angle=35)]
CASES = [(s, c) for s in SPECS for c in (1, 3, s.n_sides) if c <= s.n_sides]


def loop_area(pat) -> float:
    return Polygon(pat.vertices_coords[pat.outline()]).area


@pytest.mark.parametrize("spec,count", CASES, ids=lambda v: getattr(v, "describe", lambda: str(v))())
def test_tabs_keep_one_closed_outline_and_fold_isometrically(spec, count):
    base = build_pattern(spec)
    tabs = MountTabs(count=count, width=min(10.0, spec.base_side - 1.0), length=6.0)
    pat = add_mount_tabs(base, tabs=tabs)
    n_tabs = 2 * len(tabs.panels(spec.n_sides))
    assert pat is not base and len(base.vertices_coords) + 4 * n_tabs == len(pat.vertices_coords)
    # one closed, simple loop, grown by exactly the tabs' area
    loop = pat.outline()
    assert len(loop) == len(base.outline()) + 4 * n_tabs and len(set(loop.tolist())) == len(loop)
    ring = Polygon(pat.vertices_coords[loop])
    assert ring.is_valid and ring.exterior.is_ccw
    assert loop_area(pat) == pytest.approx(loop_area(base) + n_tabs * tabs.width * tabs.length, rel=1e-12)
    # no duplicate edges, faces counter-clockwise and tiling the sheet
    keys = {tuple(sorted(e)) for e in pat.edges_vertices.tolist()}
    assert len(keys) == len(pat.edges_vertices)
    flat = np.column_stack([pat.vertices_coords, np.zeros(len(pat.vertices_coords))])
    assert (face_normals(flat, pat.faces_vertices)[:, 2] > 0).all()
    assert sum(Polygon(pat.vertices_coords[list(f)]).area for f in pat.faces_vertices) == pytest.approx(ring.area)
    # a fan from each face's first vertex (what meshes use) has no zero-area triangle
    tris, _ = triangulate(pat.faces_vertices)
    p = pat.vertices_coords[tris]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    assert (0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) > 1e-6).all()
    # the rest state keeps every edge length: the tabs are rigid flaps
    rest = pat.rest_coords()
    np.testing.assert_allclose(pat.edge_lengths(rest), pat.edge_lengths(), rtol=1e-9)
    # the REBO's own vertices and fold angles are untouched
    own = pat.vertices_rows >= 0
    np.testing.assert_allclose(rest[own], base.rest_coords())
    assert {k: v for k, v in pat.fold_angles_by_class().items() if k != "mount_hinge"} == base.fold_angles_by_class()


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.describe())
def test_tabs_hang_along_the_axis_and_hinges_fold_90_minus_beta(spec):
    pat = add_mount_tabs(build_pattern(spec), count=min(3, spec.n_sides), width=spec.base_side / 2, length=7.0)
    angles = pat.edges_foldAngle[pat.mask("mount_hinge")]
    assert len(angles) == 2 * len(MountTabs(count=min(3, spec.n_sides)).panels(spec.n_sides))
    # the panel leaves the end at beta from the plate; the tab goes straight along the axis
    np.testing.assert_allclose(angles, -(90.0 - spec.cone_angle), atol=1e-9)
    assert set(pat.edges_assignment[pat.mask("mount_hinge")]) == {"M"}
    rest = pat.rest_coords()
    extra = rest[pat.vertices_rows < 0]
    length = spec.geometry.rest_length
    z = np.round(extra[:, 2], 9)
    assert set(z) == {0.0, -7.0, length, length + 7.0}
    for h in tab_hinges(pat):
        # hinge on the polygon side of its panel: at the apothem, centred on the face normal
        psi = 2 * math.pi * h.panel / spec.n_sides
        np.testing.assert_allclose(h.centre[:2], spec.geometry.apothem * np.array([math.cos(psi), math.sin(psi)]),
                                   atol=1e-9)
        assert h.width == pytest.approx(spec.base_side / 2)
        assert abs(h.direction[2]) < 1e-12


def test_exporters_draw_the_tabbed_pattern():
    spec = ReboSpec()
    pat = add_mount_tabs(build_pattern(spec), count=3, width=10, length=8)
    doc = ezdxf.read(io.StringIO(render(pat, "dxf").decode()))
    assert not doc.audit().has_errors and doc.header["$INSUNITS"] == 4
    cuts = [e for e in doc.modelspace() if e.dxf.layer == "CUT"]
    assert len(cuts) == 1 and cuts[0].closed and cuts[0] is list(doc.modelspace())[-1]
    outline = Polygon([p[:2] for p in cuts[0].get_points()])
    assert outline.area == pytest.approx(loop_area(pat), rel=1e-6)
    # the hinges are mountain scores of their own length, 10 mm each
    fold = json.loads(render(pat, "fold"))
    classes = fold["edges_rebo:class"]
    hinge = [i for i, c in enumerate(classes) if c == "mount_hinge"]
    assert len(hinge) == 6 and all(fold["edges_assignment"][i] == "M" for i in hinge)
    assert all(fold["edges_foldAngle"][i] == pytest.approx(-45.0) for i in hinge)
    assert fold["edges_assignment"].count("B") == int(pat.mask("outline").sum())
    svg = render(pat, "svg").decode()
    assert svg.count("<path") + svg.count("<line") > 10
    assert render(pat, "png")[:4] == b"\x89PNG"


@pytest.mark.parametrize("kwargs,parameter", [
    (dict(width=25.0), "tabs.width"), (dict(width=19.8), "tabs.width"), (dict(count=7), "tabs.count"),
    (dict(count=0), "tabs.count"), (dict(length=-1.0), "tabs.length"), (dict(length=0.1), "tabs.length"),
    (dict(count=2.5), "tabs.count"), (dict(first_panel=-1), "tabs.first_panel"),
])
def test_infeasible_tabs_are_refused(kwargs, parameter):
    with pytest.raises(SpecError) as err:
        add_mount_tabs(build_pattern(ReboSpec()), **kwargs)
    assert err.value.parameter == parameter and err.value.feasible


def test_tabs_never_sit_on_the_fins_or_the_glue_tab():
    spec = ReboSpec(tuck=5)
    pat = add_mount_tabs(build_pattern(spec), count=6, width=spec.base_side - 1, length=5)
    hinge = pat.edges_vertices[pat.mask("mount_hinge")]
    x = pat.vertices_coords[hinge][:, :, 0]
    w, fin = spec.geometry.column_width, spec.geometry.fin
    k = np.floor((x.mean(axis=1) - fin) / w)
    lo, hi = k * w + 2 * fin, (k + 1) * w        # the panel's polygon side in the flat sheet
    assert (x.min(axis=1) > lo).all() and (x.max(axis=1) < hi).all()
    assert x.max() < spec.n_sides * w + fin      # left of the glue tab
