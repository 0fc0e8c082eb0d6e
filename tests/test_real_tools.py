"""Open the written files in real tools (skipped where one is not installed, failed instead under
REBO_REQUIRE_ALL=1).

FOLD files go through the reference FOLD library (npm ``fold``): it must
rebuild our faces from the edges alone and convert the file to ORIPA.

Inkscape is the reference SVG reader for laser and plotter users: the page
must come out at the document's true millimetre size and the drawing at the
pattern's size, in both the mm and the 0.1 mm (simulator) user units.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
from optional_parts import FOLD_JS_MODULES, missing, program

from rebo_fold.formats import export
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.spec import ReboSpec

PX_PER_MM = 96 / 25.4


@pytest.mark.parametrize("profile", ["laser", "simulator", "print"])
def test_inkscape_reads_true_size(tmp_path, profile):
    INKSCAPE = program("inkscape", "inkscape")
    pat = build_pattern(ReboSpec())
    path = export(pat, tmp_path / f"p-{profile}.svg", profile=profile)
    out = subprocess.run([INKSCAPE, "--query-width", "--query-height", str(path)], capture_output=True,
                         text=True, timeout=120, check=True).stdout.split()
    width_mm = float(out[0]) / PX_PER_MM           # visible bounding box, strokes included
    assert width_mm == pytest.approx(pat.width, abs=0.35)
    png = tmp_path / "p.png"
    subprocess.run([INKSCAPE, str(path), "--export-type=png", f"--export-filename={png}", "--export-dpi=254"],
                   capture_output=True, timeout=120, check=True)
    from PIL import Image

    w_px, _ = Image.open(png).size                  # whole page at 10 px per mm
    assert w_px / 10 == pytest.approx(pat.width + 10, abs=0.2)


def _fold_js() -> str:
    """NODE_PATH for the npm `fold` library (.ci/run installs it into .ci/node), or skip/fail."""
    node = program("node", "fold_js")
    ok = subprocess.run([node, "-e", "require.resolve('fold')"], capture_output=True,
                        env={**os.environ, "NODE_PATH": str(FOLD_JS_MODULES)})
    if ok.returncode != 0:
        missing("fold_js", f"node cannot load it from {FOLD_JS_MODULES}")
    return str(FOLD_JS_MODULES)


def test_reference_fold_library_rebuilds_our_faces_and_converts_to_oripa(tmp_path):
    FOLD_JS = _fold_js()
    pat = build_pattern(ReboSpec())
    path = export(pat, tmp_path / "p.fold")
    script = Path(__file__).resolve().parent / "tools" / "fold_js_check.js"
    out = subprocess.run([shutil.which("node"), str(script), str(path)], capture_output=True, text=True,
                         timeout=60, check=True, env={**os.environ, "NODE_PATH": FOLD_JS}).stdout
    seen = json.loads(out)
    assert seen["rebuilt"] == seen["ours"] == len(pat.faces_vertices)   # same planar faces from our edges
    assert seen["opx_lines"] == seen["edges"] == len(pat.edges_vertices)
    # the library renumbers our per-edge classes with the edges it keeps (they are named edges_...)
    kept = [c for i, c in enumerate(pat.class_names().tolist()) if i % 3 != 0]
    assert seen["kept_edges"] == len(kept) and seen["kept_classes"] == kept


def test_inkscape_reads_a_plate_with_true_circles_and_arcs_at_true_size(tmp_path):
    from rebo_fold.assembly.plates import plate_layout
    from rebo_fold.assembly.robot import RobotSpec
    from rebo_fold.formats.drawing import plate_drawing
    from rebo_fold.formats.layers import PROFILES
    from rebo_fold.formats.svg import drawing_to_svg

    INKSCAPE = program("inkscape", "inkscape")
    layout = plate_layout(RobotSpec(), "top")
    path = tmp_path / "top-plate.svg"
    path.write_bytes(drawing_to_svg(plate_drawing(layout), PROFILES["laser"]))

    def width_mm(element: str) -> float:
        out = subprocess.run([INKSCAPE, f"--query-id={element}", "--query-width", str(path)], capture_output=True,
                             text=True, timeout=120, check=True).stdout
        return float(out.split()[0]) / PX_PER_MM        # visible bounding box, the hairline included

    x0, _, x1, _ = layout.bounds                        # the outline's arcs reach the bounds
    assert width_mm("outline") == pytest.approx(x1 - x0, abs=0.05)
    assert width_mm("sensor-outline") == pytest.approx(RobotSpec().sensor.diameter, abs=0.05)
