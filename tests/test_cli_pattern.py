"""The `rebo pattern`, `rebo info` and `rebo presets` commands end to end."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from rebo_fold.cli import app

runner = CliRunner()


def test_pattern_juggler_writes_both_layers_and_a_manifest(tmp_path):
    out = tmp_path / "build"
    res = runner.invoke(app, ["pattern", "--preset", "juggler", "--out", str(out), "--preview"])
    assert res.exit_code == 0, res.output
    manifest = json.loads((out / "manifest.json").read_text())
    files = {(f["part"], f["format"]) for f in manifest["files"]}
    assert files == {(p, f) for p in ("outer", "inner") for f in ("svg", "dxf", "fold", "png")}
    for f in manifest["files"]:
        assert (out / f["path"]).stat().st_size > 1000
        assert f["spec"]["n_layers"] == 8 and "profile" in f
    assert manifest["units"]["length"] == "mm" and manifest["nesting"]["clearance_mm"] > 0.4


def test_existing_files_need_force(tmp_path):
    args = ["pattern", "--cone-angle", "35", "--out", str(tmp_path), "--format", "svg"]
    assert runner.invoke(app, args).exit_code == 0
    before = (tmp_path / "rebo-single.svg").read_bytes()
    res = runner.invoke(app, args + ["--profile", "print"])
    assert res.exit_code == 2 and "--force" in res.output
    assert (tmp_path / "rebo-single.svg").read_bytes() == before
    assert runner.invoke(app, args + ["--profile", "print", "--force"]).exit_code == 0
    assert (tmp_path / "rebo-single.svg").read_bytes() != before


def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path):
    out = tmp_path / "x"
    for args in (["--cone-angle", "15", "--tuck", "6"], ["--sides", "2"], ["--format", "pdf"],
                 ["--preset", "nope"], ["--preset", "juggler", "--cone-angle", "30"],
                 ["--part", "outer"], ["--perforate", "2"], ["--kerf", "-1"]):
        res = runner.invoke(app, ["pattern", "--out", str(out), *args])
        assert res.exit_code == 2, (args, res.output)
        assert len(res.output.strip().splitlines()) == 1 and res.output.startswith("rebo: error:"), res.output
        assert not out.exists() or not any(out.iterdir())


def test_spec_file_for_a_double_layer(tmp_path):
    spec = tmp_path / "pair.toml"
    spec.write_text("[outer]\ncone_angle = 45\nbase_side = 20\ntuck = 5\n"
                    "[inner]\ncone_angle = 20\nbase_side = 19\ntuck = 0\n")
    res = runner.invoke(app, ["pattern", "--spec", str(spec), "--out", str(tmp_path / "o"), "--part", "inner"])
    assert res.exit_code == 0, res.output
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert {f["part"] for f in manifest["files"]} == {"inner"}
    assert manifest["files"][0]["spec"]["cone_angle"] == 20


def test_info_json_and_table():
    res = runner.invoke(app, ["info", "--cone-angle", "35", "--json"])
    assert res.exit_code == 0
    d = json.loads(res.output)["single"]
    assert d["derived"]["small_side_mm"] > 0 and d["spec"]["cone_angle"] == 35
    res = runner.invoke(app, ["info", "--preset", "juggler"])
    assert "nesting clearance_mm" in res.output and "alpha_deg" in res.output


def test_presets_lists_the_refused_specimen():
    res = runner.invoke(app, ["presets"])
    assert res.exit_code == 0 and "juggler" in res.output
    assert "specimen-15" in res.output and "refused" in res.output


def test_work_beyond_the_bounds_is_refused_before_any_work(tmp_path):
    import time

    out = tmp_path / "x"
    for args, flag in ((["pattern", "--sides", "12", "--layers", "100", "--perforate", "0.1/0.1"], "--perforate"),
                       (["pattern", "--sides", "64", "--layers", "1000"], "--layers"),
                       (["fold", "--sides", "24", "--layers", "300", "--cone-angle", "70", "--base-side", "30",
                         "--glue-tab", "3"], "--layers"),
                       (["preview", "--sides", "24", "--layers", "300", "--cone-angle", "70", "--base-side", "30",
                         "--glue-tab", "3"], "--layers")):
        t = time.perf_counter()
        res = runner.invoke(app, [*args, "--out", str(out)])
        assert time.perf_counter() - t < 2.0, args            # refused from the estimate, not after the work
        assert res.exit_code == 2 and res.output.startswith(f"rebo: error: {flag}") and "asks for" in res.output
        assert "--allow-large" in res.output and not out.exists()


def test_allow_large_lifts_the_bound(tmp_path, monkeypatch):
    from rebo_fold.jobs import bounds

    small = bounds.Bound("pattern cells", 10, "a test", "n_layers", "use fewer --layers", "use fewer n_layers")
    monkeypatch.setattr(bounds, "PATTERN_CELLS", small)
    args = ["pattern", "--format", "dxf", "--out"]
    res = runner.invoke(app, [*args, str(tmp_path / "a")])
    assert res.exit_code == 2 and "asks for 48 pattern cells, more than the 10" in res.output
    res = runner.invoke(app, [*args, str(tmp_path / "b"), "--allow-large"])
    assert res.exit_code == 0, res.output
