"""The spring compressing for a 3D view (jobs.motion, /api/motion): shapes from the mechanics, not invented."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh
from fastapi.testclient import TestClient

from rebo_fold import jobs
from rebo_fold.errors import SpecError
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.server import create_app
from rebo_fold.stiffness.physics.layer.stroke import compressed_state, unit_fields
from rebo_fold.stiffness.physics.model import DEFAULT_MODEL

SPEC = ReboSpec(cone_angle=35, n_layers=4)


@pytest.fixture(scope="module")
def moving():
    return jobs.motion(SPEC, stroke=1.5)


def test_the_face_energies_add_up_to_the_work_of_the_unit_stroke():
    field = unit_fields(SPEC, DEFAULT_MODEL, level=2)["single"]
    # at 1 mm the strain energy is F s / 2 = k / 2 (N mm): every triangle and crease counted once
    assert field.face_energy.sum() == pytest.approx(0.5 * field.force_per_mm, rel=1e-9)
    assert (field.face_energy >= 0).all()


def test_the_shape_at_a_stroke_is_the_linear_compressed_state_at_the_shape_level(moving):
    layer = moving.report["layers"][0]
    at = layer["vertices_mm"] + 1.5 * layer["per_mm"]
    assert np.allclose(at, compressed_state(SPEC, 1.5, DEFAULT_MODEL, level=2).coords["single"], atol=1e-3)
    top = at[:, 2].max() - at[:, 2].min()
    rest = layer["vertices_mm"][:, 2].max() - layer["vertices_mm"][:, 2].min()
    assert rest - top == pytest.approx(1.5, abs=1e-3)                # the plate moved 1.5 mm down


def test_the_glb_is_the_shape_the_view_shows(moving):
    glb = moving.file(moving.report["at_stroke"]["file"])
    mesh = trimesh.load(io.BytesIO(glb.data), file_type="glb", force="mesh")
    layer = moving.report["layers"][0]
    shown = layer["vertices_mm"] + 1.5 * layer["per_mm"]
    # glTF is in metres with y up: the spring's axis z is the file's y
    in_file = 1000 * mesh.vertices[:, [0, 2, 1]] * [1, -1, 1]
    assert len(in_file) == len(shown)
    assert np.allclose(np.sort(in_file, axis=0), np.sort(shown, axis=0), atol=2e-3)


def test_the_force_is_read_off_the_chosen_models_curve(moving):
    curve = jobs.stiffness(SPEC).values.curve
    assert moving.report["at_stroke"]["force_N"] == pytest.approx(float(curve.force(1.5)), rel=1e-3)
    assert moving.report["curve"]["stroke_mm"][-1] >= moving.report["solid_stroke_mm"]     # force up to solid
    shape = moving.report["shape"]
    assert 0 < shape["max_stroke_mm"] < moving.report["solid_stroke_mm"]
    assert "linear" in shape["source"] and "not validated" in shape["validation"]


def test_no_shape_past_the_range_the_mechanics_computed(moving):
    limit = moving.report["shape"]["max_stroke_mm"]
    with pytest.raises(SpecError, match=r"stroke: = .* is outside \[0, "):
        jobs.motion(SPEC, stroke=limit + 1)


def test_the_api_serves_the_motion_and_its_glb():
    body = {"cone_angle_deg": 35, "n_layers": 4, "stroke_mm": 1.5}
    with TestClient(create_app(), base_url="http://127.0.0.1") as client:
        reply = client.post("/api/motion", json=body)
        assert reply.status_code == 200, reply.text
        report = reply.json()["report"]
        layer = report["layers"][0]
        assert len(layer["per_mm"]) == len(layer["vertices_mm"]) and len(layer["energy_density"]) == len(
            layer["triangles"])
        glb = client.post(f"/api/motion/files/{report['at_stroke']['file']}", json=body)
        assert glb.status_code == 200 and glb.content[:4] == b"glTF"
        far = client.post("/api/motion", json={**body, "stroke_mm": 500})
        assert far.status_code == 422 and far.json()["field"] == "stroke_mm"
