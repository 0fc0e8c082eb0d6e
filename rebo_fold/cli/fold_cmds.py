"""`rebo fold` (folded meshes, printable solids, FOLD, previews) and `rebo preview`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from . import app
from ..errors import SpecError
from .spec_options import (BaseSideOpt, ConeAngleOpt, GlueTabOpt, LayerHeightOpt, LayersOpt, PresetOpt,
                           SidesOpt, SpecFileOpt, ThetaRuleOpt, ThicknessOpt, TuckOpt, comma_list, overrides,
                           resolve, warn_specs)

# kept here (not imported from formats.mesh3d) so that --help loads nothing heavy
FOLD_FORMATS = ("stl", "3mf", "obj", "ply", "glb", "fold")
VIEW_NAMES = ("isometric", "side", "top", "cut-away", "sections")

PartOpt = Annotated[str, typer.Option("--part", help="outer, inner or both (both adds the assembly); "
                                                     "single for a one-layer design.")]
OutOpt = Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)]
ForceOpt = Annotated[bool, typer.Option("--force", help="Overwrite existing files.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the measurements as JSON.")]


def _design(preset, spec, **flags):
    design = resolve(preset, spec, overrides(**flags))
    from ..pattern.double import design_parts

    warn_specs(design_parts(design))
    return design


@app.command("fold")
def fold_command(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    part: PartOpt = "both",
    fmt: Annotated[str, typer.Option("--format", help="Comma list of " + ",".join(FOLD_FORMATS) + ".")]
        = ",".join(FOLD_FORMATS),
    out: OutOpt = Path("build"),
    force: ForceOpt = False,
    preview: Annotated[bool, typer.Option("--preview/--no-preview", help="Write a PNG preview per part.")] = True,
    solid: Annotated[bool, typer.Option("--solid/--no-solid", help="Also write the thickened, printable solid.")]
        = True,
    caps: Annotated[bool, typer.Option("--caps", help="Add end plates to the solids (bench tests).")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Fold a design: rest-state meshes (STL/3MF/OBJ/PLY mm, GLB m +Y up), printable solids, FOLD with the
    folded frame, PNG previews, a manifest, and its measurements."""
    from ..formats.mesh3d import fold_outputs
    from ..formats.text import format_measurements

    formats = tuple(comma_list(fmt, FOLD_FORMATS, "--format"))
    design = _design(preset, spec, n_sides=sides, n_layers=layers, layer_height=layer_height,
                     cone_angle=cone_angle, base_side=base_side, tuck=tuck, theta_rule=theta_rule,
                     thickness=thickness, glue_tab=glue_tab)
    if caps and not solid:
        raise SpecError("--caps", "needs the solid", "drop --no-solid")
    typer.echo(f"rebo: folding and rendering {','.join(formats)}"
               f"{' + solids' if solid else ''}{' + previews' if preview else ''}", err=True)
    outputs, report = fold_outputs(design, part=part, formats=formats, solid=solid, caps=caps,
                                   preview=preview, stem=preset or "rebo")
    manifest = outputs.commit(out, force=force)
    if as_json:
        typer.echo(json.dumps(report, indent=1))
    else:
        for rel, data, meta in outputs.files:
            typer.echo(f"{out / rel}  ({meta['format']}, {meta['part']}, {meta['profile']}, {len(data)} bytes)")
        typer.echo(f"{manifest}  (manifest)")
        for m in report.values():
            typer.echo(format_measurements(m))


@app.command("preview")
def preview_command(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    part: PartOpt = "both",
    views: Annotated[str, typer.Option("--views", help="Comma list of " + ",".join(VIEW_NAMES) + ".")]
        = ",".join(VIEW_NAMES),
    out: OutOpt = Path("build"),
    force: ForceOpt = False,
) -> None:
    """A quick PNG look at the folded rest state of any design (one image, both layers if double)."""
    from ..formats import render
    from ..formats.writer import OutputSet
    from ..fold3d import fold
    from ..pattern.double import DoubleSpec, design_parts

    chosen = tuple(comma_list(views, VIEW_NAMES, "--views"))
    design = _design(preset, spec, n_sides=sides, n_layers=layers, layer_height=layer_height,
                     cone_angle=cone_angle, base_side=base_side, tuck=tuck, theta_rule=theta_rule,
                     thickness=thickness, glue_tab=glue_tab)
    wanted = design_parts(design, part)
    folded = fold(design)
    if isinstance(design, DoubleSpec) and len(wanted) == 1:
        name = next(iter(wanted))
        folded, spec_dict = getattr(folded, name), wanted[name].to_dict()
    else:
        name = "assembly" if isinstance(design, DoubleSpec) else "single"
        spec_dict = design.to_dict()
    outputs = OutputSet("preview")
    rel = f"{preset or 'rebo'}-{name}-folded.png"
    outputs.add(rel, render(folded, "png3d", views=chosen), format="png", part=name, profile="preview",
                spec=spec_dict, units=None, views=list(chosen))
    manifest = outputs.commit(out, force=force)
    typer.echo(f"{out / rel}  (png, {name}, preview)")
    typer.echo(f"{manifest}  (manifest)")


__all__ = ["fold_command", "preview_command"]
