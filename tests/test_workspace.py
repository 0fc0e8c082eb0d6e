"""Workspace volume (quadrature vs mesh), symmetry, boundary edges and mesh export."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh

from rebo_fold.assembly import kinematics as kin
from rebo_fold.assembly import workspace as ws
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.formats import render as mesh_render

PARAMS = [JugglerParams(), JugglerParams(d=25.0, l_max=100.0, l_min=60.0)]


@pytest.fixture(scope="module")
def mesh32():
    return ws.boundary_mesh(JugglerParams(), 32)


@pytest.mark.parametrize("params", PARAMS)
def test_quadrature_converges(params):
    rows = ws.volume_convergence(params, orders=(1, 2, 3, 4, 6))
    errors = [e for _, _, e in rows]
    assert all(later < earlier for earlier, later in zip(errors, errors[1:]))   # strictly improving
    assert errors[0] > 1e-4 and errors[-1] < 1e-9                              # spectral, not stuck
    assert ws.volume_quadrature(params, 8) == pytest.approx(ws.volume_quadrature(params, 24), rel=1e-12)


@pytest.mark.parametrize("params", PARAMS)
def test_mesh_volume_agrees_and_converges_quadratically(params):
    exact = ws.volume_quadrature(params, 16)
    err = {}
    for n in (8, 16, 32):
        mesh = ws.boundary_mesh(params, n)
        assert mesh.is_watertight and mesh.is_winding_consistent
        err[n] = abs(mesh.volume - exact) / exact
    assert err[32] < 0.005
    assert 3.0 < err[16] / err[32] < 5.0          # O(h²) chordal error


def test_volume_is_not_the_cube_volume():
    # The map shrinks volume: |det J| ≈ r²/(6√3 d²) ≈ 0.47 at the centre for d = 35 mm.
    p = JugglerParams()
    v = ws.volume_quadrature(p)
    centre_det = kin.jacobian_determinant(p, [77.0, 77.0, 77.0])
    assert v == pytest.approx(p.stroke ** 3 * centre_det, rel=0.02)
    assert v == pytest.approx(4997.945, rel=1e-6)


def test_summary_hull_and_bounds(mesh32):
    s = ws.summarize(JugglerParams(), order=12, mesh_resolution=24)
    assert s.hull_volume > s.volume                     # the workspace is not convex
    assert s.bounds[0, 2] == pytest.approx(66.0) and s.bounds[1, 2] == pytest.approx(88.0)
    assert s.mesh_relative_difference < 0.005
    d = s.as_dict()
    assert d["units"]["volume"] == "mm^3" and d["volume_mm3"] == pytest.approx(s.volume)


def test_threefold_symmetry_but_not_sixfold(mesh32):
    p = JugglerParams()
    pts = mesh32.vertices
    for angle in (120.0, 240.0):
        lengths = kin.position_to_lengths(p, kin.rotate_z(pts, angle), check=False)
        assert np.min(kin.length_margin(p, lengths)) > -1e-9     # rotated boundary stays in the workspace
    lengths = kin.position_to_lengths(p, kin.rotate_z(pts, 60.0), check=False)
    assert np.min(kin.length_margin(p, lengths)) < -1.0          # 60° is not a symmetry
    mirrored = kin.position_to_lengths(p, pts * [1, -1, 1], check=False)
    assert np.min(kin.length_margin(p, mirrored)) > -1e-9        # y → −y is
    lo, hi = mesh32.bounds
    assert hi[0] != pytest.approx(-lo[0], abs=0.5)               # x extent is lopsided
    assert hi[1] == pytest.approx(-lo[1], abs=1e-9)


def test_sector_volumes_equal():
    # A tensor Gauss-Legendre grid is invariant under permuting the legs, so if a cyclic
    # permutation is a 120° rotation the three 120° sectors carry exactly equal volume.
    p = JugglerParams()
    x, w = np.polynomial.legendre.leggauss(30)
    nodes = p.l_min + 0.5 * p.stroke * (x + 1)
    l = np.stack(np.meshgrid(nodes, nodes, nodes, indexing="ij"), -1).reshape(-1, 3)
    weight = np.einsum("i,j,k->ijk", w, w, w).ravel() * kin.jacobian_determinant(p, l)
    pts = kin.lengths_to_position(p, l)
    az = np.degrees(np.arctan2(pts[:, 1], pts[:, 0])) % 360
    sector = ((az - 10.0) % 360 // 120).astype(int)      # edges at 10°, 130°, 250°: no ties
    on_axis = np.hypot(pts[:, 0], pts[:, 1]) < 1e-9           # the l1 = l2 = l3 nodes belong to no sector
    vols = np.array([weight[(sector == k) & ~on_axis].sum() for k in range(3)])
    assert vols.min() > 0
    assert np.max(vols) / np.min(vols) - 1 < 1e-9


def test_boundary_edges_are_the_twelve_cube_edges():
    p = JugglerParams()
    edges = ws.boundary_edges(p, n=20)
    assert len(edges) == 12
    corners = set()
    for e in edges:
        l = e["lengths"]
        varying = [k for k in range(3) if np.ptp(l[:, k]) > 0]
        assert varying == [e["moving"] - 1]
        assert l[0, e["moving"] - 1] == p.l_min and l[-1, e["moving"] - 1] == p.l_max
        assert np.allclose(kin.lengths_to_position(p, l), e["points"])
        corners.update(tuple(np.round(e["points"][i], 9)) for i in (0, -1))
    assert len(corners) == 8


def test_stl_and_glb_export_round_trip(mesh32):
    stl = trimesh.load(io.BytesIO(mesh_render(mesh32, "stl")), file_type="stl")
    assert stl.is_watertight
    assert stl.volume == pytest.approx(mesh32.volume, rel=1e-5)
    scene = trimesh.load(io.BytesIO(mesh_render(mesh32, "glb")), file_type="glb")
    glb = scene.to_geometry() if hasattr(scene, "to_geometry") else scene.dump(concatenate=True)
    lo, hi = glb.bounds
    # metres, +Y up: the mm z range [66, 88] becomes y in [0.066, 0.088]; mm y becomes −z
    assert lo[1] == pytest.approx(0.066, abs=1e-6) and hi[1] == pytest.approx(0.088, abs=1e-6)
    assert lo[2] == pytest.approx(-mesh32.bounds[1, 1] * 1e-3, abs=1e-6)
    assert glb.volume == pytest.approx(mesh32.volume * 1e-9, rel=1e-4)
    with pytest.raises(ValueError):
        mesh_render(mesh32, "xyz")
