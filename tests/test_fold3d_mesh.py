"""Rest-state meshes: isometry, planarity, index correspondence, self-contact, double-layer nesting."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from fold3d_grid import grid, label, make

from rebo_fold.errors import SpecError
from rebo_fold.fold3d import FoldedDouble, FoldedRebo, check_self_contacts, fold, fold_pair
from rebo_fold.fold3d.contact import crossings, mesh_clearance, self_contacts
from rebo_fold.fold3d.double import contact_gap
from rebo_fold.fold3d.mesh import intended_ply_pairs, strain_note
from rebo_fold.pattern.double import DoubleSpec, clearance, clearance_profile
from rebo_fold.pattern.layout import CLASSES, fold_angles
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.tolerances import TOL

GRID = grid()


@pytest.fixture(scope="module")
def juggler() -> FoldedDouble:
    return fold(preset("juggler"))


@pytest.mark.parametrize("spec", GRID, ids=label)
def test_exact_fold_is_isometric_and_planar(spec):
    f = fold(spec)
    assert f.max_strain <= TOL.isometry
    assert f.max_planarity <= TOL.planarity
    assert f.is_isometric
    # the triangulated surface has the flat sheet's area
    assert f.mesh.area == pytest.approx(f.sheet_area, rel=1e-9)


@pytest.mark.parametrize("spec", GRID, ids=label)
def test_mesh_keeps_pattern_indices(spec):
    f = fold(spec)
    pat = f.pattern
    assert isinstance(f.mesh, trimesh.Trimesh)
    assert len(f.mesh.vertices) == len(pat.vertices_coords)          # nothing merged or dropped
    np.testing.assert_array_equal(f.mesh.vertices, pat.rest_coords())
    # every triangle belongs to its pattern face and uses only that face's vertices
    for tri, face in zip(f.triangles.tolist(), f.triangle_face.tolist()):
        assert set(tri) <= set(pat.faces_vertices[face])
    counts = np.bincount(f.triangle_face, minlength=len(pat.faces_vertices))
    np.testing.assert_array_equal(counts, [len(face) - 2 for face in pat.faces_vertices])
    # the mesh reproduces the pattern's rest fold angles
    np.testing.assert_allclose(fold_angles(pat, f.coords3d), pat.edges_foldAngle, atol=1e-6)


@pytest.mark.parametrize("spec", GRID, ids=label)
def test_one_tube_never_crosses_itself(spec):
    f = fold(spec)
    report = check_self_contacts(f)
    assert report.pairs_checked > 0
    assert len(report.crossings) == 0
    assert len(report.unintended_plies) == 0
    # the fins and the tab really are double plies lying on their panels
    assert report.intended_plies > 0


def test_coincident_plies_are_found_not_ignored(juggler_outer):
    f = fold(juggler_outer)
    strict = self_contacts(f.coords3d[f.triangles], lambda i, j: np.zeros(len(i), dtype=bool))
    relaxed = check_self_contacts(f)
    assert len(strict.unintended_plies) == relaxed.intended_plies > 0
    kinds, _ = f.face_kinds()
    faces = f.triangle_face[strict.unintended_plies]
    pair_kinds = {tuple(sorted(k)) for k in kinds[faces].tolist()}
    assert pair_kinds == {("fin", "panel"), ("panel", "tab"), ("fin", "tab")}
    assert intended_ply_pairs(f, strict.unintended_plies[:, 0], strict.unintended_plies[:, 1]).all()


def test_a_pushed_vertex_is_reported_as_a_crossing(juggler_inner):
    f = fold(juggler_inner)
    coords = f.coords3d.copy()
    # drag one waist corner through the axis to the far side of the tube
    waist_corner = np.flatnonzero((f.pattern.vertices_rows == 3) & (f.pattern.vertices_slots == 3))[0]
    coords[waist_corner, :2] *= -1.5
    broken = FoldedRebo(spec=f.spec, pattern=f.pattern, coords3d=coords, triangles=f.triangles,
                        triangle_face=f.triangle_face)
    assert len(check_self_contacts(broken).crossings) > 0


def test_crossing_test_tells_touching_from_crossing():
    base = np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]]], dtype=float)
    through = np.array([[[0.5, 0.5, -1], [0.5, 0.5, 1], [1.5, 1.5, 0]]], dtype=float)   # pierces
    touching = np.array([[[0.5, 0.5, 0], [0.5, 0.5, 1], [1.5, 0.2, 1]]], dtype=float)   # rests on it
    assert crossings(base, through)[0].all()
    assert not crossings(base, touching)[0].any()


def test_paper_rule_reports_its_strain():
    spec = make(6, 35.0, 4.0, theta_rule="paper")
    f = fold(spec)
    assert 0.005 < f.max_strain < 0.03          # docs/pattern.md: the paper's rule strains 0.9-2.5 %
    assert not f.is_isometric
    assert f.max_planarity <= TOL.planarity      # the 3D state is the exact frustum: planar faces
    assert "%" in strain_note(f) and "paper" in strain_note(f)
    assert strain_note(fold(spec.replace(theta_rule="exact"))).startswith("exact")


@pytest.mark.parametrize("part", ["outer", "inner"])
def test_juggler_layers_fold_isometrically(juggler, part):
    layer = getattr(juggler, part)
    assert layer.part == part
    assert layer.is_isometric
    assert check_self_contacts(layer).ok


def test_juggler_layers_nest_in_3d(juggler):
    gap = juggler.clearance3d
    assert not gap.crosses
    assert gap.distance >= contact_gap(juggler.outer.spec, juggler.inner.spec)
    # pattern.double's clearance bounds the true gap from below and the horizontal gap from
    # above; here the closest approach is an inner corner against an outer face tilted at 45 deg,
    # where the bound is exact
    bound = clearance(juggler.outer.spec, juggler.inner.spec)
    horizontal = min(clearance_profile(juggler.outer.spec, juggler.inner.spec).values())
    assert juggler.clearance_bound == pytest.approx(bound)
    assert bound - 1e-9 <= gap.distance <= horizontal + 1e-9
    assert gap.distance == pytest.approx(horizontal * math.sin(math.radians(45.0)), rel=1e-6)
    assert gap.distance == pytest.approx(bound, rel=1e-6)
    # no vertex of one sheet is closer to the other's vertices than the reported gap
    a, b = juggler.outer.coords3d, juggler.inner.coords3d
    nearest = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2).min()
    assert nearest >= gap.distance - 1e-9


def test_juggler_assembly_mesh_holds_both_layers(juggler):
    assert len(juggler.mesh.faces) == len(juggler.outer.triangles) + len(juggler.inner.triangles)
    assert [layer.part for layer in juggler.layers] == ["outer", "inner"]


def test_non_nesting_pair_is_refused_with_fixes():
    outer = ReboSpec(cone_angle=45, base_side=20, tuck=5)
    inner = ReboSpec(cone_angle=25, base_side=20, tuck=0)
    with pytest.raises(SpecError) as err:
        DoubleSpec(outer=outer, inner=inner)
    assert "try" in str(err.value)
    with pytest.raises(SpecError) as err3d:
        fold_pair(outer, inner)
    assert err3d.value.parameter == "inner"
    assert "collides" in str(err3d.value) and "base_side" in str(err3d.value.feasible)


def test_true_gap_lies_between_the_bound_and_the_horizontal_gap():
    # sloped faces: the horizontal gap (0.433 mm) overstates the true one (0.327 mm), which
    # pattern.double's bound (0.217 mm) does not; DoubleSpec refuses the pair, fold_pair
    # still folds it because the thick sheets do not overlap
    outer = ReboSpec(cone_angle=30, base_side=20, tuck=0, n_layers=2, glue_tab=3)
    inner = ReboSpec(cone_angle=30, base_side=14.5, tuck=0, n_layers=2, glue_tab=3)
    with pytest.raises(SpecError):
        DoubleSpec(outer=outer, inner=inner)
    folded = fold_pair(outer, inner)
    horizontal = min(clearance_profile(outer, inner).values())
    assert folded.clearance_bound < folded.clearance3d.distance < 0.8 * horizontal
    assert contact_gap(outer, inner) < folded.clearance3d.distance


def test_mesh_clearance_of_separate_sheets():
    tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], dtype=float)
    above = tri + np.array([0.2, 0.2, 0.7])
    gap = mesh_clearance(tri, above, search=2.0)
    assert gap.distance == pytest.approx(0.7)
    assert not gap.crosses


def test_crease_classes_all_present_in_mesh(juggler):
    present = {CLASSES[c] for c in np.unique(juggler.outer.pattern.edges_class)}
    assert {"diagonal", "fin_fold", "layer", "waist_long"} <= present


@pytest.mark.parametrize("n_sides", [3, 6, 12])
def test_widest_accepted_tuck_still_has_no_overlapping_fins(n_sides):
    # the spec's tuck bound (tuck <= base_side) is a size limit: fins never overlap at rest
    folded = fold(ReboSpec(n_sides=n_sides, tuck=20, base_side=20, cone_angle=60, n_layers=2, glue_tab=3))
    contact = check_self_contacts(folded)
    assert len(contact.crossings) == 0 and len(contact.unintended_plies) == 0
