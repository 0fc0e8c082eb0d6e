"""Printable solids: watertight, one body, the sheet's volume, end caps, measurements."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh
from fold3d_grid import SIDES, grid, label, make

from rebo_fold.fold3d import CapOptions, fold, measurements, solidify
from rebo_fold.fold3d.measure import AREAL_DENSITY_G_M2, PAPER_DOUBLE_REBO_MASS_G
from rebo_fold.fold3d.solid import ply_levels, sheet_solid
from rebo_fold.fold3d.thicken import face_planes
from rebo_fold.formats import render
from rebo_fold.pattern.presets import preset

THIN = 0.05     # mm: a thin sheet, where even the flattest cones lose little


@pytest.fixture(scope="module")
def juggler():
    return fold(preset("juggler"))


def _check(solid):
    mesh = solid.mesh
    assert mesh.is_watertight
    assert mesh.is_volume
    assert mesh.volume == pytest.approx(solid.volume, rel=1e-4)     # export clean-up moves < 1e-4 mm
    # what a slicer sees: float32 STL, vertices merged by position
    back = trimesh.load(io.BytesIO(render(solid, "stl")), file_type="stl")
    assert back.is_watertight and back.is_volume
    return mesh


@pytest.mark.parametrize("spec", grid(), ids=label)
def test_solid_is_one_watertight_body_no_bigger_than_the_sheet(spec):
    solid = solidify(fold(spec).layers)
    _check(solid)
    assert solid.bodies == 1
    # stacked plies overlap only by a sliver, so material is never counted twice
    assert solid.volume <= 1.002 * solid.expected_volume
    # the fins creep out by what the ply joints take, up to MAX_CREEP; near-flat cones (faces
    # of a layer almost on each other) need more than that and lose most, see docs/fold3d.md
    floor = 0.9 if spec.cone_angle >= 20.0 else 0.6
    assert solid.volume > floor * solid.expected_volume
    if spec.cone_angle >= 25.0:
        assert solid.volume == pytest.approx(solid.expected_volume, rel=0.02)


MODERATE = [s for s in grid(thickness=THIN) if s.cone_angle >= 25.0]


@pytest.mark.parametrize("spec", MODERATE, ids=label)
def test_thin_sheet_volume_within_one_percent(spec):
    solid = solidify(fold(spec).layers)
    assert solid.volume == pytest.approx(solid.expected_volume, rel=0.01)


def _joint_share(folded, field):
    """Mid-surface the ply-level joints take (or still miss), as a share of area x t."""
    return sum(getattr(fp, field) for fp in face_planes(folded)) / folded.sheet_area


@pytest.mark.parametrize("n", SIDES[1:4])
def test_corner_take_is_o_t_squared_and_the_fins_put_it_back(n):
    # where plies of different levels meet, the shifted mid-planes cross inside the corner:
    # O(t^2) per mm of diagonal, so O(t) relative to the sheet
    taken = []
    for t in (0.2, 0.05):
        folded = fold(make(n, 45.0, 4.0, thickness=t))
        taken.append(_joint_share(folded, "taken"))
        assert _joint_share(folded, "missing") == pytest.approx(0.0, abs=1e-6)
        # ... and the free fins creep out by as much, so the sheet keeps its volume
        solid = solidify(folded.layers)
        assert solid.volume == pytest.approx(solid.expected_volume, rel=2e-3)
    assert taken[1] < taken[0]
    assert 2.5 < taken[0] / taken[1] < 5.5


def test_fin_plies_are_stacked_not_merged(juggler_outer):
    f = fold(juggler_outer)
    levels = ply_levels(f)
    kinds, numbers = f.face_kinds()
    assert set(levels[kinds == "panel"]) == {0}
    assert set(levels[kinds == "tab"]) == {1}
    assert set(levels[(kinds == "fin") & (numbers == 0)]) == {2}
    solid = solidify([f])
    # merging the double plies would lose the inner fin plies' whole area
    flat = f.pattern.vertices_coords[f.triangles]
    d1, d2 = flat[:, 1] - flat[:, 0], flat[:, 2] - flat[:, 0]
    area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    fin_share = area[kinds[f.triangle_face] == "fin"].sum() / area.sum()
    assert fin_share > 0.1
    assert solid.volume > (1.0 - fin_share / 3) * solid.expected_volume


def test_juggler_solids(juggler):
    for layer in juggler.layers:
        solid = solidify([layer])
        _check(solid)
        assert solid.bodies == 1
        # the paper's 0.2 mm sheet: within 2 % of area x t (the target) ...
        assert solid.volume == pytest.approx(solid.expected_volume, rel=0.02)
        # ... and what is left out is what the capped creep could not put back
        deficit = 1.0 - solid.volume / solid.expected_volume
        assert deficit == pytest.approx(_joint_share(layer, "missing"), abs=2e-3)
    outer = solidify([juggler.outer])
    assert outer.volume == pytest.approx(outer.expected_volume, rel=2e-3)     # nothing capped
    assembly = solidify(juggler.layers)
    _check(assembly)
    assert assembly.bodies == 2            # two separate tubes, nothing touching
    # the inner layer's crept fins stay clear of the outer layer (MAX_CREEP sees to that)
    outer_sheet, inner_sheet = sheet_solid(juggler.outer), sheet_solid(juggler.inner)
    assert (outer_sheet ^ inner_sheet).volume() == pytest.approx(0.0, abs=1e-9)
    assert outer_sheet.min_gap(inner_sheet, 1.0) > 0.05


def test_caps_make_one_benchable_body(juggler):
    plain = solidify(juggler.layers)
    capped = solidify(juggler.layers, caps=True, cap_options=CapOptions(thickness=2.0))
    mesh = _check(capped)
    assert capped.bodies == 1              # the plates join the two tubes
    assert capped.volume > plain.volume
    length = juggler.outer.spec.geometry.rest_length
    assert mesh.bounds[0, 2] == pytest.approx(-2.0, abs=1e-6)
    assert mesh.bounds[1, 2] == pytest.approx(length + 2.0, abs=1e-6)


def test_measurements_of_the_juggler(juggler):
    solid = solidify(juggler.layers)
    m = measurements(juggler, solid)
    assert m["rest_length_mm"] == pytest.approx(80.0)
    assert m["outer_diameter_mm"] > m["inner_diameter_mm"] > 0
    assert m["outer_diameter_mm"] == pytest.approx(2 * juggler.outer.spec.geometry.outer_radius + 0.2, rel=1e-9)
    assert m["sheet_area_mm2"] == pytest.approx(juggler.outer.sheet_area + juggler.inner.sheet_area)
    assert m["mass_g"] == pytest.approx(m["sheet_area_mm2"] * 1e-6 * AREAL_DENSITY_G_M2)
    # the sheet alone is lighter than the paper's 16 g (tape and mounting tabs are not counted)
    assert 0.4 * PAPER_DOUBLE_REBO_MASS_G < m["mass_g"] < PAPER_DOUBLE_REBO_MASS_G
    assert m["solid_volume_mm3"] == pytest.approx(solid.volume)
    # the solid's fins creep out past the rest state's tips (0.8 mm for the juggler)
    assert 0 < m["solid_outer_diameter_mm"] - m["outer_diameter_mm"] < 2.0
    assert m["clearance_3d_mm"] >= m["clearance_bound_mm"] - 1e-9
    single = measurements(juggler.outer)
    assert "solid_volume_mm3" not in single and single["part"] == "outer"


def test_one_design_gives_one_solid_run_after_run(juggler):
    """The same design must give the same file bytes (the server's download is the CLI's file); manifold3d
    3.0 unioned the slabs in a thread-dependent order, so its meshes differed from run to run."""
    from rebo_fold.fold3d import solid as solid_module

    stls = set()
    for _ in range(4):
        solid_module._SHEETS.clear()                 # build every sheet again, not from the per-layer cache
        stls.add(render(solidify(juggler.layers), "stl"))
    assert len(stls) == 1
