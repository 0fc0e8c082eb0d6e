"""The physics model in the application layer: the stiffness, design and fold jobs, their CLI flags
(in-process), the registry the server lists, and the work bound.  Coarse levels where the point allows."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold import jobs
from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.jobs.bounds import WorkTooLarge
from rebo_fold.jobs.inputs import physics_level, stiffness_model
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.layer.solve import layer_stiffness
from rebo_fold.stiffness.physics.model import PhysicsModel

runner = CliRunner()
SPEC = ReboSpec(cone_angle=35.0, tuck=6.0, n_layers=2)
COARSE = PhysicsModel(level=2)


def run(*args: str):
    return runner.invoke(app, list(args))


def test_the_stiffness_job_reports_the_physics_and_writes_its_curve_as_csv():
    r = jobs.stiffness(SPEC, model=COARSE, csv=True)
    k = layer_stiffness(SPEC, level=2).stiffness
    assert r.report["prediction"]["stiffness_N_per_m"] == pytest.approx(k)
    phys = r.report["physics"]["layers"]["single"]
    assert phys["discretisation"]["levels"] == [2] and phys["convergence"]["stiffness_per_level_N_per_m"] == [k]
    assert sum(phys["energy_split"].values()) == pytest.approx(1.0)
    assert "twist held" in phys["rig"] and phys["sheet"]["name"] == "synthetic-paper-8mil"
    assert r.report["physics"]["calibration"]["version"] == 1
    assert r.report["curve"]["model"] == COARSE.name                # the physics curve, not the law's
    text = r.file("csv").data.decode()
    head = [line for line in text.splitlines() if line.startswith("#")]
    assert any("calibration v1" in line for line in head) and any("level 2" in line for line in head)
    rows = np.array([line.split(",")[:4] for line in text.splitlines()[len(head) + 1:]], dtype=float)
    hookean = rows[:, 0] <= r.values.curve.usable_stroke
    assert np.allclose(rows[hookean, 1], k * 1e-3 * rows[hookean, 0], rtol=1e-5, atol=1e-6)   # F = K x
    assert np.all(np.diff(rows[:, 1]) >= 0)


def test_a_pair_names_the_discretisation_of_each_layer_once():
    from rebo_fold.pattern.presets import preset

    pair = preset("juggler")
    pair = type(pair)(outer=pair.outer.replace(n_layers=2), inner=pair.inner.replace(n_layers=2))
    source = jobs.stiffness(pair, model=PhysicsModel(level=1)).report["source"]["discretisation"]
    outer, inner = source.split("; ")
    assert outer.startswith("outer: level 1: ") and inner.startswith("inner: level 1: ")
    assert "discretisation" not in source


def test_the_law_keeps_its_report_and_also_writes_a_csv():
    r = jobs.stiffness(SPEC.replace(n_layers=8), csv=True)
    assert "physics" not in r.report and r.report["source"]["discretisation"].startswith("none")
    assert r.file("csv").data.decode().startswith("# model: paper fitted law")


def test_levels_and_models_are_parsed_and_refused_by_name():
    assert physics_level("fast") == "fast" and physics_level("converged") == "converged"
    assert physics_level("4") == 4 and physics_level(None) == "fast"
    for bad in ("0", "x", "2.5", "41"):
        with pytest.raises(SpecError) as e:
            physics_level(bad)
        assert e.value.parameter == "level"
    with pytest.raises(SpecError) as e:
        stiffness_model("law", sheet="pet-film")
    assert e.value.parameter == "sheet"
    m = stiffness_model("physics", sheet="pet-film", level="3", twist="free")
    assert m.sheet.name == "pet-film" and m.level == 3 and m.rig.twist == "free"
    assert "crease constants of calibration v1" in m.name


def test_the_physics_solve_is_bounded_before_any_work():
    with pytest.raises(WorkTooLarge) as e:
        jobs.stiffness(ReboSpec(), model=PhysicsModel(level=14))
    assert e.value.parameter == "level" and "--allow-large" in str(e.value)


def test_the_registry_lists_the_physics_model_with_a_json_ready_description():
    from rebo_fold.formats.strict_json import dumps_text
    from rebo_fold.stiffness.registry import get_model, model_keys

    assert "physics" in model_keys()
    d = get_model("physics").describe()
    assert d["kind"] == "physics" and d["calibration"]["version"] == 1
    assert json.loads(dumps_text(d))["beta_range_deg"] == [1.0, 89.0]


def test_cli_stiffness_physics_names_model_calibration_and_discretisation(tmp_path):
    csv, png = tmp_path / "f.csv", tmp_path / "f.png"
    res = run("stiffness", "--model", "physics", "--level", "2", "--cone-angle", "35", "--tuck", "6",
              "--layers", "2", "--csv", str(csv), "--plot", str(png))
    assert res.exit_code == 0, res.output
    k = layer_stiffness(SPEC, level=2).stiffness
    assert f"{k:.1f} N/m" in res.stdout
    for word in ("physics shell model", "calibration v1", "level 2:", "energy", "rig", "crease width"):
        assert word in res.stdout, word
    assert csv.read_text().startswith("# model: physics shell model") and png.read_bytes()[:4] == b"\x89PNG"
    data = json.loads(run("stiffness", "--model", "physics", "--level", "2", "--cone-angle", "35", "--tuck", "6",
                          "--layers", "2", "--json").stdout)
    assert data["physics"]["layers"]["single"]["stiffness_N_per_m"] == pytest.approx(k)


def test_cli_the_twist_option_is_stated():
    res = run("stiffness", "--model", "physics", "--level", "2", "--layers", "2", "--twist", "free")
    assert res.exit_code == 0, res.output
    assert "twist free" in res.stdout


@pytest.mark.parametrize("args,start", [
    (["stiffness", "--sheet", "pet-film"], "--sheet: applies to the physics model only; try --model physics"),
    (["stiffness", "--model", "physics", "--level", "zero"], "--level: "),
    (["stiffness", "--model", "physics", "--sheet", "paper"], "--sheet: "),
    (["stiffness", "--model", "physics", "--twist", "loose"], "--twist: "),
    (["stiffness", "--model", "physics", "--level", "14"], "--level: asks for"),
    (["design", "--stiffness", "3000", "--model", "physics", "--kind", "double"], "--kind: "),
    (["fold", "--sheet", "pet-film"], "--sheet: "),
    (["fold", "--layers", "2", "--stroke", "-1"], "--stroke: "),
    (["fold", "--layers", "2", "--stroke", "30", "--level", "2"], "--stroke: = 30 mm is past"),
])
def test_cli_bad_physics_input_is_one_line_and_exit_2(args, start, tmp_path):
    res = run(*args, *(["--out", str(tmp_path / "o")] if args[0] == "fold" else []))
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"rebo: error: {start}"), res.stderr
    assert not (tmp_path / "o").exists()


def test_a_solve_that_fails_is_one_line_naming_the_step(monkeypatch):
    from rebo_fold.fe.linear import SolveError
    from rebo_fold.stiffness.physics.layer import solve as model_mod

    def failing(*args, **kwargs):
        raise SolveError("nonlinear solve", "no equilibrium at stroke 3.000 mm after 4 step cuts", 2.5)

    monkeypatch.setattr(model_mod, "linear_stiffness", failing)
    model_mod._solve_level.cache_clear()
    try:
        res = run("stiffness", "--model", "physics", "--level", "1", "--layers", "1")
    finally:
        model_mod._solve_level.cache_clear()
    assert res.exit_code == 2
    assert res.stderr.strip() == ("rebo: error: solve: nonlinear solve: no equilibrium at stroke 3.000 mm after "
                                  "4 step cuts (last converged stroke 2.500 mm); try a finer mesh level or a "
                                  "smaller step")


def test_cli_fold_stroke_writes_the_compressed_meshes_and_fold_frame(tmp_path):
    import trimesh

    res = run("fold", "--cone-angle", "35", "--tuck", "6", "--layers", "2", "--stroke", "0.5", "--level", "2",
              "--format", "stl,fold", "--no-preview", "--out", str(tmp_path))
    assert res.exit_code == 0, res.output
    assert "compressed by 0.5 mm to 19.5 mm" in res.stdout
    fold = json.loads((tmp_path / "rebo-single-stroke0.5mm.fold").read_text())
    frame = fold["file_frames"][0]
    assert frame["frame_title"].startswith("compressed by 0.5 mm (physics shell model")
    xyz = np.array(frame["vertices_coords"])
    folded = jobs.fold(SPEC, formats=["fold"], solid=False, preview=False).values.folded
    rest, rows = folded.coords3d, folded.pattern.vertices_rows
    assert np.allclose(xyz[rows == 0], rest[rows == 0], atol=1e-9)              # the bottom ring is held
    assert np.allclose(xyz[rows == 4, 2], rest[rows == 4, 2] - 0.5, atol=1e-9)   # the top plate moved down
    mesh = trimesh.load(tmp_path / "rebo-single-stroke0.5mm.stl")
    assert np.ptp(mesh.vertices[:, 2]) == pytest.approx(20.0 - 0.5, abs=1e-3)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["stroke"]["stroke_mm"] == 0.5 and all(f["stroke_mm"] == 0.5 for f in manifest["files"])
    assert not list(tmp_path.glob("*solid*"))


def test_cli_design_physics_reaches_a_target_the_law_refuses():
    assert run("design", "--stiffness", "3000").exit_code == 2                 # out of the law's reach
    args = ("design", "--model", "physics", "--stiffness", "3000", "--sheet", "card-300gsm")
    res = run(*args, "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["model"].startswith("physics shell model") and data["designs"]
    for d in data["designs"]:
        assert abs(d["error"]) <= 0.02 and 4 <= d["spec"]["n_sides"] <= 12
        assert d["flags"][0] == "sheet card-300gsm (0.4 mm)" and "confirmed by the shell model" in d["origin"]
        assert d["spec"]["thickness"] == 0.4
        iv = d["interval"]                     # every confirmed design carries its K's interval
        assert iv["low_N_per_m"] < d["stiffness_N_per_m"] < iv["high_N_per_m"] and iv["relative_model"] == 0.13
    # designs within 2 % of the target all hold it inside their intervals of at least 13 %
    assert data["target_inside_interval_of_ranks"] == list(range(1, len(data["designs"]) + 1))
    table = run(*args)                                                          # the same search, cached
    assert table.exit_code == 0, table.output
    assert "sides  a mm dz mm sheet" in table.stdout and "card-300gsm" in table.stdout
    assert "  interval: " in table.stdout
    if len(data["designs"]) > 1:
        assert "is also inside the interval of rank" in table.stdout


def test_the_server_lists_the_physics_model_and_answers_with_the_jobs_facts():
    from fastapi.testclient import TestClient

    from rebo_fold.server import create_app

    with TestClient(create_app(), base_url="http://127.0.0.1") as client:
        models = client.get("/api/models").json()
        row = next(m for m in models["models"] if m["key"] == "physics")
        assert row["kind"] == "physics" and row["calibration"]["version"] == 1 and models["default"] == "paper"
        assert row["live"] is False and all(m["live"] for m in models["models"] if m["key"] != "physics")
        reply = client.post("/api/stiffness", json={"cone_angle_deg": 35, "tuck_mm": 6, "n_layers": 2,
                                                    "model": "physics"})
        assert reply.status_code == 200, reply.text
        report = reply.json()["report"]
    expected = jobs.stiffness(SPEC, model=PhysicsModel()).report["prediction"]["stiffness_N_per_m"]
    assert report["prediction"]["stiffness_N_per_m"] == pytest.approx(expected, rel=1e-12)
    assert report["physics"]["layers"]["single"]["discretisation"]["method"] == "richardson(2, 3)"
