"""rebo sweep: a study's points, solved on a real Dask cluster (local processes on loopback, and once a
`dask scheduler` and a `dask worker` started as processes), kept as they finish so a SIGKILL loses
nothing finished; the table's K is `rebo stiffness`'s K."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from optional_parts import module
from typer.testing import CliRunner

from rebo_fold import jobs
from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.jobs.inputs import stiffness_model
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.sweeps.grid import grid_points, parse_axis, sample_points

ROOT = Path(__file__).resolve().parents[1]
RUN_COLUMNS = ("seconds", "host")


@pytest.fixture(scope="module", autouse=True)
def _dask():
    module("distributed", "sweep")
    module("pyarrow", "sweep")


def _same(table):
    """The table without its timing and host columns, as plain rows."""
    return table.drop_columns(list(RUN_COLUMNS)).to_pylist()


def _read(out: Path):
    import pyarrow.parquet as pq

    return pq.read_table(out / "sweep.parquet")


# -- the points ---------------------------------------------------------------------------------------

def test_grids_lists_and_names():
    assert parse_axis("beta=20:30:5").values == (20.0, 25.0, 30.0)        # the paper's name, inclusive stop
    assert parse_axis("n_r=4,6,6,8").values == (4, 6, 8)                  # whole, duplicates dropped
    assert parse_axis("outer.b=0:1:0.5").name == "outer.tuck"
    assert parse_axis("sheet=pet-film,card-300gsm").values == ("pet-film", "card-300gsm")
    pts = grid_points([parse_axis("cone_angle=20:30:10"), parse_axis("n_sides=4,6")])
    assert pts == [{"cone_angle": 20.0, "n_sides": 4}, {"cone_angle": 20.0, "n_sides": 6},
                   {"cone_angle": 30.0, "n_sides": 4}, {"cone_angle": 30.0, "n_sides": 6}]


@pytest.mark.parametrize("text,words", [
    ("colour=1,2", "is not a parameter a sweep can vary"), ("cone_angle=20:45", "START:STOP:STEP"),
    ("cone_angle", "NAME=VALUES"), ("n_sides=4.5", "not a whole number"), ("cone_angle=1:2:0", "STEP > 0"),
    ("cone_angle=nan,3", "finite"),
])
def test_bad_axes_are_refused_in_one_line(text, words):
    with pytest.raises(SpecError, match=words):
        parse_axis(text)


def test_a_latin_hypercube_is_seeded_and_fills_each_range_once_per_stratum():
    axes = [parse_axis("cone_angle=20:40", sampled=True), parse_axis("n_layers=2:9", sampled=True)]
    a, b = sample_points(axes, 20, seed=3), sample_points(axes, 20, seed=3)
    assert a == b and a != sample_points(axes, 20, seed=4)
    betas = sorted(p["cone_angle"] for p in a)
    assert all(20 + i <= x < 21 + i for i, x in enumerate(betas))        # one sample per 1-degree stratum
    assert all(isinstance(p["n_layers"], int) and 2 <= p["n_layers"] <= 9 for p in a)


# -- on a local cluster -------------------------------------------------------------------------------

def test_a_law_sweep_on_a_local_cluster_gives_rebo_stiffness_exactly_and_refusals_as_rows():
    res = jobs.sweep(ReboSpec(), ["cone_angle=15:45:10", "n_sides=6,8"], workers=2)
    rows = res.values.table.to_pylist()
    assert [r["index"] for r in rows] == list(range(8)) and res.report["computed"] == 8
    for r in rows:
        def k(r=r):
            spec = ReboSpec(cone_angle=r["cone_angle"], n_sides=r["n_sides"])
            return jobs.stiffness(spec).report["prediction"]["stiffness_N_per_m"]

        if r["feasible"]:
            assert r["stiffness_N_per_m"] == k() and r["reason"] is None
        else:
            assert r["stiffness_N_per_m"] is None and "\n" not in r["reason"]
            with pytest.raises(SpecError) as exc:
                k()
            assert r["reason"] == " ".join(str(exc.value).split())
    assert {r["feasible"] for r in rows} == {True, False}                # the grid holds both
    assert all(r["validation"].startswith("the paper's fitted line") for r in rows)


def test_a_physics_sweep_gives_rebo_stiffness_within_1e_9():
    model = stiffness_model("physics")
    res = jobs.sweep(ReboSpec(n_layers=1), ["cone_angle=30,40"], model=model, workers=2, plots=False)
    for r in res.values.table.to_pylist():
        k = jobs.stiffness(ReboSpec(n_layers=1, cone_angle=r["cone_angle"]), model=model).report
        assert r["stiffness_N_per_m"] == pytest.approx(k["prediction"]["stiffness_N_per_m"], rel=1e-9)
        assert r["energy_creases"] + r["energy_bending"] + r["energy_stretching"] == pytest.approx(1.0)
        assert "not yet validated" in r["validation"] and "calibration v1" in r["model"]


def test_a_design_past_the_time_limit_is_a_row_with_its_reason():
    res = jobs.sweep(ReboSpec(n_layers=1), ["cone_angle=30,35"], model=stiffness_model("physics"), workers=1,
                     timeout=0.1, plots=False)
    rows = res.values.table.to_pylist()
    assert [r["feasible"] for r in rows] == [False, False]
    assert all(r["reason"] == "timeout: took longer than the per-design limit of 0.1 s" for r in rows)


def test_the_cli_writes_the_table_pictures_and_manifest_and_a_rerun_resumes(tmp_path):
    out = tmp_path / "s"
    args = ["sweep", "--grid", "cone_angle=20:40:10", "--grid", "tuck=0,5", "--out", str(out), "--csv",
            "--workers", "1", "--json"]
    first = CliRunner().invoke(app, args)
    assert first.exit_code == 0, first.output
    report = json.loads(first.stdout)
    assert report["computed"] == 6 and report["reused"] == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert {f["path"] for f in manifest["files"]} == {"sweep.parquet", "sweep.csv", "k_vs_cone_angle.png",
                                                      "k_vs_tuck.png", "k_heatmap.png"}
    csv_rows = (out / "sweep.csv").read_text().splitlines()
    assert csv_rows[0].startswith("# rebo_fold sweep; units:") and len(csv_rows) == 8
    assert json.loads(_read(out).schema.metadata[b"units"])["stiffness_N_per_m"] == "N/m"
    again = CliRunner().invoke(app, args)                                  # the same study: nothing to solve
    assert again.exit_code == 0 and json.loads(again.stdout)["computed"] == 0
    other = CliRunner().invoke(app, ["sweep", "--grid", "cone_angle=25,35", "--out", str(out)])
    assert other.exit_code == 2 and "another run" in other.stderr


def test_sweep_refusals_come_before_any_work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for args, words in ((["--grid", "E_MPa=1000,2000"], "only the physics model"),
                        (["--grid", "cone_angle=20,30", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"],
                         "local cluster's workers"),
                        (["--grid", "cone_angle=20:45:0.025", "--grid", "tuck=0:10:0.01"], "more than the 1,000,000"),
                        (["--model", "physics", "--grid", "cone_angle=20:45:0.05", "--grid", "n_sides=4:12:1"],
                         "estimated seconds"),
                        (["--grid", "cone_angle=0:1:1e-320"], "more values than a float counts"),       # was exit 70
                        (["--grid", "cone_angle=-1.7e308:1.7e308:1e308"], "more values than a float counts"),
                        (["--model", "physics", "--grid", "sheet=unobtainium,pet-film"],
                         "'unobtainium' is not a preset"),
                        (["--grid", "inner.cone_angle=20,30"], "the base is a single layer"),    # every row refused
                        (["--grid", "cone_angle=20,30", "--workers", "512"], "--workers"),
                        (["--model", "physics", "--level", "converged", "--spec", "specimen.toml",
                          "--grid", "cone_angle=20:45:0.01", "--workers", str(os.cpu_count())], "estimated seconds")):
        t = time.perf_counter()
        (tmp_path / "specimen.toml").write_text("[spring]\nn_layers = 8\ncone_angle = 35\ntuck = 6\n")
        res = CliRunner().invoke(app, ["sweep", *args, "--out", str(tmp_path / "o")])
        assert res.exit_code == 2 and words in res.stderr, res.output
        assert time.perf_counter() - t < 5
        assert not (tmp_path / "o").exists()


def test_allow_large_lifts_the_bound_on_the_designs_of_a_study(monkeypatch):
    from rebo_fold.jobs import bounds, study

    monkeypatch.setattr(bounds, "SWEEP_POINTS", bounds.Bound("designs in the study", 10, "-", "grid", "fewer", "fewer"))
    with pytest.raises(bounds.WorkTooLarge, match="--allow-large"):
        study._points(["cone_angle=20:45"], 20, 0)
    assert len(study._points(["cone_angle=20:45"], 20, 0, allow_large=True)[1]) == 20
    assert len(study._points(["cone_angle=20:39:1"], None, 0, allow_large=True)[1]) == 20


# -- resumable after a SIGKILL ------------------------------------------------------------------------

STUDY = ["--grid", "cone_angle=15:45:0.02", "--workers", "2", "--no-plots", "--quiet"]


def test_a_sigkilled_sweep_resumes_to_the_same_table_and_solves_no_design_twice(tmp_path):
    out = tmp_path / "killed"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "rebo_fold", "sweep", *STUDY, "--out", str(out), "--json"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    store = out / ".rebo-sweep-rows"
    deadline = time.monotonic() + 120
    while (not store.is_dir() or len(list(store.glob("*.json"))) < 200) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)                 # the command and its Dask processes, mid-sweep
    proc.wait()
    kept = {p.stem for p in store.glob("*.json")}
    assert 200 <= len(kept) < 1501 and not (out / "manifest.json").exists()
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    report = json.loads(res.stdout)
    assert report["reused"] == len(kept) and report["computed"] == 1501 - len(kept)   # none solved twice
    whole = jobs.sweep(ReboSpec(), ["cone_angle=15:45:0.02"], workers=2, plots=False)
    assert _same(_read(out)) == _same(whole.values.table)


# -- on a user's cluster: `dask scheduler` and `dask worker` as processes ------------------------------

def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_same_sweep_on_a_dask_scheduler_and_worker_gives_the_same_table(tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = Path(sys.executable).parent / "dask"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--dashboard-address", "127.0.0.1:0"], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        procs.append(subprocess.Popen([str(dask), "worker", address, "--nworkers", "2", "--nthreads", "1",
                                       "--no-dashboard", "--host", "127.0.0.1"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client

        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        grid = ["cone_angle=20:45:5", "n_sides=4,6"]
        out = tmp_path / "cluster"
        flags = [word for g in grid for word in ("--grid", g)]
        res = CliRunner().invoke(app, ["sweep", *flags, "--scheduler", address, "--out", str(out), "--json"])
        assert res.exit_code == 0, res.output
        assert json.loads(res.stdout)["where"] == f"Dask scheduler {address}"
        local = jobs.sweep(ReboSpec(), grid, workers=2, plots=False)
        assert _same(_read(out)) == _same(local.values.table)
        hosts = {r["host"] for r in _read(out).to_pylist()}
        assert all(h.split(":")[1] != str(os.getpid()) for h in hosts)    # solved in the worker processes
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


# -- design's confirmation solves on the same engine ----------------------------------------------------

def test_design_confirms_on_dask_with_the_same_answers_as_in_turn():
    from rebo_fold.stiffness.physics.design.designer import DesignSpace, design_physics
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.sweeps.engine import parallel_map

    space = DesignSpace(n_sides=(5, 6, 8), base_sides=(20.0,), layer_heights=(10.0,), sheets=("synthetic-paper-8mil",),
                        n_layers=1, confirm=2)
    serial = design_physics(8000, model=PhysicsModel(), space=space)
    with parallel_map(workers=2) as (dask_map, where):
        assert where == "on a local Dask cluster of 2 workers"
        parallel = design_physics(8000, model=PhysicsModel(), space=space, map_fn=dask_map)
    assert [d.to_dict() for d in parallel.designs] == [d.to_dict() for d in serial.designs]
    assert serial.designs


@pytest.mark.parametrize("address", ["garbage", "nonsense", "tcp://127.0.0.1:notaport", "inproc://x",
                                     "http://127.0.0.1:8786", "", "ucx://127.0.0.1:8786", "tls://127.0.0.1:8786",
                                     "tcp://127.0.0.1:8786\nx", "tcp://127.0.0.1:0", "tcp://127.0.0.1:99999"])
def test_a_malformed_scheduler_is_one_line_before_any_work(tmp_path, address):
    res = CliRunner().invoke(app, ["sweep", "--grid", "cone_angle=20,30", "--scheduler", address,
                                   "--out", str(tmp_path / "o")])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "is not a Dask scheduler's address tcp://HOST:PORT" in lines[0], res.stderr
    assert "not a declared dependency" not in res.stderr and not (tmp_path / "o").exists()
