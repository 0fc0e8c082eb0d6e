"""`rebo build`: a fabrication bundle (nested sheets, PDFs, job sheet, manifest, zip)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app
from .output import out_folder, print_files, write_bundle
from .progress import progress
from .spec_options import AllowLargeOpt, DesignFlags, ForceOpt, QuietOpt, takes_design


@app.command()
@takes_design
def build(
    project_file: Annotated[Optional[Path], typer.Argument(
        help="Project TOML file (parts, materials, machine, output). Without it, one design from "
             "--preset/--spec/flags.", show_default=False, dir_okay=False)] = None,
    design: DesignFlags = DesignFlags(),
    count: Annotated[int, typer.Option("--count", help="Copies of the design (without a project file).")] = 1,
    bed: Annotated[Optional[str], typer.Option("--bed", help="Bed: laser-600x400, laser-12x24in, hobby-495x279, "
                                                            "a4, letter or WxH in mm.")] = None,
    profile: Annotated[Optional[str], typer.Option("--profile", help="Sheet profile: laser or print.")] = None,
    kerf: Annotated[Optional[float], typer.Option("--kerf", help="Laser kerf, mm.")] = None,
    perforate: Annotated[Optional[str], typer.Option("--perforate", help="Perforated scores CUT/BRIDGE mm.")] = None,
    margin: Annotated[Optional[float], typer.Option("--margin", help="Sheet margin, mm.")] = None,
    gap: Annotated[Optional[float], typer.Option("--gap", help="Gap between parts, mm (> 0).")] = None,
    paper: Annotated[Optional[str], typer.Option("--paper", help="Paper of the tiled PDF: a4 or letter.")] = None,
    overlap: Annotated[Optional[float], typer.Option("--overlap", help="Overlap of tiled pages, mm.")] = None,
    fmt: Annotated[Optional[str], typer.Option("--format", help="Comma list of svg,dxf,pdf,tiled,png.")] = None,
    out: Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)] = Path("out/build"),
    force: ForceOpt = False,
    zip_: Annotated[bool, typer.Option("--zip", help="Also write one .zip of the whole bundle.")] = False,
    allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """Nest every part on the cutter's sheets and write SVG, DXF, true-size and tiled PDFs, a job sheet
    and a manifest (mm)."""
    from .. import jobs
    from ..jobs.fabricate import project_from

    out_folder(out)
    project = project_from(project_file, preset=design.preset, spec_file=design.spec, count=count, bed=bed,
                           profile=profile, kerf=kerf, perforate=perforate, margin=margin, gap=gap, paper=paper,
                           overlap=overlap, formats=fmt, zip=zip_, changes=dict(design.fields))
    with progress(quiet) as report:
        result = jobs.build(project, progress=report, allow_large=allow_large)
    print_files(result, out, write_bundle(result, out, force), "format")
    for row in result.report["summary"]:
        w, h = row["sheet_mm"]
        typer.echo(f"{row['material']}: {row['sheets']} sheet(s) of {w:g} x {h:g} mm, "
                   f"{row['parts']} part(s), material use {row['use_percent']:.1f} %")
