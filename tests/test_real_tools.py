"""Open the written files in real tools where they are installed (skipped otherwise).

Inkscape is the reference SVG reader for laser and plotter users: the page
must come out at the document's true millimetre size and the drawing at the
pattern's size, in both the mm and the 0.1 mm (simulator) user units.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from rebo_fold.export import export
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.spec import ReboSpec

INKSCAPE = shutil.which("inkscape")
PX_PER_MM = 96 / 25.4


@pytest.mark.skipif(INKSCAPE is None, reason="inkscape is not installed")
@pytest.mark.parametrize("profile", ["laser", "simulator", "print"])
def test_inkscape_reads_true_size(tmp_path, profile):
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
