"""The fabrication job: every part nested on the cutter's sheets (SVG, DXF, PDFs, job sheet, zip)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..outputs import JobResult
from . import bounds
from .inputs import cut_bridge, resolve_design


def _changed(obj: Any, flags: dict[str, tuple[str, Any]]) -> Any:
    """``obj`` with the given fields replaced; errors name the command-line flag."""
    changes = {k: v for k, (_, v) in flags.items() if v is not None}
    if not changes:
        return obj
    try:
        return replace(obj, **changes)
    except SpecError as exc:
        from ..fabrication.project import rekey

        flag = flags.get(exc.parameter, (exc.parameter, None))[0]
        raise rekey(SpecError(flag, str(exc)[len(exc.parameter) + 2:]), "") from None


def project_from(project_file: Path | None = None, *, preset: str | None = None, spec_file: Path | None = None,
                 changes: dict[str, Any] | None = None, count: int = 1, bed: str | None = None,
                 profile: str | None = None, kerf: float | None = None, perforate: str | None = None,
                 margin: float | None = None, gap: float | None = None, paper: str | None = None,
                 overlap: float | None = None, formats: str | None = None, zip: bool = False,
                 spec_data: dict[str, Any] | None = None) -> Any:
    """The project a build works on: a project file, or one design from a preset, a spec file (or its
    parsed ``spec_data``) or fields; then the machine and output settings given on top (errors name the
    CLI flag)."""
    from ..fabrication.project import load_project, project_for_design

    changes = changes or {}
    if project_file is not None:
        if preset is not None or spec_file is not None or spec_data is not None or changes or count != 1:
            given = ("preset" if preset is not None else "spec" if spec_file is not None or spec_data is not None
                     else "count" if count != 1 else "spec flags")
            raise SpecError(given, "cannot be combined with a project file", "put the part in the project's [[parts]]")
        project = load_project(project_file)
    else:
        if count < 1:
            raise SpecError("--count", f"= {count} must be >= 1", "--count 1")
        project = project_for_design(resolve_design(preset, spec_file, changes, spec_data), preset or "rebo",
                                     count)
    machine = _changed(project.machine, {
        "bed": ("--bed", bed), "profile": ("--profile", profile), "kerf": ("--kerf", kerf),
        "perforation": ("--perforate", cut_bridge(perforate)), "margin": ("--margin", margin), "gap": ("--gap", gap)})
    fmts = tuple(f.strip().lower() for f in formats.split(",") if f.strip()) if formats is not None else None
    output = _changed(project.output, {"tile_paper": ("--paper", paper), "tile_overlap": ("--overlap", overlap),
                                       "formats": ("--format", fmts), "zip": ("--zip", True if zip else None)})
    try:
        return replace(project, machine=machine, output=output)
    except SpecError as exc:
        raise SpecError(exc.parameter, str(exc)[len(exc.parameter) + 2:]) from None


def _springs(project: Any) -> list[tuple[Any, int]]:
    """(design, copies) of every spring a project cuts, for estimating its work."""
    from ..assembly.robot import N_LEGS, RobotSpec
    from ..fabrication.springs import spring_design

    out = []
    for entry in project.parts:
        if entry.kind == "spring":
            out.append((spring_design(entry, project.materials[entry.material]), entry.count))
        elif entry.kind == "robot":
            out.append((RobotSpec().spring, N_LEGS * entry.count))
    return out


def check_work(project: Any, allow_large: bool = False) -> None:
    """Refuse a build whose tiled PDFs or nesting would not finish in reasonable time (see ``bounds``)."""
    from ..fabrication.tiles import tile_grid

    copies = sum(p.count for p in project.parts)
    bounds.BUILD_PARTS.check(copies, allow_large)
    perforation = project.machine.perforation
    if perforation is not None:
        dashes = sum(bounds.perforation_dashes(design, perforation) * n for design, n in _springs(project))
        bounds.PERFORATION_DASHES.check(dashes, allow_large, "perforation = 2/1")
    out = project.output
    if "tiled" in out.formats:
        used = {p.material for p in project.parts} | \
            {p.options["plate_material"] for p in project.parts if p.options.get("plate_material") in project.materials}
        pages = 0
        for material in used:
            size = project.sheet_size(material)
            pages += len(tile_grid(size.width, size.height, out.tile_paper, out.tile_overlap, out.printer_margin))
        bounds.TILED_PAGES.check(pages, allow_large)


def build(project: Any, progress: Callable[..., None] | None = None,
          allow_large: bool = False) -> JobResult[Any]:
    """Resolve, nest, draw and render the whole fabrication job of ``project``."""
    from ..fabrication.bundle import build_bundle

    check_work(project, allow_large)
    built = build_bundle(project, progress=progress)
    materials = []
    for material, layout in built.layouts.items():
        mine = [s for s in built.sheets if s.material == material]
        use = 100 * sum(s.parts_area for s in mine) / (len(mine) * layout.sheet.width * layout.sheet.height)
        materials.append({"material": material, "sheets": layout.sheet_count,
                          "sheet_mm": [layout.sheet.width, layout.sheet.height], "parts": len(layout.placements),
                          "use_percent": use})
    out = built.outputs
    report = {**out.extra, "summary": materials,
              "files": [{"path": f.path, "format": f.format, "bytes": len(f.data)} for f in out.files]}
    return out.result(report, built)
