"""The HTTP API against the CLI: same reports, same bytes under the same names, same words when it refuses.

Each happy path runs the CLI in-process (typer's CliRunner) into a temporary
folder and asks the API for the same thing.
"""

from __future__ import annotations

import io
import json
import threading
import zipfile
from pathlib import Path

import ezdxf
import pytest
from fastapi.testclient import TestClient
from typer.testing import CliRunner

from rebo_fold.cli import app as cli_app
from rebo_fold.cli.serve_cmds import cli_words
from rebo_fold.server import create_app
from rebo_fold.server.cache import ResultCache

runner = CliRunner()


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(cli_words=cli_words), base_url="http://127.0.0.1") as c:
        yield c


def cli(*args: str) -> str:
    """What the command prints on stdout (progress and warnings go to stderr)."""
    res = runner.invoke(cli_app, list(args), catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res.stdout


def cli_json(*args: str):
    return json.loads(cli(*args))


def written(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


def ok(reply):
    assert reply.status_code == 200, reply.text
    return reply.json()


def same_files(client, job: str, body: dict, out: Path) -> dict[str, bytes]:
    """Every file the CLI wrote to ``out`` is the API's file of that name, byte for byte; manifests match."""
    listing = ok(client.post(f"/api/{job}", json=body))
    on_disk = written(out)
    manifest = json.loads(on_disk.pop("manifest.json"))
    assert manifest == listing["manifest"]
    assert sorted(on_disk) == sorted(f["path"] for f in listing["files"] if f["bundle"])
    for path, data in on_disk.items():
        reply = client.post(f"/api/{job}/files/{path}", json=body)
        assert reply.status_code == 200, reply.text
        assert reply.content == data, path
        assert reply.headers["content-disposition"] == f'attachment; filename="{Path(path).name}"'
    return on_disk


# --------------------------------------------------------------------------- catalogue

def test_presets_are_the_cli_presets_with_their_fields(client):
    reply = ok(client.get("/api/presets"))
    assert reply["presets"] == cli_json("presets", "--json")
    assert reply["designs"]["juggler"]["inner"]["cone_angle_deg"] == 25.0
    assert reply["designs"]["specimen-35"]["tuck_mm"] == 6.0
    assert "specimen-15" not in reply["designs"]           # listed as refused, never offered as a design


def test_fields_name_every_spec_field_with_its_unit(client):
    from rebo_fold.pattern.spec import ReboSpec

    rows = ok(client.get("/api/fields"))["fields"]
    assert {r["spec_name"] for r in rows} == set(ReboSpec.__dataclass_fields__)
    for r in rows:
        assert r["name"] == r["spec_name"] + (f"_{r['unit']}" if r["unit"] else "")


def test_models_come_from_the_registry(client):
    from rebo_fold.stiffness.registry import MODELS

    reply = ok(client.get("/api/models"))
    assert [m["key"] for m in reply["models"]] == [m.key for m in MODELS]
    assert reply["models"][0]["beta_range_deg"] == [15.0, 45.0]


# --------------------------------------------------------------------------- same answers as the CLI

@pytest.mark.parametrize("args,body", [
    (["--preset", "juggler"], {"preset": "juggler"}),
    (["--cone-angle", "35", "--sides", "8", "--tuck", "3"], {"cone_angle_deg": 35, "n_sides": 8, "tuck_mm": 3}),
])
def test_info_is_rebo_info(client, args, body):
    reply = ok(client.post("/api/info", json=body))
    assert reply["report"] == cli_json("info", *args, "--json")
    assert reply["feasible"] is True


@pytest.mark.parametrize("profile", ["laser", "simulator", "print"])
def test_pattern_files_are_the_cli_files(client, tmp_path, profile):
    out = tmp_path / "out"
    cli("pattern", "--preset", "juggler", "--format", "svg,dxf,fold,png", "--profile", profile, "--out", str(out))
    files = same_files(client, "pattern", {"preset": "juggler", "formats": ["svg", "dxf", "fold", "png"],
                                           "profile": profile}, out)
    assert "juggler-outer.dxf" in files and "juggler-inner.svg" in files


def test_a_double_layer_from_tables_is_a_spec_file(client, tmp_path):
    (tmp_path / "pair.toml").write_text("[outer]\ncone_angle = 40\nbase_side = 21\ntuck = 5\n"
                                        "[inner]\ncone_angle = 20\nbase_side = 19\ntuck = 0\n")
    out = tmp_path / "out"
    cli("pattern", "--spec", str(tmp_path / "pair.toml"), "--layers", "6", "--perforate", "2/1", "--kerf", "0.1",
        "--no-label", "--out", str(out))
    body = {"outer": {"cone_angle_deg": 40, "base_side_mm": 21, "tuck_mm": 5},
            "inner": {"cone_angle_deg": 20, "base_side_mm": 19, "tuck_mm": 0},
            "n_layers": 6, "perforation_mm": [2, 1], "kerf_mm": 0.1, "label": False}
    assert sorted(same_files(client, "pattern", body, out)) == [
        "rebo-inner.dxf", "rebo-inner.fold", "rebo-inner.svg", "rebo-outer.dxf", "rebo-outer.fold", "rebo-outer.svg"]


def test_inline_files_are_the_same_bytes(client):
    import base64

    body = {"cone_angle_deg": 30, "formats": ["svg", "png"]}
    reply = ok(client.post("/api/pattern", json={**body, "inline": True}))
    svg, png = reply["files"]
    assert svg["text"].encode() == client.post("/api/pattern/files/rebo-single.svg", json=body).content
    assert base64.b64decode(png["base64"]) == client.post("/api/pattern/files/rebo-single.png", json=body).content


def test_the_dxf_opens_in_mm_and_audits_clean(client):
    reply = client.post("/api/pattern/files/rebo-single.dxf", json={"cone_angle_deg": 35, "formats": ["dxf"]})
    doc = ezdxf.read(io.StringIO(reply.content.decode()))
    assert doc.header["$INSUNITS"] == 4
    assert not doc.audit().has_errors


def test_fold_files_and_measurements_are_rebo_fold(client, tmp_path):
    out = tmp_path / "out"
    printed = cli_json("fold", "--preset", "juggler", "--format", "glb,stl,fold", "--no-preview", "--json",
                       "--out", str(out))
    body = {"preset": "juggler", "formats": ["glb", "stl", "fold"], "preview": False}
    same_files(client, "fold", body, out)
    assert ok(client.post("/api/fold", json=body))["report"]["measurements"] == printed


def test_the_3d_view_mesh_is_the_glb_download(client, tmp_path):
    import trimesh

    mesh = ok(client.post("/api/fold/mesh", json={"preset": "juggler"}))
    out = tmp_path / "out"
    cli("fold", "--preset", "juggler", "--format", "glb", "--no-solid", "--no-preview", "--out", str(out))
    for layer in mesh["layers"]:
        glb = trimesh.load(out / f"juggler-{layer['part']}.glb", file_type="glb", force="mesh")
        assert len(glb.faces) == len(layer["triangles"]) == len(layer["triangle_kind"])
        z = [v[2] for v in layer["vertices_mm"]]
        # glTF is metres with +Y up; the API's arrays are mm with z along the tube
        assert max(z) - min(z) == pytest.approx(1000 * glb.extents[1], abs=1e-3)
        assert max(z) - min(z) == pytest.approx(mesh["measurements"][layer["part"]]["rest_length_mm"], abs=1e-3)
        assert set(layer["triangle_kind"]) <= {"panel", "fin", "tab"}


def test_preview_png_is_rebo_preview(client, tmp_path):
    out = tmp_path / "out"
    cli("preview", "--preset", "juggler-outer", "--views", "isometric,side", "--out", str(out))
    same_files(client, "preview", {"preset": "juggler-outer", "views": ["isometric", "side"]}, out)


def test_stiffness_is_rebo_stiffness_with_its_curve(client, tmp_path):
    plot = tmp_path / "k.png"
    printed = cli_json("stiffness", "--preset", "juggler", "--json", "--plot", str(plot))
    body = {"preset": "juggler", "plot": True, "curve_points": 11}
    reply = ok(client.post("/api/stiffness", json=body))
    assert reply["report"] == {k: v for k, v in printed.items() if k != "plot"}
    assert reply["report"]["prediction"]["stiffness_N_per_m"] == pytest.approx(1036.6, abs=0.05)
    assert client.post("/api/stiffness/files/force_stroke.png", json=body).content == plot.read_bytes()
    samples, curve = reply["curve_samples"], reply["report"]["curve"]
    assert len(samples["stroke_mm"]) == 11 and samples["force_N"][0] == 0.0
    # Hookean at first: the second sample lies on K x
    x1, f1 = samples["stroke_mm"][1], samples["force_N"][1]
    assert f1 == pytest.approx(curve["stiffness_N_per_m"] * x1 * 1e-3, rel=1e-9)


def test_a_calibration_gives_the_cli_calibration(client, tmp_path):
    points = [[20, 300], [30, 420], [40, 580]]
    (tmp_path / "cal.csv").write_text("beta_deg,stiffness_N_per_m\n" + "\n".join(f"{b},{k}" for b, k in points))
    printed = cli_json("stiffness", "--cone-angle", "35", "--tuck", "6", "--calibration", str(tmp_path / "cal.csv"),
                       "--json")
    reply = ok(client.post("/api/stiffness", json={"cone_angle_deg": 35, "tuck_mm": 6,
                                                    "calibration": {"points": points}}))
    assert reply["report"]["prediction"]["stiffness_N_per_m"] == printed["prediction"]["stiffness_N_per_m"]
    assert reply["report"]["curve"] == printed["curve"]


def test_design_is_rebo_design(client, tmp_path):
    printed = cli_json("design", "--stiffness", "1000", "--json")
    assert ok(client.post("/api/design", json={"stiffness_N_per_m": 1000}))["report"] == printed
    out = tmp_path / "out"
    cli("design", "--stiffness", "1000", "--pick", "2", "--out", str(out))
    same_files(client, "design", {"stiffness_N_per_m": 1000, "pick": 2, "patterns": True}, out)


def test_build_zip_is_rebo_build_zip(client, tmp_path):
    out = tmp_path / "out"
    cli("build", "--preset", "juggler", "--zip", "--out", str(out))
    files = same_files(client, "build", {"preset": "juggler", "zip": True}, out)
    with zipfile.ZipFile(io.BytesIO(files["juggler.zip"])) as zf:
        assert zf.testzip() is None and "juggler/manifest.json" in zf.namelist()


def test_workspace_is_rebo_workspace(client, tmp_path):
    printed = cli_json("workspace", "--json", "--d", "30")
    assert ok(client.post("/api/workspace", json={"d_mm": 30}))["report"] == printed
    out = tmp_path / "out"
    cli("workspace", "--out", str(out))
    same_files(client, "workspace", {"files": True}, out)


# --------------------------------------------------------------------------- refusals

def cli_error(*args: str) -> str:
    res = runner.invoke(cli_app, list(args))
    assert res.exit_code == 2, res.output
    return res.output.strip().removeprefix("rebo: error: ")


@pytest.mark.parametrize("path,body,args", [
    ("info", {"cone_angle_deg": 5}, ["info", "--cone-angle", "5"]),
    ("info", {"preset": "nope"}, ["info", "--preset", "nope"]),
    ("info", {"preset": "juggler", "cone_angle_deg": 30}, ["info", "--preset", "juggler", "--cone-angle", "30"]),
    ("info", {"n_sides": 2}, ["info", "--sides", "2"]),
    ("info", {"preset": "juggler", "outer": {}, "inner": {}}, ["info", "--preset", "juggler", "--spec", "x.toml"]),
    ("info", {"cone_angle_deg": 1e308}, ["info", "--cone-angle", "1e308"]),
    ("info", {"n_layers": 10**30}, ["info", "--layers", str(10**30)]),
    ("pattern", {"kerf_mm": 5}, ["pattern", "--kerf", "5"]),
    ("stiffness", {"cone_angle_deg": 60}, ["stiffness", "--cone-angle", "60"]),
    ("design", {"stiffness_N_per_m": 1e6}, ["design", "--stiffness", "1e6"]),
    ("workspace", {"order": 0}, ["workspace", "--order", "0"]),
    ("design", {"stiffness_N_per_m": 1000, "pick": 0}, ["design", "--stiffness", "1000", "--pick", "0"]),
    ("design", {"stiffness_N_per_m": 1000, "top": 0}, ["design", "--stiffness", "1000", "--top", "0"]),
    ("pattern", {"n_sides": 64, "n_layers": 1000}, ["pattern", "--sides", "64", "--layers", "1000"]),
])
def test_a_bad_value_gets_the_cli_words(client, tmp_path, monkeypatch, path, body, args):
    monkeypatch.chdir(tmp_path)
    reply = client.post(f"/api/{path}", json=body)
    assert reply.status_code == 422
    problem = reply.json()
    assert problem["cli_text"] == cli_error(*args)              # the very line the CLI prints
    assert problem["text"].startswith(problem["parameter"] + ": " + problem["message"])
    assert problem["errors"][0]["text"] == problem["text"]


def test_an_infeasible_spec_names_the_bound_and_a_feasible_value(client):
    problem = client.post("/api/info", json={"cone_angle_deg": 5}).json()
    assert problem["parameter"] == "cone_angle" and problem["field"] == "cone_angle_deg"
    assert "must be > 0.4 mm" in problem["message"]
    assert problem["feasible"].startswith("cone_angle >= 16.5")
    inner = client.post("/api/info", json={"outer": {"cone_angle_deg": 40},
                                           "inner": {"cone_angle_deg": 25, "base_side_mm": 19, "tuck_mm": 0}}).json()
    assert inner["field"] == "inner" and "outer base_side >=" in inner["feasible"]


@pytest.mark.parametrize("job,body,bound", [
    ("pattern", {"n_sides": 64, "n_layers": 1000}, "20,000"),
    ("fold", {"n_sides": 24, "n_layers": 1000}, "5,000"),
    ("fold/mesh", {"n_sides": 24, "n_layers": 1000}, "5,000"),
    ("pattern", {"n_layers": 1000, "perforation_mm": [0.1, 0.1]}, "300,000"),
    ("build", {"n_sides": 64, "n_layers": 1000}, ""),
])
def test_absurd_work_is_refused_with_its_bound(client, job, body, bound):
    reply = client.post(f"/api/{job}", json=body)
    assert reply.status_code == 422, reply.text[:300]
    found = reply.json()
    assert bound in found["message"]
    if bound:                   # the server never lifts a bound: its words name fields and no --allow-large
        assert "--" not in found["text"] and "allow" not in found["text"]
        assert "or pass --allow-large to run it anyway" in found["cli_text"]


RAW_BAD = [
    (b'{"cone_angle_deg": NaN}', "cone_angle_deg", "finite"),
    (b'{"cone_angle_deg": Infinity}', "cone_angle_deg", "finite"),
    (b'{"outer": {"base_side_mm": -Infinity}, "inner": {}}', "outer.base_side_mm", "finite"),
    (b'{"cone_angle_deg": 1e999}', "cone_angle_deg", "finite"),
    (b'{"cone_angle_deg": ', "body", "not valid JSON"),
    (b'[1, 2]', "body", "valid dictionary"),
    (b'', "body", ""),
    (b'{"n_layers": 1' + b'0' * 5000 + b'}', "body", "not JSON"),        # beyond Python's int parsing limit
]


@pytest.mark.parametrize("raw,field,words", RAW_BAD, ids=lambda v: v[:30] if isinstance(v, bytes) else None)
def test_bodies_that_are_not_numbers_are_refused_in_the_same_shape(client, raw, field, words):
    reply = client.post("/api/pattern", content=raw, headers={"content-type": "application/json"})
    assert reply.status_code == 422
    problem = reply.json()
    assert problem["field"] == field and words in problem["message"]
    assert set(problem) == {"parameter", "field", "message", "feasible", "text", "errors"}


@pytest.mark.parametrize("path,body,field", [
    ("info", {"cone_angle_deg": "35"}, "cone_angle_deg"),
    ("info", {"n_sides": 6.5}, "n_sides"),
    ("info", {"n_layers": True}, "n_layers"),
    ("info", {"cone_angel_deg": 35}, "cone_angel_deg"),
    ("info", {"outer": {"tuck_mm": "five"}, "inner": {}}, "outer.tuck_mm"),
    ("info", {"theta_rule": "circle"}, "theta_rule"),
    ("pattern", {"profile": "lazer"}, "profile"),
    ("pattern", {"formats": []}, "formats"),
    ("pattern", {"formats": ["pdf"]}, "formats[0]"),
    ("pattern", {"perforation_mm": [2]}, "perforation_mm[1]"),
    ("design", {}, "stiffness_N_per_m"),
    ("design", {"stiffness_N_per_m": None}, "stiffness_N_per_m"),
    ("stiffness", {"calibration": {}}, "calibration.points"),
    ("stiffness", {"model": "guess"}, "model"),
    ("stiffness", {"springs": 10**9}, "springs"),
    ("workspace", {"d_mm": "wide"}, "d_mm"),
])
def test_wrong_types_missing_and_unknown_fields_name_the_field(client, path, body, field):
    reply = client.post(f"/api/{path}", json=body)
    assert reply.status_code == 422, reply.text
    problem = reply.json()
    assert problem["field"] == field, problem
    assert problem["text"].startswith(problem["parameter"] + ": ")


def test_a_file_the_job_did_not_make_is_404_with_the_list(client):
    reply = client.post("/api/pattern/files/rebo-outer.dxf", json={"cone_angle_deg": 30})
    assert reply.status_code == 404
    assert "rebo-single.dxf" in reply.json()["message"]


def test_a_huge_body_is_refused_before_it_is_read(client):
    reply = client.post("/api/info", content=b'{"preset": "' + b"x" * (2 << 20) + b'"}',
                        headers={"content-type": "application/json"})
    assert reply.status_code == 413 and reply.json()["field"] == "body"


# --------------------------------------------------------------------------- schema and cache

UNITLESS = {"n_sides", "n_layers", "springs", "stacked", "hookean_fraction", "curve_points", "top", "pick", "count",
            "order", "mesh_resolution", "path_level", "cycle"}
UNIT_ENDINGS = ("_mm", "_deg", "_N_per_m", "_N_m", "_percent")


def test_every_number_in_a_request_names_its_unit(client):
    schema = ok(client.get("/openapi.json"))
    assert schema["paths"]["/api/pattern"]["post"]["responses"]["422"]
    for name, model in schema["components"]["schemas"].items():
        if not name.endswith("In") and name != "LayerFields":
            continue
        for field, spec in model.get("properties", {}).items():
            types = {s.get("type") for s in spec.get("anyOf", [spec])} | {spec.get("type")}
            if types & {"number", "integer"} or field.endswith("_mm"):
                assert field.endswith(UNIT_ENDINGS) or field in UNITLESS, f"{name}.{field}"


def test_the_cache_answers_a_repeat_and_computes_concurrent_asks_once(client):
    cache = client.app.state.cache
    body = {"cone_angle_deg": 33.25, "formats": ["svg"]}
    before = cache.stats()
    first = client.post("/api/pattern", json=body).json()
    second = client.post("/api/pattern", json=body).json()
    after = cache.stats()
    assert first == second
    assert after["misses"] == before["misses"] + 1 and after["hits"] == before["hits"] + 1

    calls = []
    gate = threading.Event()

    def slow():
        calls.append(1)
        gate.wait(5)
        from rebo_fold import jobs, preset

        return jobs.info(preset("juggler"))

    small = ResultCache()
    answers = []
    threads = [threading.Thread(target=lambda: answers.append(small.get("k", slow))) for _ in range(8)]
    for t in threads:
        t.start()
    gate.set()
    for t in threads:
        t.join()
    assert len(calls) == 1 and len(answers) == 8 and all(a is answers[0] for a in answers)


def test_the_cache_drops_the_least_recently_used_past_its_size():
    from rebo_fold import jobs
    from rebo_fold.pattern.spec import ReboSpec
    from rebo_fold.server.cache import held_bytes

    one = jobs.pattern(ReboSpec(cone_angle=30), formats=["svg"])
    cache = ResultCache(max_bytes=int(2.5 * held_bytes(one)))
    for key in ("a", "b", "c"):
        cache.get(key, lambda: one)
    assert cache.stats()["entries"] == 2
    cache.get("b", lambda: one)
    assert cache.stats()["hits"] == 1
    cache.get("a", lambda: one)                   # was dropped: computed again
    assert cache.stats()["misses"] == 4


def test_the_page_and_the_docs_load_nothing_from_outside(client):
    import re

    from rebo_fold.server.page import STATIC

    for page in ("/", "/docs"):
        html = client.get(page).text
        refs = re.findall(r'(?:src|href)="([^"]*)"', html) + re.findall(r"url: '([^']*)'", html)
        assert refs, page
        for ref in refs:
            assert ref.startswith("data:") or (ref.startswith("/") and not ref.startswith("//")), (page, ref)
            if not ref.startswith("data:"):
                assert client.get(ref).status_code == 200, ref
    for own in STATIC.iterdir():                        # the page's own script and stylesheet name no host
        assert not re.search(r"(https?:)?//[\w.-]+\.\w+/", own.read_text()), own.name


def test_concurrent_requests_get_the_bytes_a_lone_request_gets():
    """Jobs run on the server's worker threads side by side; none may disturb another's output."""
    from concurrent.futures import ThreadPoolExecutor

    import httpx

    from rebo_fold.server.background import serve_in_background

    bodies = [{"cone_angle_deg": 30 + i, "formats": ["svg", "dxf", "png"]} for i in range(6)]
    with serve_in_background() as url:
        def fetch(body):
            return httpx.post(url + "api/pattern/files/rebo-single.png", json=body, timeout=120).content

        with ThreadPoolExecutor(6) as pool:
            together = list(pool.map(fetch, bodies))
    with TestClient(create_app(), base_url="http://127.0.0.1") as alone:
        assert together == [alone.post("/api/pattern/files/rebo-single.png", json=b).content for b in bodies]


# --------------------------------------------------------------------------- Host and Origin

@pytest.mark.parametrize("headers, status, parameter", [
    ({"Host": "evil.example.com"}, 421, "host"),                 # DNS rebinding: a foreign name for 127.0.0.1
    ({"Host": "evil.example.com:8000"}, 421, "host"),
    ({"Host": "bad host"}, 400, "host"),
    ({"Host": "127.0.0.1", "Origin": "http://evil.example.com"}, 400, "origin"),   # another site's page
    ({"Host": "127.0.0.1", "Origin": "null"}, 400, "origin"),
])
def test_foreign_hosts_and_origins_are_refused_before_any_work(client, headers, status, parameter):
    reply = client.post("/api/info", json={"preset": "juggler"}, headers=headers)
    assert reply.status_code == status and reply.json()["parameter"] == parameter, reply.text
    assert client.get("/", headers=headers).status_code == status


@pytest.mark.parametrize("headers", [{"Host": "localhost:8000"}, {"Host": "[::1]:8000"},
                                     {"Host": "127.0.0.1:8000", "Origin": "http://127.0.0.1:8000"},
                                     {"Host": "localhost", "Origin": "http://localhost:8000"}])
def test_loopback_names_and_their_own_pages_are_served(client, headers):
    assert client.post("/api/info", json={"preset": "juggler"}, headers=headers).status_code == 200


def test_an_allowed_name_is_served(monkeypatch):
    from rebo_fold.server.hosts import ENV

    monkeypatch.setenv(ENV, "0.0.0.0,lab-pc.local")
    with TestClient(create_app(), base_url="http://lab-pc.local:8000") as c:
        assert c.post("/api/info", json={"preset": "juggler"}).status_code == 200
        assert c.post("/api/info", json={"preset": "juggler"}, headers={"Host": "0.0.0.0"}).status_code == 421


def test_the_page_files_go_out_gzipped_with_an_etag_and_a_304_for_a_known_copy(client):
    for path, life in (("/", "no-cache"), ("/static/app.js", "no-cache"), ("/vendor/plotly.min.js", "max-age=86400")):
        plain = client.get(path, headers={"Accept-Encoding": "identity"})
        packed = client.get(path, headers={"Accept-Encoding": "gzip, br"})
        assert "content-encoding" not in plain.headers and packed.headers["content-encoding"] == "gzip"
        assert packed.content == plain.content                  # httpx undoes the gzip
        assert int(packed.headers["content-length"]) < 0.5 * len(plain.content)
        assert packed.headers["cache-control"] == life and packed.headers["vary"] == "Accept-Encoding"
        again = client.get(path, headers={"If-None-Match": packed.headers["etag"], "Accept-Encoding": "gzip"})
        assert again.status_code == 304 and not again.content
        assert packed.headers["etag"] != plain.headers["etag"]          # two representations, two tags
    assert client.get("/static/lanes.py").status_code == 404
