"""One fabrication bundle from one project: sheets, PDFs, job sheet, manifest, archive.

``build_bundle`` does everything in memory and returns a ``Build`` whose
``outputs`` (an ``outputs.OutputSet``) the caller writes: files are
written atomically, inside the output folder only, existing ones kept
unless forced.  Nothing in a bundle carries a date or a random id, so the
same project always gives the same bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..formats.drawing import Drawing
from ..formats.layers import profile as get_profile
from ..outputs import OutputSet
from ..pattern.layout import PRINTED_SIDE_NOTE
from .kinds import resolve_groups
from .nesting import Item, Layout, nest
from .parts import Part, PartGroup
from .project import Project
from .sheet import LABEL_BAND, SheetInfo, sheet_drawing


@dataclass(frozen=True, eq=False)
class Sheet:
    material: str
    index: int                  # 0-based within its material
    count: int                  # sheets of this material
    drawing: Drawing
    layout: Layout
    stem: str                   # file stem, e.g. "juggler-sheet-sheet01"
    files: dict[str, str] = field(default_factory=dict)   # format -> relative path

    @property
    def parts_area(self) -> float:
        return sum(p.area for p in self.placed_parts)

    @property
    def use(self) -> float:
        """Material use: part area / sheet area (0..1)."""
        return self.parts_area / (self.layout.sheet.width * self.layout.sheet.height)

    @property
    def placed_parts(self) -> list[Part]:
        return [self._parts[p.part] for p in self.layout.on_sheet(self.index)]

    _parts: dict[str, Part] = field(default_factory=dict, repr=False)


@dataclass(frozen=True, eq=False)
class Build:
    project: Project
    groups: list[PartGroup]
    parts: dict[str, Part]
    layouts: dict[str, Layout]
    sheets: list[Sheet]
    outputs: OutputSet


def _items(parts: list[Part]) -> list[Item]:
    items = []
    for p in parts:
        x0, y0, x1, y1 = p.footprint
        items += [Item(p.name, c + 1, x1 - x0, y1 - y0, p.rotate) for c in range(p.count)]
    return items


def build_bundle(project: Project, extra_groups: tuple[PartGroup, ...] = (), command: str = "build",
                 progress: Callable[..., None] | None = None) -> Build:
    """Resolve, nest, draw and render the whole job; nothing is written yet."""
    from ..formats.dxf import drawing_to_dxf
    from ..formats.svg import drawing_to_svg

    say = progress or (lambda *_args: None)
    opt, machine = project.output, project.machine
    prof = get_profile(machine.profile)
    groups = resolve_groups(project, tuple(extra_groups))
    parts = {p.name: p for g in groups for p in g.parts}
    band = LABEL_BAND if opt.labels else 0.0
    layouts: dict[str, Layout] = {}
    sheets: list[Sheet] = []
    for material in project.materials:
        mine = [p for p in parts.values() if p.material == material]
        if not mine:
            continue
        size = project.sheet_size(material)
        say(f"nesting {sum(p.count for p in mine)} part(s) of {material} on {size}")
        layout = nest(_items(mine), size, machine.margin, machine.gap, band)
        layouts[material] = layout
        for i in range(layout.sheet_count):
            info = SheetInfo(i, layout.sheet_count, material, project.name)
            sheets.append(Sheet(material, i, layout.sheet_count, sheet_drawing(layout, i, parts, prof, info), layout,
                                f"{opt.stem}-{material}-sheet{i + 1:02d}", _parts=parts))
    out = OutputSet(command)
    for k, sh in enumerate(sheets):
        say(f"sheet {k + 1}/{len(sheets)} ({sh.material} {sh.index + 1}/{sh.count}): {', '.join(opt.formats)}",
            k / len(sheets))
        meta = {"sheet": sh.index + 1, "material": sh.material, "units": "mm"}
        if "svg" in opt.formats:
            _add(out, sh, "svg", f"sheets/{sh.stem}.svg", drawing_to_svg(sh.drawing, prof), profile=prof.name, **meta)
        if "dxf" in opt.formats:
            _add(out, sh, "dxf", f"sheets/{sh.stem}.dxf", drawing_to_dxf(sh.drawing, prof), profile=prof.name, **meta)
        if "pdf" in opt.formats or "tiled" in opt.formats or "png" in opt.formats:
            from . import pdf
        if "pdf" in opt.formats:
            _add(out, sh, "pdf", f"print/{sh.stem}-true-size.pdf", pdf.true_size_pdf(sh.drawing, machine.margin),
                 profile="print", pages=1, **meta)
        if "tiled" in opt.formats:
            data, tiles = pdf.tiled_pdf(sh.drawing, opt.tile_paper, opt.tile_overlap, opt.printer_margin,
                                        f"{project.name} {sh.material} sheet {sh.index + 1}/{sh.count}")
            _add(out, sh, "tiled", f"print/{sh.stem}-tiled-{opt.tile_paper.name}.pdf", data, profile="print",
                 pages=len(tiles), paper=tiles[0].page.name, overlap_mm=opt.tile_overlap, **meta)
        if "png" in opt.formats:
            from .preview import sheet_png

            _add(out, sh, "png", f"preview/{sh.stem}.png", sheet_png(sh.drawing), profile="preview", **meta)
    build = Build(project, groups, parts, layouts, sheets, out)
    if opt.jobsheet:
        from .jobsheet import jobsheet_markdown, jobsheet_pdf

        say("job sheet")
        text = jobsheet_markdown(build)
        out.add(f"{opt.stem}-jobsheet.md", text, format="markdown", units="mm")
        out.add(f"{opt.stem}-jobsheet.pdf", jobsheet_pdf(text, opt.tile_paper), format="pdf", units="mm")
    out.extra.update(_summary(build))
    if opt.zip:
        from .archive import zip_outputs

        say("archive")
        out.add(f"{opt.stem}.zip", zip_outputs(out, opt.stem), format="zip")
    return build


def _add(out: OutputSet, sh: Sheet, fmt: str, rel: str, data: bytes, **meta: Any) -> None:
    sh.files[fmt] = rel
    kind: dict[str, Any] = {"kind": "tiled"} if fmt == "tiled" else {}
    out.add(rel, data, format="pdf" if fmt == "tiled" else fmt, **kind, **meta)


def _summary(build: Build) -> dict:
    """The manifest's account of the job: project, materials, sheets and parts (mm, g)."""
    p = build.project
    materials = []
    for name, layout in build.layouts.items():
        mat = p.materials[name]
        mine = [s for s in build.sheets if s.material == name]
        area = sum(s.parts_area for s in mine)
        row = {"name": name, "thickness_mm": mat.thickness, "sheet_mm": [layout.sheet.width, layout.sheet.height],
               "sheets": layout.sheet_count, "parts_area_mm2": round(area, 3),
               "use_percent": round(100 * area / (layout.sheet_count * layout.sheet.width * layout.sheet.height), 2),
               "nesting": layout.strategy}
        if mat.density is not None:
            row["density_g_per_cm3"] = mat.density
        mass = mat.mass_g(area)
        if mat.grams_per_m2 is not None and mass is not None:
            row["grams_per_m2"] = round(mat.grams_per_m2, 3)
            row["parts_mass_g"] = round(mass, 3)
        materials.append(row)
    sheets = []
    for s in build.sheets:
        sheets.append({"material": s.material, "sheet": s.index + 1, "size_mm": [s.layout.sheet.width,
                                                                                  s.layout.sheet.height],
                       "use_percent": round(100 * s.use, 2), "files": dict(s.files),
                       "placements": [{"part": a.part, "copy": a.copy, "x_mm": round(a.x, 3), "y_mm": round(a.y, 3),
                                       "width_mm": round(a.width, 3), "height_mm": round(a.height, 3),
                                       "rotated_deg": 90 if a.rotated else 0}
                                      for a in s.layout.on_sheet(s.index)]})
    parts = []
    for g in build.groups:
        for part in g.parts:
            x0, y0, x1, y1 = part.footprint
            mass = p.materials[part.material].mass_g(part.area)
            parts.append({"name": part.name, "group": g.name, "kind": g.kind, "count": part.count,
                          "material": part.material, "footprint_mm": [round(x1 - x0, 3), round(y1 - y0, 3)],
                          "area_mm2": round(part.area, 3), **({} if mass is None else {"mass_g": round(mass, 3)}),
                          "rotate": part.rotate, **part.info})
    return {"project": p.name, "printed_side": PRINTED_SIDE_NOTE,
            "machine": {"bed": p.machine.bed.name, "bed_mm": [p.machine.bed.width, p.machine.bed.height],
                        "profile": p.machine.profile, "kerf_mm": p.machine.kerf,
                        "perforation_mm": list(p.machine.perforation) if p.machine.perforation else None,
                        "margin_mm": p.machine.margin, "gap_mm": p.machine.gap},
            "materials": materials, "sheets": sheets, "parts": parts}
