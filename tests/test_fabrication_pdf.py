"""True-size and tiled PDFs: page count and page size parsed from the bytes, tiles cover the
sheet with the stated overlap, the same sheet gives the same bytes; the job sheet says what it must."""

from __future__ import annotations

import re

import pytest
from shapely.geometry import box
from shapely.ops import unary_union

from rebo_fold.fabrication.beds import PAPERS
from rebo_fold.fabrication.bundle import build_bundle
from rebo_fold.fabrication.project import project_from_dict
from rebo_fold.fabrication.tiles import alignment_marks, tile_grid

PT = 72 / 25.4


def pdf_pages(data: bytes) -> list[tuple[float, float]]:
    """Page sizes in mm, one per /Type /Page object (not /Pages)."""
    assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
    objs = re.findall(rb"/Type /Page\b(?!s).*?/MediaBox \[ ?([\d.]+) ([\d.]+) ([\d.]+) ([\d.]+) ?\]", data, re.S)
    return [((float(x1) - float(x0)) / PT, (float(y1) - float(y0)) / PT) for x0, y0, x1, y1 in objs]


@pytest.mark.parametrize("w, h, paper, overlap", [(600, 400, "a4", 10), (609.6, 304.8, "letter", 15),
                                                  (150, 100, "a4", 10), (495, 279, "letter", 0)])
def test_tiles_cover_the_sheet_with_the_stated_overlap(w, h, paper, overlap):
    tiles = tile_grid(w, h, PAPERS[paper], overlap, margin=12)
    regions = {(t.row, t.col): t for t in tiles}
    cover = unary_union([box(t.x0, t.y0, t.x1, t.y1) for t in tiles])
    assert cover.contains(box(0, 0, w, h))
    for t in tiles:
        assert t.x1 - t.x0 == pytest.approx(t.page.width - 24) and t.y1 - t.y0 == pytest.approx(t.page.height - 24)
        right, below = regions.get((t.row, t.col + 1)), regions.get((t.row + 1, t.col))
        if right:
            assert t.x1 - right.x0 == pytest.approx(overlap)
        if below:
            assert below.y1 - t.y0 == pytest.approx(overlap)
    # every alignment mark is printed on at least two pages
    for x, y in alignment_marks(tiles, overlap):
        on = sum(t.x0 <= x <= t.x1 and t.y0 <= y <= t.y1 for t in tiles)
        assert on >= 2
    # the paper is turned when that needs fewer pages
    other = tile_grid(w, h, PAPERS[paper].__class__("x", PAPERS[paper].height, PAPERS[paper].width), overlap, 12)
    assert len(tiles) <= len(other)


@pytest.fixture(scope="module")
def juggler_build():
    project = project_from_dict({"project": {"name": "pdf-test"},
                                 "parts": [{"preset": "juggler", "count": 4}],
                                 "materials": {"yupo": {"thickness": 0.2, "areal_density": 250}},
                                 "output": {"formats": ["pdf", "tiled"], "tile_paper": "letter"}})
    return project, build_bundle(project)


def test_true_size_and_tiled_pdfs_have_the_expected_pages(juggler_build):
    _project, b = juggler_build
    files = {f.path: f.data for f in b.outputs.files}
    meta = {f.path: f.meta for f in b.outputs.files}
    assert b.sheets
    for sh in b.sheets:
        pages = pdf_pages(files[sh.files["pdf"]])
        assert len(pages) == 1
        assert pages[0] == pytest.approx((sh.drawing.width, sh.drawing.height), abs=1e-6)
        tiles = tile_grid(sh.drawing.width, sh.drawing.height, PAPERS["letter"], 10, 12)
        tiled = pdf_pages(files[sh.files["tiled"]])
        assert len(tiled) == len(tiles) == meta[sh.files["tiled"]]["pages"] > 1
        assert all(p == pytest.approx((tiles[0].page.width, tiles[0].page.height), abs=1e-6) for p in tiled)
    # no creation date and a fixed producer: nothing that changes from run to run
    assert b"/CreationDate" not in files[b.sheets[0].files["pdf"]]


def test_second_build_is_byte_identical(juggler_build):
    project, first = juggler_build
    second = build_bundle(project)
    assert [(f.path, f.data) for f in first.outputs.files] == [(f.path, f.data) for f in second.outputs.files]
    assert first.outputs.extra == second.outputs.extra


def test_job_sheet_lists_materials_operations_folding_and_stiffness(juggler_build):
    _, b = juggler_build
    text = next(f.data for f in b.outputs.files if f.path.endswith("jobsheet.md")).decode()
    for needle in ("OUTSIDE of the tube", "| yupo | 0.2 |", "| 1 | LABEL |", "| 5 | CUT | #FF0000 |",
                   "Folding order", "glue area", "Slide the inner tube", "predicted stiffness: 1037 N/m"):
        assert needle in text, needle
    # part masses come from the outline areas and the areal density
    area = sum(p.area * p.count for p in b.parts.values())
    assert f"| {area * 1e-6 * 250:.1f} |" in text
    pdf = next(f.data for f in b.outputs.files if f.path.endswith("jobsheet.pdf"))
    assert len(pdf_pages(pdf)) >= 1
