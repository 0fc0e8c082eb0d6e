"""`rebo fold` and `rebo preview`: files, manifest, refusals, lazy imports."""

from __future__ import annotations

import json
import subprocess
import sys

import trimesh
from typer.testing import CliRunner

from rebo_fold.cli import app

runner = CliRunner()
SMALL = ["--sides", "5", "--layers", "2", "--cone-angle", "45", "--base-side", "20", "--tuck", "3",
         "--glue-tab", "4"]


def test_fold_juggler_writes_every_part_and_manifest(tmp_path):
    out = tmp_path / "build"
    result = runner.invoke(app, ["fold", "--preset", "juggler", "--format", "stl,glb,fold", "--no-preview",
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    manifest = json.loads((out / "manifest.json").read_text())
    files = {f["path"]: f for f in manifest["files"]}
    for name in ("juggler-outer.stl", "juggler-inner-solid.stl", "juggler-assembly.glb",
                 "juggler-assembly-solid.stl", "juggler-outer-folded.fold"):
        assert name in files and (out / name).is_file()
    assert files["juggler-assembly.glb"]["units"] == "m"
    assert manifest["measurements"]["assembly"]["rest_length_mm"] == 80.0
    assert "mass_g" in result.output and "clearance_3d_mm" in result.output
    solid = trimesh.load(out / "juggler-outer-solid.stl")
    assert solid.is_watertight and solid.is_volume
    assert solid.bounds[1, 2] - solid.bounds[0, 2] > 80.0


def test_fold_refuses_to_overwrite_without_force(tmp_path):
    args = ["fold", *SMALL, "--format", "stl", "--no-solid", "--no-preview", "--out", str(tmp_path)]
    assert runner.invoke(app, args).exit_code == 0
    again = runner.invoke(app, args)
    assert again.exit_code == 2
    assert "--force" in again.output
    assert runner.invoke(app, args + ["--force"]).exit_code == 0


def test_fold_single_part_with_caps_and_preview(tmp_path):
    result = runner.invoke(app, ["fold", *SMALL, "--format", "3mf", "--caps", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    profiles = {f["path"]: f["profile"] for f in manifest["files"]}
    assert profiles == {"rebo-single.3mf": "mesh", "rebo-single-solid.3mf": "solid-caps",
                        "rebo-single-folded.png": "preview"}
    assert (tmp_path / "rebo-single-folded.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_one_line_and_exit_2(tmp_path):
    for args in (["fold", "--preset", "juggler", "--part", "middle"],
                 ["fold", "--format", "stl,xyz"],
                 ["fold", "--cone-angle", "5"],
                 ["preview", "--views", "upside-down"]):
        result = runner.invoke(app, args + ["--out", str(tmp_path / "x")])
        assert result.exit_code == 2, (args, result.output)
        assert result.output.strip().splitlines()[-1].startswith("rebo: error:")
    assert not (tmp_path / "x").exists()


def test_preview_of_a_double_and_of_one_layer(tmp_path):
    result = runner.invoke(app, ["preview", "--preset", "juggler", "--views", "isometric,sections",
                                 "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "juggler-assembly-folded.png").is_file()
    result = runner.invoke(app, ["preview", "--preset", "juggler", "--part", "inner", "--views", "side",
                                 "--out", str(tmp_path), "--force"])      # the manifest is replaced
    assert result.exit_code == 0, result.output
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["files"][0]["part"] == "inner"


def test_help_does_not_load_heavy_libraries():
    code = ("import sys, rebo_fold.cli; heavy = [m for m in ('trimesh', 'manifold3d', 'matplotlib', 'scipy') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
