"""Every input gets an answer: random, extreme and non-numeric values for every numeric flag of every command.

Each example runs one command in-process in an empty folder and must end in
one of two outcome classes, and nothing else (no traceback, no exit 1, no
warning on the terminal, no hang):

* refused: exit 2, one ``rebo: error:`` line on stderr, nothing written;
* accepted: exit 0, and every file written parses (SVG as XML in mm, DXF
  through ezdxf with a clean audit, FOLD with consistent arrays, meshes re-read
  by trimesh, strict JSON, PNG/PDF/zip signatures, CSV of even rows).

``HYPOTHESIS_PROFILE=long`` runs many more examples (see the closing note of
the robustness issue); the default profile keeps CI within a few minutes.
With ``REBO_PROPERTY_LOG=FILE`` every example appends ``outcome seconds args``
to FILE, for counting outcome classes and finding the slowest accepted job.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
import time
import warnings
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from rebo_fold.cli import app

settings.register_profile("ci", max_examples=12, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=400, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

EXAMPLE_SECONDS = 60          # no accepted or refused example may take longer (a hang is a failure)

NASTY = ["0", "-0", "-1", "1e308", "-1e308", "5e-324", "2.2250738585072014e-308", "1e-308", "nan", "-nan",
         "inf", "-inf", "1e99999", "abc", "", "1,5", "0x10", "9223372036854775808", " 3 "]


def real(lo: float, hi: float) -> st.SearchStrategy[str]:
    """A number as the user types it: mostly plausible, sometimes hostile."""
    plausible = st.floats(lo, hi, allow_nan=False, allow_infinity=False).map(lambda v: f"{v:.6g}")
    return st.one_of(plausible, plausible, plausible, st.sampled_from(NASTY))


def count(lo: int, hi: int) -> st.SearchStrategy[str]:
    return st.one_of(st.integers(lo, hi).map(str), st.integers(lo, hi).map(str),
                     st.sampled_from(["0", "-1", "1.5", "x", "9223372036854775808", "100000000"]))


def choice(*names: str) -> st.SearchStrategy[str]:
    return st.one_of(st.sampled_from(names), st.sampled_from(["", "nope", names[0].upper()]))


SPEC = {
    "--sides": count(3, 12), "--layers": count(1, 12), "--layer-height": real(2, 20), "--cone-angle": real(10, 70),
    "--base-side": real(5, 40), "--tuck": real(0, 10), "--thickness": real(0.05, 0.6), "--glue-tab": real(1, 10),
    "--theta-rule": choice("exact", "paper"),
}
JUGGLER = {"--d": real(20, 60), "--l-max": real(60, 120), "--l-min": real(40, 90), "--pulley-radius": real(5, 20),
           "--stiffness": real(300, 3000), "--torque-limit": real(0.05, 0.5)}
COMMANDS: dict[str, tuple[list[str], dict[str, st.SearchStrategy[str]], list[str]]] = {
    # name: (fixed args, flag strategies, extra switches sometimes added)
    "info": (["info"], SPEC, ["--json"]),
    "pattern": (["pattern", "--out", "o"], {**SPEC, "--kerf": real(0, 0.5), "--margin": real(0, 20),
                                          "--perforate": st.tuples(real(0.2, 5), real(0.2, 5)).map("/".join),
                                          "--format": choice("svg", "dxf", "fold", "png", "svg,dxf"),
                                          "--profile": choice("laser", "simulator", "print"),
                                          "--part": choice("single", "both")}, ["--no-label", "--preview"]),
    "fold": (["fold", "--out", "o", "--format", "stl,glb,fold", "--no-preview"],
             {**SPEC, "--layers": count(1, 4), "--part": choice("single", "both")}, ["--caps", "--no-solid", "--json"]),
    "preview": (["preview", "--out", "o"], {**SPEC, "--layers": count(1, 3),
                                           "--views": choice("side", "top,sections", "isometric")}, []),
    "stiffness": (["stiffness"], {**SPEC, "--springs": count(1, 5), "--stacked": count(1, 5),
                                  "--hookean-fraction": real(0.3, 0.95), "--plot": st.just("k.png")}, ["--json"]),
    # the physics shell model on one layer (a solve of seconds), and the compressed spring it draws
    "stiffness-physics": (["stiffness", "--model", "physics", "--layers", "1"],
                          {"--sides": count(4, 8), "--cone-angle": real(20, 50), "--tuck": real(0, 8),
                           "--sheet": choice("synthetic-paper-8mil", "pet-film", "card-300gsm", "polyimide-film"),
                           "--level": st.one_of(choice("fast", "1", "2", "3"), st.sampled_from(["0", "99", "x"])),
                           "--twist": choice("held", "free"), "--path": real(0.5, 3), "--springs": count(1, 5),
                           "--csv": st.just("k.csv"), "--plot": st.just("k.png")}, ["--json"]),
    "fold-stroke": (["fold", "--out", "o", "--format", "stl,fold", "--no-preview", "--layers", "1", "--level", "2"],
                    {"--stroke": real(0, 3), "--cone-angle": real(20, 50), "--sides": count(4, 8),
                     "--sheet": choice("pet-film", "card-300gsm")}, ["--nonlinear"]),
    "design": (["design"], {"--stiffness": real(250, 1100), "--max-cone-angle": real(20, 60),
                            "--max-diameter": real(20, 200), "--stroke": real(1, 80), "--layers": count(2, 16),
                            "--layer-height": real(5, 15), "--thickness": real(0.15, 0.25),
                            "--tolerance": real(0.5, 20),
                            "--grid-step": real(0.5, 5), "--top": count(1, 10), "--pick": count(1, 4),
                            "--kind": choice("single", "double", "both"), "--out": st.just("o")}, ["--json"]),
    "build": (["build", "--out", "o", "--format", "svg,dxf,pdf"],
              {**SPEC, "--count": count(1, 4), "--kerf": real(0, 0.5), "--margin": real(5, 40), "--gap": real(0.5, 10),
               "--bed": st.one_of(st.sampled_from(["a4", "letter", "laser-600x400", "600x400", "5000x5000", "3x",
                                                   "0x0", "nanxnan", "1e308x1e308"]),
                                  st.tuples(real(100, 1200), real(100, 1200)).map("x".join)),
               "--paper": choice("a4", "letter")}, ["--zip"]),
    "robot": (["robot", "--out", "o", "--no-preview"],
              {"--plate-radius": real(25, 60), "--pulley-radius": real(5, 20), "--plate-thickness": real(2, 6),
               "--l-max": real(70, 110), "--l-min": real(50, 85), "--stiffness": real(500, 2000),
               "--motor-torque": real(0.05, 0.5), "--tab-count": count(1, 6), "--tab-width": real(4, 14),
               "--tab-length": real(4, 12), "--slot-clearance": real(0.1, 0.6), "--tendon-hole": real(1, 4),
               "--bore": real(3, 8), "--kerf": real(0, 0.3), "--motor-holes": count(2, 4)}, []),
    "workspace": (["workspace"], {**JUGGLER, "--order": count(1, 24), "--mesh-resolution": count(2, 24),
                                  "--plot": st.just("w.png"), "--mesh": st.sampled_from(["w.stl", "w.glb", "w.txt"]),
                                  "--csv": st.just("w.csv"), "--out": st.just("o")}, ["--json"]),
    "trajectory": (["trajectory", "circle"],
                   {**JUGGLER, "--radius": real(1, 15), "--plane": choice("horizontal", "vertical", "vertical-yz"),
                    "--center": st.tuples(real(-5, 5), real(-5, 5), real(60, 90)).map(",".join),
                    "--period": real(0.5, 5), "--cycles": real(0.5, 3), "--rate": real(10, 500),
                    "--csv": st.just("t.csv"), "--out": st.just("o")}, ["--json"]),
    "juggle": (["juggle"], {**JUGGLER, "--precompression": real(2, 20), "--damping": real(0, 20),
                            "--restitution": real(0.2, 1.0), "--mass": real(0.1, 2), "--paddle-mass": real(0, 0.5),
                            "--start-apex": real(-5, 300), "--bounces": count(1, 30),
                            "--separation": choice("rest-length", "zero-force"),
                            "--ball": choice("shot-1kg", "medicine-450g"), "--out": st.just("o")}, ["--json"]),
}


@st.composite
def invocation(draw, name: str) -> list[str]:
    fixed, flags, switches = COMMANDS[name]
    chosen = draw(st.lists(st.sampled_from(sorted(flags)), max_size=5, unique=True))
    args = list(fixed)
    for flag in chosen:
        args += [flag, draw(flags[flag])]
    args += draw(st.lists(st.sampled_from(switches), max_size=2, unique=True)) if switches else []
    return args


def _log(outcome: str, seconds: float, args: list[str]) -> None:
    path = os.environ.get("REBO_PROPERTY_LOG")
    if path:
        with open(path, "a") as fh:
            fh.write(f"{outcome}\t{seconds:.3f}\t{json.dumps(args)}\n")


def _strict(text: str):
    def refuse(token):
        raise ValueError(f"non-strict JSON constant {token}")
    return json.loads(text, parse_constant=refuse)


def check_file(path: Path) -> None:
    """The file parses as what its suffix says."""
    data = path.read_bytes()
    suffix = path.suffix.lower()
    assert data, f"{path.name} is empty"
    if suffix == ".svg":
        root = ET.fromstring(data)
        assert root.get("width", "").endswith("mm") and root.get("height", "").endswith("mm")
    elif suffix == ".dxf":
        import ezdxf

        doc = ezdxf.read(io.StringIO(data.decode()))
        assert doc.header["$INSUNITS"] == 4 and not doc.audit().has_errors
    elif suffix == ".fold":
        d = _strict(data.decode())
        n = len(d["edges_vertices"])
        assert n == len(d["edges_assignment"]) == len(d["edges_foldAngle"]) == len(d["edges_rebo:class"])
        assert all(math.isfinite(a) for a in d["edges_foldAngle"]) and d["faces_vertices"]
    elif suffix in (".stl", ".3mf", ".obj", ".ply", ".glb"):
        import trimesh

        mesh = trimesh.load(io.BytesIO(data), file_type=suffix[1:], force="mesh")
        assert len(mesh.faces) > 0 and math.isfinite(float(mesh.vertices.sum()))
    elif suffix == ".json":
        _strict(data.decode())
    elif suffix == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    elif suffix == ".pdf":
        assert data[:5] == b"%PDF-"
    elif suffix == ".zip":
        with zipfile.ZipFile(io.BytesIO(data)) as zf:
            assert zf.testzip() is None
    elif suffix == ".csv":           # '#' lines say where the numbers come from (numpy/pandas comments)
        rows = list(csv.reader(r for r in data.decode().splitlines() if r and not r.startswith("#")))
        assert len(rows) >= 2 and len({len(r) for r in rows}) == 1
    elif suffix == ".md":
        data.decode()
    else:
        raise AssertionError(f"unexpected output {path.name}")


def run_and_classify(args: list[str]) -> str:
    """Run one invocation in an empty folder; 'refused' or 'accepted', or an AssertionError saying why not."""
    with tempfile.TemporaryDirectory() as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            t = time.perf_counter()
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")           # every warning, not just its first time in the process
                res = CliRunner().invoke(app, args)
            took = time.perf_counter() - t
        finally:
            os.chdir(cwd)
        assert took < EXAMPLE_SECONDS, f"{args} took {took:.0f} s"
        _log("accepted" if res.exit_code == 0 else "refused" if res.exit_code == 2 else f"exit-{res.exit_code}",
             took, args)
        assert res.exception is None or isinstance(res.exception, SystemExit), \
            f"{args} raised {type(res.exception).__name__}: {res.exception}"
        assert "Warning" not in res.stderr and "Traceback" not in res.output, f"{args}:\n{res.stderr}"
        assert not caught, f"{args} warned: {[str(w.message) for w in caught][:3]}"
        written = sorted(p for p in Path(tmp).rglob("*") if p.is_file())
        if res.exit_code == 2:
            lines = res.stderr.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("rebo: error: "), f"{args}:\n{res.stderr}"
            assert not lines[0].rstrip().endswith(":"), f"{args}: a refusal that says nothing: {lines[0]!r}"
            assert written == [], f"{args} refused but wrote {[p.name for p in written]}"
            return "refused"
        assert res.exit_code == 0, f"{args} exited {res.exit_code}:\n{res.output}"
        if "--json" in args:
            _strict(res.stdout)
        for path in written:
            check_file(path)
        return "accepted"


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_input_gets_an_answer(name):
    @given(invocation(name))
    def one(args):
        run_and_classify(args)

    one()


def test_the_classifier_can_fail():
    with pytest.raises(AssertionError):
        check_file_from_bytes("x.fold", b'{"edges_vertices": [[0, 1]], "edges_assignment": [], '
                                        b'"edges_foldAngle": [NaN], "edges_rebo:class": [], "faces_vertices": []}')
    with pytest.raises(AssertionError):
        check_file_from_bytes("x.csv", b"a,b\n1\n")
    assert run_and_classify(["info", "--cone-angle", "nan"]) == "refused"
    assert run_and_classify(["info", "--cone-angle", "35"]) == "accepted"


def check_file_from_bytes(name: str, data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(data)
        try:
            check_file(path)
        except ValueError as exc:           # strict JSON refusing NaN counts as a failed check
            raise AssertionError(str(exc)) from exc
