"""`rebo fold` (folded meshes, printable solids, FOLD, previews) and `rebo preview`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ..choices import FoldFormat, Part, View, names
from .app import app
from .output import echo_json, out_folder, print_files, warn, write_bundle
from .progress import progress
from .spec_options import AllowLargeOpt, DesignFlags, ForceOpt, QuietOpt, takes_design

PartOpt = Annotated[Part, typer.Option("--part", help="outer, inner or both (both adds the assembly); "
                                                      "single for a one-layer design.")]
OutOpt = Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the measurements as JSON.")]


@app.command("fold")
@takes_design
def fold_command(
    design: DesignFlags = DesignFlags(),
    part: PartOpt = Part.BOTH,
    fmt: Annotated[str, typer.Option("--format", help="Comma list of " + ",".join(names(FoldFormat)) + ".")]
        = ",".join(names(FoldFormat)),
    out: OutOpt = Path("out/fold"),
    force: ForceOpt = False,
    preview: Annotated[bool, typer.Option("--preview/--no-preview", help="Write a PNG preview per part.")] = True,
    solid: Annotated[bool, typer.Option("--solid/--no-solid", help="Also write the thickened, printable solid.")]
        = True,
    caps: Annotated[bool, typer.Option("--caps", help="Add end plates to the solids (bench tests).")] = False,
    stroke: Annotated[Optional[float], typer.Option(
        "--stroke", help="Write the spring compressed by MM (physics shell model) instead of its rest state.")]
        = None,
    sheet: Annotated[Optional[str], typer.Option("--sheet", help="With --stroke: a preset sheet or FILE.toml.")]
        = None,
    level: Annotated[Optional[str], typer.Option("--level", help="With --stroke: fast, converged or a mesh level.")]
        = None,
    nonlinear: Annotated[bool, typer.Option("--nonlinear", help="With --stroke: follow the nonlinear path "
                                            "(corotational shell, ply contact) to any stroke it reaches.")] = False,
    as_json: JsonOpt = False, allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """Fold a design: rest-state meshes (STL/3MF/OBJ/PLY mm, GLB m +Y up), printable solids, FOLD with the
    folded frame, PNG previews, a manifest, and its measurements.  --stroke MM: the compressed spring."""
    from .. import jobs
    from ..errors import SpecError
    from ..formats.text import format_measurements
    from ..jobs.inputs import choice_list, stiffness_model

    formats = choice_list(fmt, FoldFormat, "--format")
    out_folder(out)
    chosen = design.resolve()
    model = None
    if stroke is not None:
        model = stiffness_model("physics", sheet=sheet, level=level)
    elif sheet is not None or level is not None:
        raise SpecError("--sheet" if sheet is not None else "--level", "sets the model of a compressed state",
                        "--stroke 2")
    with progress(quiet) as report:
        result = jobs.fold(chosen, part=part, formats=formats, solid=solid and stroke is None, caps=caps,
                           preview=preview, stem=design.preset or "rebo", progress=report, allow_large=allow_large,
                           stroke=stroke, model=model, nonlinear=nonlinear)
    warn(result)
    manifest = write_bundle(result, out, force)
    if as_json:
        echo_json(result.report["measurements"] if stroke is None else
                  {"measurements": result.report["measurements"], "stroke": result.report["stroke"]})
        return
    print_files(result, out, manifest, "format", "part", "profile")
    if stroke is not None:
        s = result.report["stroke"]
        typer.echo(f"compressed by {s['stroke_mm']:g} mm to {s['length_mm']:.1f} mm at {s['force_N']:.2f} N "
                   f"({s['model']}, mesh level {s['level']}; {s['field']}, reaches {s['max_stroke_mm']:.2f} mm)")
    for m in result.report["measurements"].values():
        typer.echo(format_measurements(m))


@app.command("preview")
@takes_design
def preview_command(
    design: DesignFlags = DesignFlags(),
    part: PartOpt = Part.BOTH,
    views: Annotated[str, typer.Option("--views", help="Comma list of " + ",".join(names(View)) + ".")]
        = ",".join(names(View)),
    out: OutOpt = Path("out/preview"),
    force: ForceOpt = False, allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """A quick PNG look at the folded rest state of any design (one image, both layers if double)."""
    from .. import jobs
    from ..jobs.inputs import choice_list

    chosen_views = choice_list(views, View, "--views")
    out_folder(out)
    chosen = design.resolve()
    with progress(quiet) as report:
        report("folding and drawing")
        result = jobs.preview(chosen, part=part, views=chosen_views, stem=design.preset or "rebo",
                              allow_large=allow_large)
    warn(result)
    manifest = write_bundle(result, out, force)
    f = result.bundle[0]
    typer.echo(f"{out / f.path}  (png, {f.meta['part']}, preview)")
    typer.echo(f"{manifest}  (manifest)")


__all__ = ["fold_command", "preview_command"]
