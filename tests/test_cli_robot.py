"""`rebo robot` end to end: every part in the manifest, a preview with three springs
where the plates' holes are, and one-line refusals with exit code 2."""

from __future__ import annotations

import io
import json
import math

import ezdxf
import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from rebo_fold.cli import app

runner = CliRunner()
PARTS = {"spring-outer", "spring-inner", "top-plate", "bottom-plate", "pulley", "bom", "assembly"}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("robot") / "build"
    res = runner.invoke(app, ["robot", "--out", str(out), "--plate-radius", "38", "--pulley-radius", "12"])
    assert res.exit_code == 0, res.output
    return out, json.loads((out / "manifest.json").read_text())


def test_manifest_names_every_part(built):
    out, manifest = built
    assert {f["part"] for f in manifest["files"]} == PARTS
    formats = {(f["part"], f["format"]) for f in manifest["files"]}
    assert {("top-plate", "dxf"), ("bottom-plate", "svg"), ("pulley", "stl"), ("pulley", "3mf"),
            ("assembly", "glb"), ("assembly", "png"), ("bom", "md"), ("bom", "json"),
            ("spring-outer", "fold")} <= formats
    for f in manifest["files"]:
        assert (out / f["path"]).stat().st_size > 500
    assert manifest["units"]["length"] == "mm"
    assert manifest["robot"]["params"]["d"] == 38 and manifest["robot"]["params"]["pulley_radius"] == 12
    assert all(c["ok"] for c in manifest["checks"])
    s = manifest["stroke"]
    assert s["l_min_mm"] == pytest.approx(s["l_max_mm"] - (s["torque_limit_Nm"] / 0.012) / 1035 * 1e3)


def test_preview_has_three_springs_over_the_plate_holes(built):
    out, manifest = built
    scene = trimesh.load(out / "assembly.glb", file_type="glb", force="scene")
    names = set(scene.geometry)
    for leg in (1, 2, 3):
        assert {f"spring-{leg}-outer", f"spring-{leg}-inner", f"pulley-{leg}", f"tendon-{leg}"} <= names
    assert {"top-plate", "bottom-plate"} <= names
    # the GLB is in metres with +Y up: (x, y, z)_mm -> (x, z, -y) / 1000
    dxf = ezdxf.read(io.StringIO((out / "bottom-plate.dxf").read_text()))
    origin = np.array(next(f for f in manifest["files"] if f["path"] == "bottom-plate.dxf")["plate_centre_mm"])
    holes = [np.array([c.dxf.center.x, c.dxf.center.y]) - origin
             for c in dxf.modelspace().query("CIRCLE") if c.dxf.radius == pytest.approx(1.25)]
    assert len(holes) == 3
    for leg in (1, 2, 3):
        node = scene.graph[f"spring-{leg}-outer"][0]
        geom = scene.geometry[f"spring-{leg}-outer"]
        v = trimesh.transform_points(geom.vertices, node)
        lo, hi = v.min(axis=0), v.max(axis=0)
        centre_mm = np.array([(lo[0] + hi[0]) / 2, -(lo[2] + hi[2]) / 2]) * 1e3
        height_mm = (hi[1] - lo[1]) * 1e3
        a = math.radians(120 * (leg - 1))
        axis = 38 * np.array([math.cos(a), math.sin(a)])
        # the layer boundary at z = 0: its six polygon corners sit on the circumradius round the
        # axis, nothing of the sheet beyond the fin tips (outer radius)
        ring = v[np.abs(v[:, 1] - lo[1] - 0.008) < 1e-7]     # z = 0 (tabs hang 8 mm below)
        dist = np.linalg.norm(np.column_stack([ring[:, 0], -ring[:, 2]]) * 1e3 - axis, axis=1)
        assert (np.abs(dist - 20.0) < 1e-3).sum() >= 6        # a = 20 mm hexagon: circumradius 20
        assert dist.max() <= 21.3601 + 1e-3
        assert min(np.linalg.norm(h - axis) for h in holes) < 1e-6
        assert height_mm == pytest.approx(80 + 2 * 8)            # spring plus a tab at each end
        assert np.linalg.norm(centre_mm - axis) < 25
    png = (out / "assembly.png").read_bytes()
    assert png[:4] == b"\x89PNG"


def test_spec_file_and_flags(tmp_path):
    spec = tmp_path / "robot.toml"
    spec.write_text("[robot.plate]\nthickness = 4\n[robot.tabs]\nwidth = 8\nlength = 9\n[robot.motor]\nholes = 2\n")
    out = tmp_path / "o"
    res = runner.invoke(app, ["robot", "--spec", str(spec), "--out", str(out), "--no-preview",
                              "--sensor-diameter", "15"])
    assert res.exit_code == 0, res.output
    manifest = json.loads((out / "manifest.json").read_text())
    r = manifest["robot"]
    assert r["plate"]["thickness"] == 4 and r["tabs"]["width"] == 8 and r["motor"]["holes"] == 2
    assert r["sensor"]["diameter"] == 15
    assert "assembly" not in {f["part"] for f in manifest["files"]}
    dxf = ezdxf.read(io.StringIO((out / "bottom-plate.dxf").read_text()))
    motor = [c for c in dxf.modelspace().query("CIRCLE") if c.dxf.radius == pytest.approx(1.7)]
    assert len(motor) == 6


@pytest.mark.parametrize("args", [
    ["--plate-radius", "20"], ["--tab-width", "30"], ["--motor-holes", "3"], ["--pulley-radius", "2"],
    ["--plate-thickness", "-3"], ["--motor-torque", "-1"], ["--spec", "missing.toml"], ["--motor-offset", "15"],
    ["--sensor-diameter", "40"],
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args):
    out = tmp_path / "x"
    res = runner.invoke(app, ["robot", "--out", str(out), "--no-preview", *args])
    assert res.exit_code == 2, (args, res.output)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rebo: error:"), res.stderr
    assert not out.exists() or not any(out.iterdir())


def test_existing_files_need_force(tmp_path):
    args = ["robot", "--out", str(tmp_path), "--no-preview"]
    assert runner.invoke(app, args).exit_code == 0
    res = runner.invoke(app, args)
    assert res.exit_code == 2 and "--force" in res.stderr
    assert runner.invoke(app, args + ["--force"]).exit_code == 0
