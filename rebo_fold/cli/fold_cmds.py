"""`rebo fold` (folded meshes, printable solids, FOLD, previews) and `rebo preview`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..choices import FoldFormat, Part, View, names
from . import app
from .progress import progress
from .spec_options import (
    AllowLargeOpt,
    BaseSideOpt,
    ConeAngleOpt,
    ForceOpt,
    GlueTabOpt,
    LayerHeightOpt,
    LayersOpt,
    PresetOpt,
    QuietOpt,
    SidesOpt,
    SpecFileOpt,
    ThetaRuleOpt,
    ThicknessOpt,
    TuckOpt,
    design,
    echo_json,
    out_folder,
    print_files,
    warn,
    write_bundle,
)

PartOpt = Annotated[Part, typer.Option("--part", help="outer, inner or both (both adds the assembly); "
                                                      "single for a one-layer design.")]
OutOpt = Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the measurements as JSON.")]


@app.command("fold")
def fold_command(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    part: PartOpt = Part.BOTH,
    fmt: Annotated[str, typer.Option("--format", help="Comma list of " + ",".join(names(FoldFormat)) + ".")]
        = ",".join(names(FoldFormat)),
    out: OutOpt = Path("out/fold"),
    force: ForceOpt = False,
    preview: Annotated[bool, typer.Option("--preview/--no-preview", help="Write a PNG preview per part.")] = True,
    solid: Annotated[bool, typer.Option("--solid/--no-solid", help="Also write the thickened, printable solid.")]
        = True,
    caps: Annotated[bool, typer.Option("--caps", help="Add end plates to the solids (bench tests).")] = False,
    as_json: JsonOpt = False, allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """Fold a design: rest-state meshes (STL/3MF/OBJ/PLY mm, GLB m +Y up), printable solids, FOLD with the
    folded frame, PNG previews, a manifest, and its measurements."""
    from .. import jobs
    from ..formats.text import format_measurements
    from ..jobs.inputs import choice_list

    formats = choice_list(fmt, FoldFormat, "--format")
    out_folder(out)
    chosen = design(preset, spec, n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
                    base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness, glue_tab=glue_tab)
    with progress(quiet) as report:
        result = jobs.fold(chosen, part=part, formats=formats, solid=solid, caps=caps, preview=preview,
                           stem=preset or "rebo", progress=report, allow_large=allow_large)
    warn(result)
    manifest = write_bundle(result, out, force)
    if as_json:
        echo_json(result.report["measurements"])
        return
    print_files(result, out, manifest, "format", "part", "profile")
    for m in result.report["measurements"].values():
        typer.echo(format_measurements(m))


@app.command("preview")
def preview_command(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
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
    chosen = design(preset, spec, n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
                    base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness, glue_tab=glue_tab)
    with progress(quiet) as report:
        report("folding and drawing")
        result = jobs.preview(chosen, part=part, views=chosen_views, stem=preset or "rebo", allow_large=allow_large)
    warn(result)
    manifest = write_bundle(result, out, force)
    f = result.bundle[0]
    typer.echo(f"{out / f.path}  (png, {f.meta['part']}, preview)")
    typer.echo(f"{manifest}  (manifest)")


__all__ = ["fold_command", "preview_command"]
