"""Proof that the pattern is right: the flat layout folds isometrically onto the
exact rest state, built independently from the frustum geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.pattern.layout import CLASSES, build_pattern, face_normals
from rebo_fold.pattern.rest_state import rest_state
from rebo_fold.pattern.spec import ReboSpec


def _lowest_feasible_beta(n: int, tuck: float) -> float:
    for tenth in range(10, 900):
        try:
            ReboSpec(n_sides=n, cone_angle=tenth / 10, tuck=tuck, n_layers=3, glue_tab=3)
            return tenth / 10
        except SpecError:
            continue
    raise AssertionError("no feasible beta")


def _grid():
    specs = [ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0)]           # both juggler layers
    for n in (3, 4, 5, 6, 8, 12):
        for tuck in (0.0, 3.0):
            lo = _lowest_feasible_beta(n, tuck)
            for beta in np.linspace(lo, 60, 4):
                specs.append(ReboSpec(n_sides=n, cone_angle=float(beta), tuck=tuck, n_layers=3, glue_tab=3))
    return specs


GRID = _grid()


def face_diagonals(pat):
    return np.array([(f[0], f[2]) for f in pat.faces_vertices if len(f) == 4]
                    + [(f[1], f[3]) for f in pat.faces_vertices if len(f) == 4])


def max_strain(pat) -> float:
    x2, x3 = pat.vertices_coords, pat.rest_coords()
    pairs = np.vstack([pat.edges_vertices, face_diagonals(pat)])
    flat = np.linalg.norm(x2[pairs[:, 1]] - x2[pairs[:, 0]], axis=1)
    folded = np.linalg.norm(x3[pairs[:, 1]] - x3[pairs[:, 0]], axis=1)
    return float(np.max(np.abs(folded - flat) / flat))


@pytest.mark.parametrize("spec", GRID, ids=lambda s: f"n{s.n_sides}-b{s.cone_angle:.1f}-t{s.tuck:g}-A{s.base_side:g}")
def test_exact_rule_is_an_isometry_with_planar_faces(spec):
    pat = build_pattern(spec)
    assert max_strain(pat) < 1e-9
    x3 = pat.rest_coords()
    normals = face_normals(x3, pat.faces_vertices)
    for f, nrm in zip(pat.faces_vertices, normals):
        p = x3[list(f)]
        size = np.ptp(p, axis=0).max()
        assert np.abs((p - p[0]) @ nrm).max() < 1e-9 * size


@pytest.mark.parametrize("beta", [25, 30, 35, 40, 45])
def test_paper_rule_is_not_an_isometry(beta):
    # the paper's specimens (a = 20, b = 6, n = 6): the paper's theta strains the
    # sheet by 1.25 % (25 deg) to 2.5 % (45 deg), worst on the short waist crease
    exact = build_pattern(ReboSpec.from_paper(20, 6, cone_angle=beta))
    paper = build_pattern(ReboSpec.from_paper(20, 6, cone_angle=beta, theta_rule="paper"))
    assert max_strain(exact) < 1e-12
    assert 0.01 < max_strain(paper) < 0.03


def test_rest_state_does_not_read_flat_coordinates():
    spec = ReboSpec()
    pat = build_pattern(spec)
    x3 = rest_state(spec, pat.vertices_rows, pat.vertices_slots)
    assert np.allclose(x3, pat.rest_coords())
    assert np.ptp(x3[:, 2]) == pytest.approx(spec.geometry.rest_length)
    # layer boundaries lie on the larger polygon's circumcircle (Y slots)
    boundary_corners = (pat.vertices_rows % 2 == 0) & (pat.vertices_slots % 2 == 1) & (pat.vertices_slots < 13)
    r = np.hypot(x3[boundary_corners, 0], x3[boundary_corners, 1])
    assert np.allclose(r, spec.geometry.circumradius)


def test_printed_side_is_outside():
    pat = build_pattern(ReboSpec())
    x3 = pat.rest_coords()
    normals = face_normals(x3, pat.faces_vertices)
    centres = np.array([x3[list(f)].mean(axis=0) for f in pat.faces_vertices])
    radial = centres[:, :2] / np.linalg.norm(centres[:, :2], axis=1, keepdims=True)
    panels = np.array([len(f) == 4 for f in pat.faces_vertices])
    outward = np.einsum("ij,ij->i", normals[:, :2], radial)
    # every panel and fin ply faces out or is folded flat against its neighbour: most face out
    assert (outward[panels] > 0).mean() > 0.45


def test_fold_assignment_matches_the_published_unit_cell():
    # the group's public tubular-origami code, tuck 0: mountain = layer boundaries, vertical creases, short waist;
    # valley = long waist and the diagonals (printed side outside)
    pat = build_pattern(ReboSpec(tuck=0, cone_angle=35))
    names, assign = pat.class_names(), pat.edges_assignment
    expected = {"layer": "M", "fin_fold": "M", "waist_short": "M", "waist_long": "V", "diagonal": "V",
                "outline": "B"}
    for cls, letter in expected.items():
        assert set(assign[names == cls]) == {letter}, cls
    angles = pat.fold_angles_by_class()
    assert angles["layer"] == [pytest.approx(-(180 - 2 * 35))]
    assert angles["waist_long"] == [pytest.approx(180 - 2 * 35)]
    assert angles["fin_fold"] == [-180.0]


def test_tuck_fin_plies_fold_opposite_to_the_panel():
    pat = build_pattern(ReboSpec(tuck=5))
    angles = pat.fold_angles_by_class()
    assert angles["layer_fin"] == [pytest.approx(-angles["layer"][0])]


def test_crease_counts_sheet_size_and_topology():
    spec = ReboSpec()
    n, L = spec.n_sides, spec.n_layers
    pat = build_pattern(spec)
    count = {c: int((pat.class_names() == c).sum()) for c in CLASSES}
    assert count["diagonal"] == 2 * n * L
    assert count["fin_fold"] == 2 * (n - 1) * L
    assert count["tab_hinge"] == 2 * L
    assert count["layer"] == n * (L - 1) and count["layer_fin"] == n * (L - 1)
    assert count["waist_long"] == n * L and count["waist_short"] == n * L
    assert pat.width == pytest.approx(spec.geometry.sheet_width)
    assert pat.height == pytest.approx(spec.geometry.sheet_height)
    v, e, f = len(pat.vertices_coords), len(pat.edges_vertices), len(pat.faces_vertices)
    assert v - e + f == 1                                 # one disk
    assert len(pat.outline()) == int(pat.mask("outline").sum())


def test_faces_are_counter_clockwise_and_diagonals_drawn_at_alpha():
    spec = ReboSpec(cone_angle=30)
    pat = build_pattern(spec)
    xy = pat.vertices_coords
    for f in pat.faces_vertices:
        p = xy[list(f)]
        area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        assert area > 0
    d = pat.edges_vertices[pat.mask("diagonal")]
    vec = xy[d[:, 1]] - xy[d[:, 0]]
    angle = np.degrees(np.arctan2(np.abs(vec[:, 1]), np.abs(vec[:, 0])))
    assert np.allclose(angle, math.degrees(spec.geometry.alpha))
