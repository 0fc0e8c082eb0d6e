"""`rebo info`, `rebo presets` and `rebo pattern`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ..choices import Part, Profile
from .app import app
from .output import echo_json, out_folder, print_files, warn, write_bundle
from .progress import progress
from .spec_options import AllowLargeOpt, DesignFlags, ForceOpt, JsonOpt, QuietOpt, takes_design


@app.command()
@takes_design
def info(
    design: DesignFlags = DesignFlags(),
    as_json: JsonOpt = False,
) -> None:
    """Print every derived quantity of a design (mm, degrees)."""
    from .. import jobs
    from ..formats.text import format_report

    result = jobs.info(design.resolve())
    warn(result)
    if as_json:
        echo_json(result.report)
    else:
        typer.echo(format_report(dict(result.report)))


@app.command()
def presets(as_json: JsonOpt = False) -> None:
    """List the built-in designs and whether each can be built."""
    from .. import jobs

    rows = jobs.presets().values
    if as_json:
        echo_json(rows)
        return
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        typer.echo(f"{r['name']:<{width}}  {r['description']}")
        if r["status"] != "ok":
            typer.echo(f"{'':<{width}}  {r['status']}")


@app.command()
@takes_design
def pattern(
    design: DesignFlags = DesignFlags(),
    part: Annotated[Part, typer.Option("--part", help="Which layers.")] = Part.BOTH,
    fmt: Annotated[str, typer.Option("--format", help="Comma list of svg,dxf,fold,png.")] = "svg,dxf,fold",
    profile: Annotated[Profile, typer.Option("--profile", help="Colour/line profile of SVG and DXF.")] = Profile.LASER,
    out: Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)] = Path("out/pattern"),
    force: ForceOpt = False,
    preview: Annotated[bool, typer.Option("--preview", help="Also write a PNG preview per part.")] = False,
    perforate: Annotated[Optional[str], typer.Option("--perforate", help="Perforated scores CUT/BRIDGE mm, e.g. 2/1.")]
        = None,
    kerf: Annotated[Optional[float], typer.Option("--kerf", help="Laser kerf, mm (cuts offset by kerf/2) (default 0).")]
        = None,
    margin: Annotated[Optional[float], typer.Option("--margin", help="Blank border, mm (default 5).")] = None,
    label: Annotated[bool, typer.Option("--label/--no-label", help="Engrave a spec label.")] = True,
    glue_marks: Annotated[bool, typer.Option("--glue-marks/--no-glue-marks", help="Mark the glue area.")] = True,
    allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """Write crease patterns (SVG, DXF, FOLD; PNG with --preview) and a manifest."""
    from .. import jobs
    from ..choices import PatternFormat
    from ..jobs.flat import drawing_options
    from ..jobs.inputs import choice_list, cut_bridge

    out_folder(out)
    chosen = design.resolve()
    formats = choice_list(fmt, PatternFormat, "--format") + ([PatternFormat.PNG] if preview else [])
    options = drawing_options(kerf=kerf, margin=margin, perforation=cut_bridge(perforate), label=label,
                              glue_marks=glue_marks)
    with progress(quiet) as report:
        result = jobs.pattern(chosen, part=part, formats=formats, profile=profile, options=options,
                              stem=design.preset or "rebo", progress=report, allow_large=allow_large)
    warn(result)
    print_files(result, out, write_bundle(result, out, force), "format", "part")
