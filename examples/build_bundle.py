"""Build the example fabrication bundle and draw the pictures of docs/fabrication.md.

Run:  python examples/build_bundle.py [--out build/juggler-lab]
Writes docs/img/fabrication-sheet.png (a nested paper sheet),
docs/img/fabrication-plates.png (the acrylic sheet with the juggler's plates)
and docs/img/fabrication-tile.png (one page of the paper sheet's tiled A4
PDF); with --out also the whole bundle (as `rebo build examples/project.toml
--out DIR` would).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rebo_fold import jobs
from rebo_fold.fabrication.pdf import figure_png, tile_figure
from rebo_fold.fabrication.preview import sheet_png
from rebo_fold.fabrication.project import load_project
from rebo_fold.fabrication.tiles import tile_grid
from rebo_fold.outputs import atomic_write, write_result

HERE = Path(__file__).resolve().parent
IMG = HERE.parent / "docs" / "img"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="also write the bundle to this folder")
    ap.add_argument("--force", action="store_true", help="overwrite an existing bundle")
    args = ap.parse_args()
    project = load_project(HERE / "project.toml")
    result = jobs.build(project, progress=lambda m: print("build:", m))
    build = result.values
    sheet = build.sheets[0]
    atomic_write(IMG / "fabrication-sheet.png", sheet_png(sheet.drawing, width_px=1400))
    plates = next(s for s in build.sheets if s.material == "acrylic-3mm")
    atomic_write(IMG / "fabrication-plates.png", sheet_png(plates.drawing, width_px=900))
    opt = project.output
    tiles = tile_grid(sheet.drawing.width, sheet.drawing.height, opt.tile_paper, opt.tile_overlap,
                      opt.printer_margin)
    page = tiles[min(1, len(tiles) - 1)]
    fig = tile_figure(sheet.drawing, page, tiles, opt.tile_overlap,
                      f"{project.name} {sheet.material} sheet 1/{sheet.count}")
    atomic_write(IMG / "fabrication-tile.png", figure_png(fig, dpi=90))
    print(f"wrote {IMG / 'fabrication-sheet.png'}, {IMG / 'fabrication-plates.png'} and "
          f"{IMG / 'fabrication-tile.png'}")
    for material, layout in build.layouts.items():
        print(f"{material}: {layout.sheet_count} sheet(s), {len(layout.placements)} parts, "
              f"nesting {layout.strategy}")
    if args.out:
        print(write_result(result, args.out, force=args.force))


if __name__ == "__main__":
    main()
