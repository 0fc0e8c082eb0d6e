"""`rebo workspace`, `rebo trajectory`, `rebo juggle`: outputs re-read, bad input → one line + exit 2."""

from __future__ import annotations

import io
import json
import subprocess
import sys

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from rebo_fold.assembly import kinematics as kin
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.cli import app

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def assert_user_error(result, *words):
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rebo: error: ")
    for w in words:
        assert w in lines[0]


def test_workspace_json():
    r = run("workspace", "--json", "--order", "8", "--mesh-resolution", "16")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["units"]["length"] == "mm"
    assert data["volume_mm3"] == pytest.approx(4997.945, rel=1e-6)
    assert abs(data["mesh_volume_mm3"] / data["volume_mm3"] - 1) < 0.005
    assert data["bounding_box_mm"]["min"][2] == pytest.approx(66.0)


def test_workspace_table_changes_with_parameters():
    small = run("workspace", "--d", "50")
    assert small.exit_code == 0
    assert "4998" in run("workspace").stdout and "4998" not in small.stdout


def test_workspace_out_dir_and_force(tmp_path):
    out = tmp_path / "ws"
    r = run("workspace", "--out", out, "--mesh-resolution", "12")
    assert r.exit_code == 0, r.output
    manifest = json.loads((out / "manifest.json").read_text())
    assert {f["path"] for f in manifest["files"]} == {"workspace.png", "workspace.stl", "workspace.glb",
                                                      "boundary_test.csv", "workspace.json"}
    stl = trimesh.load(out / "workspace.stl")
    assert stl.is_watertight and stl.volume == pytest.approx(4997.9, rel=0.005)
    assert (out / "workspace.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    edges = np.loadtxt(out / "boundary_test.csv", delimiter=",", skiprows=1)
    assert len(np.unique(edges[:, 0])) == 12
    # 6-decimal angles may sit 1e-7 mm past a limit on the boundary: still accepted
    assert np.allclose(kin.forward(JugglerParams(), edges[:, 8:11]), edges[:, 5:8], atol=1e-5)
    assert_user_error(run("workspace", "--out", out), "--force")
    assert run("workspace", "--out", out, "--force", "--mesh-resolution", "12").exit_code == 0


def test_workspace_mesh_formats(tmp_path):
    glb = tmp_path / "w.glb"
    assert run("workspace", "--mesh", glb, "--mesh-resolution", "12").exit_code == 0
    scene = trimesh.load(io.BytesIO(glb.read_bytes()), file_type="glb")
    geom = scene.to_geometry() if hasattr(scene, "to_geometry") else scene.dump(concatenate=True)
    assert geom.bounds[1][1] == pytest.approx(0.088, abs=1e-6)          # metres, +Y up
    assert_user_error(run("workspace", "--mesh", tmp_path / "w.obj"), ".stl")


def test_trajectory_circle_csv(tmp_path):
    csv = tmp_path / "circle.csv"
    r = run("trajectory", "circle", "--radius", "7", "--plane", "horizontal", "--csv", csv)
    assert r.exit_code == 0, r.output
    assert "feasible" in r.stdout
    header = csv.read_text().splitlines()[0]
    assert header == "t_s,x_mm,y_mm,z_mm,l1_mm,l2_mm,l3_mm,theta1_deg,theta2_deg,theta3_deg"
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert np.allclose(np.linalg.norm(table[:, 1:4] - [0, 0, 77], axis=1), 7.0, atol=1e-5)
    assert np.allclose(kin.forward(JugglerParams(), table[:, 7:10]), table[:, 1:4], atol=1e-5)
    assert_user_error(run("trajectory", "circle", "--csv", csv), "exists", "--force")
    out = tmp_path / "traj"
    assert run("trajectory", "circle", "--out", out).exit_code == 0
    report = json.loads((out / "report.json").read_text())
    assert report["feasibility"]["feasible"] and report["units"]["angle"] == "deg"
    assert np.loadtxt(out / "commands.csv", delimiter=",", skiprows=1).shape == table.shape


def test_trajectory_vertical_default_radius_and_tracking(tmp_path):
    t = np.linspace(0, 2, 101)
    meas = tmp_path / "measured.csv"
    pts = np.column_stack([6 * np.cos(np.pi * t) + 0.1, 0 * t, 77 + 6 * np.sin(np.pi * t)])
    np.savetxt(meas, np.column_stack([t, pts]), delimiter=",", header="t_s,x_mm,y_mm,z_mm", comments="")
    plot = tmp_path / "track.png"
    r = run("trajectory", "circle", "--plane", "vertical", "--measured", meas, "--plot", plot, "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["circle"]["radius_mm"] == 6.0 and data["feasibility"]["feasible"]
    assert data["tracking"]["rms_error_mm"] == pytest.approx(0.1, abs=1e-3)
    assert data["tracking"]["rms_error_percent_of_radius"] == pytest.approx(100 * 0.1 / 6, rel=1e-2)
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_trajectory_waypoints(tmp_path):
    wp = tmp_path / "wp.csv"
    wp.write_text("x_mm,y_mm,z_mm\n0,0,77\n4,0,78\n4,4,80\n")
    csv = tmp_path / "cmd.csv"
    r = run("trajectory", "waypoints", "--waypoints", wp, "--speed", "10", "--csv", csv)
    assert r.exit_code == 0, r.output
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table[-1, 1:4] == pytest.approx([4, 4, 80])
    bad = tmp_path / "bad.csv"
    bad.write_text("x_mm,y_mm,z_mm\n0,0,77\n40,0,77\n")
    assert_user_error(run("trajectory", "waypoints", "--waypoints", bad), "waypoints", "l_min")


@pytest.mark.parametrize("args,words", [
    (("trajectory", "circle", "--radius", "40"), ("--radius: ", "try --radius ≤")),
    (("trajectory", "spiral"), ("KIND", "circle or waypoints")),
    (("trajectory", "circle", "--plane", "oblique"), ("--plane",)),
    (("trajectory", "circle", "--center", "1,2"), ("--center",)),
    (("trajectory", "waypoints"), ("--waypoints", "required")),
    (("workspace", "--l-min", "90"), ("--l-min: ", "l_max = 88", "try --l-min 66")),
    (("workspace", "--torque-limit", "0.2", "--l-min", "70"), ("--torque-limit",)),
    (("juggle", "--ball", "tennis"), ("ball", "shot-1kg")),
    (("juggle", "--precompression", "30"), ("--precompression: ", "22")),
    (("juggle", "--separation", "sticky"), ("--separation",)),
    (("juggle", "--restitution", "1.5"), ("restitution",)),
    (("juggle", "--precompression", "1", "--ball", "shot-1.4kg"), ("precompression", "too small")),
    (("juggle", "--calibrate", "/nonexistent/file.csv"), ("--calibrate", "not found")),
])
def test_bad_input_is_one_line_and_exit_2(args, words):
    assert_user_error(run(*args), *words)


def test_juggle_json_and_csv(tmp_path):
    csv = tmp_path / "b.csv"
    r = run("juggle", "--ball", "shot-1kg", "--precompression", "12.5", "--json", "--csv", csv, "--bounces", "15")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    fp = data["fixed_point"]
    assert fp["stable"] and 0 < fp["slope"] < 1 and fp["apex_mm"] > 0
    assert data["units"]["energy"] == "J" and len(data["bounces"]) == 15
    rows = np.genfromtxt(csv, delimiter=",", names=True)
    assert len(rows) == 15 and "apex_mm" in rows.dtype.names
    # converging towards the fixed point from a 100 mm drop
    assert abs(rows["next_apex_mm"][-1] - fp["apex_mm"]) < abs(rows["apex_mm"][0] - fp["apex_mm"])


def test_juggle_plot_out_and_calibrate(tmp_path):
    plot = tmp_path / "j.png"
    assert run("juggle", "--ball", "medicine-225g", "--plot", plot).exit_code == 0
    assert plot.read_bytes()[:4] == b"\x89PNG"
    assert_user_error(run("juggle", "--plot", plot), "--force")
    out = tmp_path / "out"
    assert run("juggle", "--ball", "medicine-450g", "--out", out).exit_code == 0
    names = {f["path"] for f in json.loads((out / "manifest.json").read_text())["files"]}
    assert {"bounces.csv", "return_map.png", "apex_vs_precompression.png", "summary.json"} <= names
    curve = np.genfromtxt(out / "apex_vs_precompression.csv", delimiter=",", names=True)
    apex = curve["medicine450g_apex_mm"]
    assert np.isnan(apex[0])                              # 1 mm cannot juggle it
    assert np.all(np.diff(apex[1:]) > 0)
    # calibration from data simulated with B_s = 9
    from rebo_fold.assembly.juggling import BALLS, JugglingModel
    from rebo_fold.assembly.juggling_map import fixed_point

    truth = JugglingModel(ball=BALLS["medicine-450g"], damping=9.0)
    cal = tmp_path / "cal.csv"
    cal.write_text("precompression_mm,apex_mm\n" + "".join(
        f"{p},{fixed_point(truth.replace(precompression=p)).apex}\n" for p in (8.0, 16.0)))
    r = run("juggle", "--ball", "medicine-450g", "--calibrate", cal, "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["calibration"]["damping_N_s_per_m"] == pytest.approx(9.0, rel=1e-4)


def test_cli_import_stays_light():
    code = ("import sys, rebo_fold.cli; "
            "print(','.join(m for m in ('scipy', 'matplotlib', 'trimesh') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
