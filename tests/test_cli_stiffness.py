"""`rebo stiffness` and `rebo design` end to end."""

from __future__ import annotations

import json
import re

import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app

runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, list(args))


def test_stiffness_prints_the_prediction_and_a_text_plot():
    res = run("stiffness", "--cone-angle", "35", "--tuck", "6")
    assert res.exit_code == 0, res.output
    assert "518.3 N/m" in res.stdout and "in domain" in res.stdout
    assert "usable stroke" in res.stdout and "':' usable stroke" in res.stdout


def test_stiffness_json_has_units_and_flags_on_stderr():
    res = run("stiffness", "--preset", "juggler", "--springs", "3", "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    k = data["prediction"]["stiffness_N_per_m"]
    assert data["units"]["stiffness"] == "N/m" and data["units"]["length"] == "mm"
    assert k == pytest.approx(1036.5684)
    assert data["combination"]["effective_stiffness_N_per_m"] == pytest.approx(3 * k)
    assert set(data["prediction"]["layers"]) == {"outer", "inner"}
    assert "flagged" in res.stderr and "inner: tuck = 0" in res.stderr


def test_stacked_springs_combine_in_series():
    data = json.loads(run("stiffness", "--cone-angle", "30", "--tuck", "6", "--stacked", "2", "--json").stdout)
    assert data["combination"]["stack_stiffness_N_per_m"] == pytest.approx(
        data["prediction"]["stiffness_N_per_m"] / 2)


@pytest.mark.parametrize("args,parameter", [
    (["stiffness", "--cone-angle", "50"], "--cone-angle: "),
    (["stiffness", "--sides", "8", "--cone-angle", "40"], "--sides (n_sides): "),
    (["stiffness", "--thickness", "0.4"], "--thickness: "),
    (["stiffness", "--springs", "0"], "--springs: "),
    (["design", "--stiffness", "5000"], "--stiffness: "),
    (["design", "--stiffness", "-3"], "--stiffness: "),
    (["design", "--stiffness", "900", "--max-cone-angle", "60"], "--max-cone-angle: "),
    (["design", "--stiffness", "900", "--kind", "triple"], "--kind: "),
    (["design", "--stiffness", "900", "--pick", "99"], "--pick: "),
])
def test_bad_input_is_one_line_on_stderr_and_exit_2(args, parameter):
    res = run(*args)
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"rebo: error: {parameter}"), res.stderr
    assert res.stdout == ""


def test_out_of_reach_names_the_nearest_reachable_value():
    res = run("design", "--stiffness", "5000")
    assert "out of reach" in res.stderr and "reachable singles" in res.stderr
    hint = re.search(r"try --stiffness (\d+)", res.stderr).group(1)
    assert run("design", "--stiffness", hint).exit_code == 0


def test_design_table_and_json_for_the_juggler_target():
    res = run("design", "--stiffness", "1035")
    assert res.exit_code == 0, res.output
    assert "target 1035 N/m" in res.stdout and "double" in res.stdout
    data = json.loads(run("design", "--stiffness", "1035", "--json", "--top", "5").stdout)
    assert data["units"]["stiffness"] == "N/m" and len(data["designs"]) <= 5
    pairs = [tuple(d["cone_angles_deg"]) for d in data["designs"]]
    assert any(abs(o - 45) <= 1 and abs(i - 25) <= 1 for o, i in pairs), pairs
    for d in data["designs"]:
        assert abs(d["error"]) <= 0.02 and d["clearance_mm"] > d["required_clearance_mm"]
        assert {"usable_stroke_mm", "stored_energy_J", "buckling_margin_deg"} <= set(d)


def test_plot_is_written_once_and_needs_force_to_overwrite(tmp_path):
    png = tmp_path / "k.png"
    assert run("stiffness", "--cone-angle", "40", "--plot", str(png)).exit_code == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    before = png.read_bytes()
    res = run("stiffness", "--cone-angle", "30", "--plot", str(png))
    assert res.exit_code == 2 and "--force" in res.stderr and png.read_bytes() == before
    assert run("stiffness", "--cone-angle", "30", "--plot", str(png), "--force").exit_code == 0
    assert png.read_bytes() != before
    res = run("design", "--stiffness", "800", "--plot", str(tmp_path / "k.pdf"))
    assert res.exit_code == 2 and "PNG" in res.stderr


def test_design_out_writes_the_chosen_patterns_and_manifest(tmp_path):
    import ezdxf

    out = tmp_path / "spring"
    res = run("design", "--stiffness", "1035", "--pick", "2", "--out", str(out), "--json")
    assert res.exit_code == 0, res.output
    chosen = json.loads(res.stdout)["designs"][1]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["command"] == "design" and manifest["units"]["length"] == "mm"
    assert manifest["design"]["cone_angles_deg"] == chosen["cone_angles_deg"]
    assert manifest["design"]["units"]["stiffness"] == "N/m"
    specs = {f["part"]: f["spec"] for f in manifest["files"]}
    assert specs["outer"]["cone_angle"] == chosen["cone_angles_deg"][0]
    assert specs["inner"]["cone_angle"] == chosen["cone_angles_deg"][1]
    assert specs["inner"]["base_side"] == chosen["spec"]["inner"]["base_side"]
    dxf = ezdxf.readfile(out / "rebo-outer.dxf")
    assert len(dxf.modelspace()) > 10
    again = run("design", "--stiffness", "1035", "--out", str(out))
    assert again.exit_code == 2 and "--force" in again.stderr
    assert run("design", "--stiffness", "1035", "--out", str(out), "--force").exit_code == 0


def test_calibration_file_changes_the_model(tmp_path):
    cal = tmp_path / "card.csv"
    cal.write_text("# thickness = 0.3\nbeta_deg,stiffness_N_per_m\n20,400\n30,600\n40,800\n")
    res = run("stiffness", "--cone-angle", "30", "--tuck", "6", "--thickness", "0.3", "--calibration", str(cal),
              "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["prediction"]["stiffness_N_per_m"] == pytest.approx(600.0)
    res = run("design", "--stiffness", "700", "--thickness", "0.3", "--calibration", str(cal), "--json")
    assert res.exit_code == 0, res.output
    best = json.loads(res.stdout)["designs"][0]
    assert best["kind"] == "single" and best["cone_angles_deg"][0] == pytest.approx(35.0)


def test_the_cli_loads_no_numerics_until_a_command_runs():
    import subprocess
    import sys

    code = ("import sys, rebo_fold.cli; "
            "print(sorted(m for m in ('numpy', 'scipy', 'matplotlib', 'rebo_fold.stiffness') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
