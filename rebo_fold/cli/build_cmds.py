"""`rebo build`: a fabrication bundle (nested sheets, PDFs, job sheet, manifest, zip)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..errors import SpecError
from . import app
from .spec_options import (BaseSideOpt, ConeAngleOpt, GlueTabOpt, LayerHeightOpt, LayersOpt, PresetOpt,
                           SidesOpt, SpecFileOpt, ThetaRuleOpt, ThicknessOpt, TuckOpt, overrides, resolve)


def _progress(msg: str) -> None:
    typer.echo(f"rebo: build: {msg}", err=True)


def _changed(obj: Any, flags: dict[str, tuple[str, Any]]) -> Any:
    """``obj`` with the given fields replaced; errors name the command-line flag."""
    changes = {k: v for k, (_, v) in flags.items() if v is not None}
    if not changes:
        return obj
    try:
        return replace(obj, **changes)
    except SpecError as exc:
        flag = flags.get(exc.parameter, (exc.parameter, None))[0]
        from ..fabrication.project import rekey

        raise rekey(SpecError(flag, str(exc)[len(exc.parameter) + 2:]), "") from None


@app.command()
def build(
    project_file: Annotated[Optional[Path], typer.Argument(
        help="Project TOML file (parts, materials, machine, output). Without it, one design from "
             "--preset/--spec/flags.", show_default=False, dir_okay=False)] = None,
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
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
    out: Annotated[Path, typer.Option("--out", help="Output folder.", file_okay=False)] = Path("build"),
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing files.")] = False,
    zip_: Annotated[bool, typer.Option("--zip", help="Also write one .zip of the whole bundle.")] = False,
) -> None:
    """Nest every part on the cutter's sheets and write SVG, DXF, true-size and tiled PDFs, a job sheet
    and a manifest (mm)."""
    from ..fabrication.bundle import build_bundle
    from ..fabrication.project import load_project, project_for_design

    changes = overrides(n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
                        base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness,
                        glue_tab=glue_tab)
    if project_file is not None:
        if preset or spec or changes or count != 1:
            given = "--preset" if preset else "--spec" if spec else "--count" if count != 1 else "spec flags"
            raise SpecError(given, "cannot be combined with a project file", "put the part in the project's [[parts]]")
        project = load_project(project_file)
    else:
        if count < 1:
            raise SpecError("--count", f"= {count} must be >= 1", "--count 1")
        project = project_for_design(resolve(preset, spec, changes), preset or "rebo", count)
    perforation = None
    if perforate is not None:
        try:
            perforation = tuple(float(v) for v in perforate.split("/"))
        except ValueError:
            raise SpecError("--perforate", f"= {perforate!r} is not CUT/BRIDGE in mm", "--perforate 2/1") from None
    machine = _changed(project.machine, {"bed": ("--bed", bed), "profile": ("--profile", profile),
                                         "kerf": ("--kerf", kerf), "perforation": ("--perforate", perforation),
                                         "margin": ("--margin", margin), "gap": ("--gap", gap)})
    formats = tuple(f.strip().lower() for f in fmt.split(",") if f.strip()) if fmt is not None else None
    output = _changed(project.output, {"tile_paper": ("--paper", paper), "tile_overlap": ("--overlap", overlap),
                                       "formats": ("--format", formats), "zip": ("--zip", True if zip_ else None)})
    try:
        project = replace(project, machine=machine, output=output)
    except SpecError as exc:
        raise SpecError(exc.parameter, str(exc)[len(exc.parameter) + 2:]) from None
    result = build_bundle(project, progress=_progress)
    manifest = result.outputs.commit(out, force=force)
    for rel, data, meta in result.outputs.files:
        typer.echo(f"{out / rel}  ({meta.get('format')}, {len(data)} bytes)")
    typer.echo(f"{manifest}  (manifest)")
    for material, layout in result.layouts.items():
        mine = [s for s in result.sheets if s.material == material]
        use = 100 * sum(s.parts_area for s in mine) / (len(mine) * layout.sheet.width * layout.sheet.height)
        typer.echo(f"{material}: {layout.sheet_count} sheet(s) of {layout.sheet.width:g} x {layout.sheet.height:g} mm, "
                   f"{len(layout.placements)} part(s), material use {use:.1f} %")
