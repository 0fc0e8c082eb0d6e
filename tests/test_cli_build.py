"""`rebo build` end to end: the bundle, its manifest, --force, --zip, byte identity, bad input."""

from __future__ import annotations

import hashlib
import json
import zipfile

import ezdxf
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app

runner = CliRunner()

PROJECT = """
[project]
name = "bench"

[machine]
bed = "hobby-495x279"
gap = 2

[materials.yupo]
thickness = 0.2

[[parts]]
preset = "juggler"
count = 2

[[parts]]
name = "spare"
count = 1
[parts.spec]
cone_angle = 40

[output]
formats = ["svg", "dxf", "pdf"]
"""


def digest(folder):
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_build_preset_juggler_is_the_whole_kit_and_a_byte_identical_zip(tmp_path):
    """`--preset juggler --count 1` is one robot: 3 tabbed springs (outer and inner sheets) on paper,
    a bottom and a top plate on 3 mm acrylic, in one bundle, manifest and job sheet (--count N robots:
    test_fabrication_project counts N = 2)."""
    out = tmp_path / "b"
    args = ["build", "--preset", "juggler", "--count", "1", "--out", str(out), "--zip"]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    manifest = json.loads((out / "manifest.json").read_text())
    materials = {m["name"]: m for m in manifest["materials"]}
    assert set(materials) == {"paper", "acrylic-3mm"} and materials["acrylic-3mm"]["thickness_mm"] == 3
    formats = sorted(f["format"] for f in manifest["files"])
    assert formats.count("svg") == formats.count("dxf") == sum(m["sheets"] for m in materials.values()) >= 2
    assert {"markdown", "zip"} <= set(formats) and "printed side" in manifest["printed_side"]
    for f in manifest["files"]:
        assert (out / f["path"]).is_file()
    placed: dict[tuple[str, str], int] = {}
    for s in manifest["sheets"]:
        for p in s["placements"]:
            placed[(s["material"], p["part"])] = placed.get((s["material"], p["part"]), 0) + 1
    assert placed == {("paper", "juggler-outer"): 3, ("paper", "juggler-inner"): 3,
                      ("acrylic-3mm", "juggler-bottom-plate"): 1, ("acrylic-3mm", "juggler-top-plate"): 1}
    parts = {p["name"]: p for p in manifest["parts"]}
    assert parts["juggler-outer"]["mount_tabs"]["count"] == 3 and parts["juggler-top-plate"]["kind"] == "plate"
    # the acrylic sheet's DXF: every plate hole a true circle, every outline three arcs
    acrylic = next(s for s in manifest["sheets"] if s["material"] == "acrylic-3mm")
    doc = ezdxf.readfile(out / acrylic["files"]["dxf"])
    assert not doc.audit().has_errors
    msp = doc.modelspace()
    per_robot = 3 + 3 * 4 + 3 + 1                   # tendon and motor holes (bottom), tendon and wire (top)
    assert len(msp.query("CIRCLE[layer=='CUT']")) == per_robot
    outlines = [e for e in msp.query("LWPOLYLINE[layer=='CUT']") if e.closed and e.has_arc]
    assert len(outlines) == 2 and all(sum(v.dxftype() == "ARC" for v in e.virtual_entities()) == 3
                                      for e in outlines)
    sheet = (out / "juggler-jobsheet.md").read_text()
    assert "### acrylic-3mm (3 mm)" in sheet and "MOUNTAIN" not in sheet.split("### acrylic-3mm (3 mm)")[1] \
        .split("Test score power")[0]
    with zipfile.ZipFile(out / "juggler.zip") as zf:
        names = zf.namelist()
        assert "juggler/manifest.json" in names and all(n.startswith("juggler/") for n in names)
        assert {i.date_time for i in zf.infolist()} == {(1980, 1, 1, 0, 0, 0)}
        assert zf.read("juggler/juggler-jobsheet.md") == (out / "juggler-jobsheet.md").read_bytes()
    first = digest(out)
    # a second run refuses to overwrite, then with --force writes the very same bytes
    again = runner.invoke(app, args)
    assert again.exit_code == 2 and "--force" in again.output
    forced = runner.invoke(app, [*args, "--force"])
    assert forced.exit_code == 0, forced.output
    assert digest(out) == first


def test_build_preset_juggler_with_spec_flags_is_just_the_springs(tmp_path):
    out = tmp_path / "s"
    res = runner.invoke(app, ["build", "--preset", "juggler", "--layers", "6", "--format", "svg", "--out", str(out)])
    assert res.exit_code == 0, res.output
    manifest = json.loads((out / "manifest.json").read_text())
    assert [m["name"] for m in manifest["materials"]] == ["paper"]
    assert sorted(p["name"] for p in manifest["parts"]) == ["juggler-inner", "juggler-outer"]


def test_build_project_file_and_progress(tmp_path):
    path = tmp_path / "job.toml"
    path.write_text(PROJECT)
    out = tmp_path / "out"
    res = runner.invoke(app, ["build", str(path), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "material use" in res.output and "nesting" not in res.stderr    # no progress when piped
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["machine"]["bed"] == "hobby-495x279" and manifest["machine"]["gap_mm"] == 2
    assert any(f["path"].endswith("true-size.pdf") for f in manifest["files"])
    assert not any("tiled" in f["path"] for f in manifest["files"])


@pytest.mark.parametrize("text, flags, key", [
    ("[[parts]]\npreset = 'juggler'\ncount = -1\n", [], "parts[0].count"),
    ("[[parts]]\npreset = 'specimen-15'\n", [], "parts[0].cone_angle"),
    ("[[parts]]\npreset = 'juggler'\n[machine]\nbed = 'a4'\nmargin = 60\n", [], "part juggler-outer"),
    ("[[parts]]\npreset = 'juggler'\n[machine]\nbeds = 'a4'\n", [], "machine.beds"),
    ("[[parts]\n", [], "project"),
    ("[[parts]]\npreset = 'juggler'\n", ["--bed", "3x"], "--bed"),
    ("[[parts]]\npreset = 'juggler'\n", ["--gap", "0"], "--gap"),
    ("[[parts]]\npreset = 'juggler'\n", ["--preset", "juggler"], "--preset"),
])
def test_bad_project_is_one_line_exit_2_and_writes_nothing(tmp_path, text, flags, key):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "never"
    res = runner.invoke(app, ["build", str(path), "--out", str(out), *flags])
    assert res.exit_code == 2, res.output
    lines = [line for line in res.output.splitlines() if line.startswith("rebo: error:")]
    assert len(lines) == 1 and lines[0].startswith(f"rebo: error: {key}"), res.output
    assert not out.exists()


def test_sheet_dxf_bytes_do_not_depend_on_the_hash_seed(tmp_path):
    """ezdxf orders the CLASSES section by iterating a set; with seeds 5 and 42 the juggler's
    sheet used to swap LAYOUT and ACDBPLACEHOLDER.  Two processes, two seeds, one set of bytes."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    digests = []
    for seed in ("5", "42"):
        out = tmp_path / seed
        subprocess.run([sys.executable, "-m", "rebo_fold", "build", "--preset", "juggler", "--format", "dxf",
                        "--out", str(out)], cwd=root, check=True, capture_output=True,
                       env={**os.environ, "PYTHONHASHSEED": seed})
        digests.append(digest(out / "sheets"))
    assert digests[0] == digests[1] and len(digests[0]) >= 1
