"""3D exports re-read: geometry, units and axes of STL/3MF/OBJ/PLY/GLB, FOLD's folded frame, previews."""

from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
import trimesh
from fold3d_grid import make

from rebo_fold.fold3d import fold, solidify
from rebo_fold.formats import REGISTRY, export, render
from rebo_fold.formats.mesh3d import GLB_SCALE, MESH_FORMATS
from rebo_fold.jobs import fold as fold_job
from rebo_fold.pattern.presets import preset

NS3MF = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"


@pytest.fixture(scope="module")
def juggler():
    return fold(preset("juggler"))


@pytest.fixture(scope="module")
def small():
    return fold(make(5, 45.0, 3.0))


def _load(data: bytes, fmt: str) -> trimesh.Trimesh:
    loaded = trimesh.load(io.BytesIO(data), file_type=fmt, process=False)
    if isinstance(loaded, trimesh.Scene):
        return loaded.to_geometry()
    return loaded


def _same_bounds(a, b, tol=1e-5):
    np.testing.assert_allclose(a.bounds, b.bounds, atol=tol)


def test_registry_has_the_3d_formats():
    for fmt in MESH_FORMATS:
        assert REGISTRY[fmt][0] == "rebo_fold.formats.mesh3d"
    assert REGISTRY["png3d"][0] == "rebo_fold.formats.fold_preview"


@pytest.mark.parametrize("fmt", ["stl", "obj", "ply"])
def test_mm_formats_reread_at_true_size(small, fmt):
    data = render(small, fmt)
    mesh = _load(data, fmt)
    _same_bounds(mesh, small.mesh)
    assert mesh.area == pytest.approx(small.mesh.area, rel=1e-6)
    assert b"units: mm" in data[:200]


def test_3mf_declares_millimetres_and_rereads(juggler):
    pytest.importorskip("lxml")      # trimesh's 3MF reader needs it; the writer does not
    data = render(juggler, "3mf")
    scene = trimesh.load(io.BytesIO(data), file_type="3mf")
    assert scene.units == "millimeter"
    assert set(scene.geometry) == {"outer", "inner"}
    _same_bounds(scene.to_geometry(), juggler.mesh)


def test_3mf_package_is_valid_without_trimesh(small):
    data = render(small, "3mf")
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        assert {"[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"} <= set(z.namelist())
        root = ET.fromstring(z.read("3D/3dmodel.model"))
    assert root.get("unit") == "millimeter"
    verts = root.findall(f".//{NS3MF}vertex")
    tris = root.findall(f".//{NS3MF}triangle")
    assert len(verts) == len(small.mesh.vertices) and len(tris) == len(small.mesh.faces)
    z = np.array([float(v.get("z")) for v in verts])
    assert z.max() == pytest.approx(small.spec.geometry.rest_length, abs=1e-6)


def test_glb_is_metres_and_y_up(juggler):
    data = render(juggler, "glb")
    scene = trimesh.load(io.BytesIO(data), file_type="glb")
    assert set(scene.geometry) == {"outer", "inner"}
    mesh = scene.to_geometry()
    length_m = juggler.outer.spec.geometry.rest_length * GLB_SCALE
    assert mesh.bounds[0, 1] == pytest.approx(0.0, abs=1e-9)
    assert mesh.bounds[1, 1] == pytest.approx(length_m, rel=1e-6)          # the tube axis is +Y
    np.testing.assert_allclose(mesh.bounds[:, 0], juggler.mesh.bounds[:, 0] * GLB_SCALE, atol=1e-9)
    # (x, y, z) -> (x, z, -y): the model's +y ends up along -z
    np.testing.assert_allclose(mesh.bounds[:, 2], -juggler.mesh.bounds[::-1, 1] * GLB_SCALE, atol=1e-9)


@pytest.mark.parametrize("fmt", ["stl", "3mf", "ply", "glb"])
def test_solid_exports_stay_watertight(small, fmt):
    if fmt == "3mf":
        pytest.importorskip("lxml")
    solid = solidify(small.layers)
    mesh = _load(render(solid, fmt), fmt)
    if fmt == "glb":
        mesh.apply_scale(1.0 / GLB_SCALE)
    mesh.merge_vertices()
    assert mesh.is_watertight and mesh.is_volume
    assert mesh.volume == pytest.approx(solid.volume, rel=1e-4)


def test_fold_file_carries_the_folded_frame(small):
    data = json.loads(render(small, "fold"))
    pat = small.pattern
    assert data["frame_unit"] == "mm"
    frame = data["file_frames"][0]
    assert frame["frame_classes"] == ["foldedForm"]
    assert frame["edges_vertices"] == pat.edges_vertices.tolist()
    assert frame["faces_vertices"] == [list(f) for f in pat.faces_vertices]
    assert frame["edges_vertices"] == data["edges_vertices"]
    coords = np.array(frame["vertices_coords"])
    assert coords.shape == (len(pat.vertices_coords), 3)
    np.testing.assert_allclose(coords, small.coords3d, atol=1e-6)
    # the folded frame is isometric to the flat one
    flat = np.array(data["vertices_coords"])
    e = np.array(frame["edges_vertices"])
    np.testing.assert_allclose(np.linalg.norm(coords[e[:, 0]] - coords[e[:, 1]], axis=1),
                               np.linalg.norm(flat[e[:, 0]] - flat[e[:, 1]], axis=1), rtol=1e-5)


def test_preview_png_shows_several_views(juggler):
    from PIL import Image

    data = render(juggler, "png3d", views=("isometric", "cut-away", "sections"), dpi=60)
    image = Image.open(io.BytesIO(data))
    assert image.format == "PNG"
    assert image.width > 2.0 * image.height           # three panels side by side
    colours = np.asarray(image.convert("RGB")).reshape(-1, 3)
    # both layers' face colours appear (outer salmon, inner blue)
    assert (colours[:, 0] > colours[:, 2] + 40).any() and (colours[:, 2] > colours[:, 0] + 40).any()
    with pytest.raises(ValueError):
        render(juggler, "png3d", views=("nowhere",))


def test_export_by_suffix(tmp_path, small):
    path = export(small, tmp_path / "x.stl")
    _same_bounds(trimesh.load(path), small.mesh)


def test_fold_job_manifest_entries(juggler):
    result = fold_job(preset("juggler"), formats=("stl", "glb", "fold"), preview=False, stem="juggler")
    report = result.report["measurements"]
    names = {f.path: f.meta for f in result.files}
    assert set(report) == {"outer", "inner", "assembly"}
    assert {"juggler-outer.stl", "juggler-outer-solid.stl", "juggler-outer-folded.fold",
            "juggler-assembly.glb", "juggler-assembly-solid.glb"} <= set(names)
    assert "juggler-assembly-folded.fold" not in names       # one FOLD file holds one crease pattern
    assert names["juggler-outer.glb"]["units"] == "m" and names["juggler-outer.glb"]["up"] == "+Y"
    assert names["juggler-outer.stl"]["units"] == "mm"
    assert names["juggler-outer-solid.stl"]["profile"] == "solid"
    assert names["juggler-assembly.stl"]["spec"]["outer"]["cone_angle"] == 45.0
