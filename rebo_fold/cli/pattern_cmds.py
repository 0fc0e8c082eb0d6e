"""`rebo info`, `rebo presets` and `rebo pattern`."""

from __future__ import annotations

import json
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import SpecError
from . import app
from .spec_options import (BaseSideOpt, ConeAngleOpt, GlueTabOpt, LayerHeightOpt, LayersOpt, PresetOpt,
                           SidesOpt, SpecFileOpt, ThetaRuleOpt, ThicknessOpt, TuckOpt, comma_list, overrides,
                           resolve, warn_specs)

JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]


@app.command()
def info(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Print every derived quantity of a design (mm, degrees)."""
    from ..pattern.double import design_parts
    from ..formats.text import format_report
    from ..pattern.report import design_report

    design = resolve(preset, spec, overrides(
        n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
        base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness, glue_tab=glue_tab))
    warn_specs(design_parts(design))
    report = design_report(design)
    typer.echo(json.dumps(report, indent=1) if as_json else format_report(report))


@app.command()
def presets(as_json: JsonOpt = False) -> None:
    """List the built-in designs and whether each can be built."""
    from ..pattern.presets import preset_table

    rows = preset_table()
    if as_json:
        typer.echo(json.dumps(rows, indent=1))
        return
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        typer.echo(f"{r['name']:<{width}}  {r['description']}")
        if r["status"] != "ok":
            typer.echo(f"{'':<{width}}  {r['status']}")


class Profile(str, Enum):
    laser = "laser"
    simulator = "simulator"
    print = "print"


def _perforation(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        cut, bridge = (float(v) for v in text.split("/"))
    except ValueError:
        raise SpecError("--perforate", f"= {text!r} is not CUT/BRIDGE in mm", "--perforate 2/1") from None
    return cut, bridge


@app.command()
def pattern(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    part: Annotated[str, typer.Option("--part", help="single, outer, inner or both.")] = "both",
    fmt: Annotated[str, typer.Option("--format", help="Comma list of svg,dxf,fold,png.")] = "svg,dxf,fold",
    profile: Annotated[Profile, typer.Option("--profile", help="Colour/line profile of SVG and DXF.")] = Profile.laser,
    out: Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)] = Path("build"),
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing files.")] = False,
    preview: Annotated[bool, typer.Option("--preview", help="Also write a PNG preview per part.")] = False,
    perforate: Annotated[Optional[str], typer.Option("--perforate", help="Perforated scores CUT/BRIDGE mm, e.g. 2/1.")] = None,
    kerf: Annotated[Optional[float], typer.Option("--kerf", help="Laser kerf, mm (cuts offset by kerf/2) (default 0).")] = None,
    margin: Annotated[Optional[float], typer.Option("--margin", help="Blank border, mm (default 5).")] = None,
    label: Annotated[bool, typer.Option("--label/--no-label", help="Engrave a spec label.")] = True,
    glue_marks: Annotated[bool, typer.Option("--glue-marks/--no-glue-marks", help="Mark the glue area.")] = True,
) -> None:
    """Write crease patterns (SVG, DXF, FOLD; PNG with --preview) and a manifest."""
    from ..formats.bundle import PATTERN_FORMATS, drawing_options, pattern_outputs
    from ..pattern.double import design_parts

    design = resolve(preset, spec, overrides(
        n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
        base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness, glue_tab=glue_tab))
    formats = comma_list(fmt, PATTERN_FORMATS, "--format") + (["png"] if preview else [])
    specs = design_parts(design, part)
    warn_specs(specs)
    options = drawing_options(kerf=kerf, margin=margin, perforation=_perforation(perforate),
                              label=label, glue_marks=glue_marks)
    typer.echo(f"rebo: rendering {len(specs)} part(s) as {','.join(dict.fromkeys(formats))}", err=True)
    outputs = pattern_outputs(design, part=part, formats=dict.fromkeys(formats), profile=profile.value,
                              stem=preset or "rebo", options=options)
    manifest = outputs.commit(out, force=force)
    for rel, data, meta in outputs.files:
        typer.echo(f"{out / rel}  ({meta['format']}, {meta['part']}, {len(data)} bytes)")
    typer.echo(f"{manifest}  (manifest)")
