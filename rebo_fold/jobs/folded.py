"""Jobs of the folded spring: ``fold`` (meshes, solids, FOLD, previews, measurements) and ``preview``."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..choices import FoldFormat, Part, View
from ..outputs import JobResult, OutputSet
from . import bounds
from .inputs import Design, spec_warnings

FRAME_NOTE = "z = tube axis from the first layer boundary (z = 0); printed side outside"


@dataclass(frozen=True)
class FoldValues:
    design: Design
    folded: Any                                   # FoldedRebo or FoldedDouble
    measurements: Mapping[str, Mapping[str, Any]]  # item (layer or assembly) -> its measurements


def _item_names(design: Design, part: Part) -> list[str]:
    """The folded layers asked for and, for both layers of a double design, the assembly."""
    from ..pattern.double import DoubleSpec, design_parts

    wanted = design_parts(design, part)              # validates the part against the design
    if not isinstance(design, DoubleSpec):
        return ["single"]
    return list(wanted) + (["assembly"] if len(wanted) == 2 else [])


def _item(folded: Any, name: str) -> Any:
    return folded if name in ("single", "assembly") else getattr(folded, name)


def fold(design: Design, *, part: Part = Part.BOTH, formats: Sequence[FoldFormat] = tuple(FoldFormat),
         solid: bool = True, caps: bool = False, preview: bool = True, stem: str = "rebo",
         command: str = "fold", progress: Callable[[str], None] | None = None,
         allow_large: bool = False) -> JobResult[FoldValues]:
    """Every file of ``rebo fold`` and the measurements of each item.

    Per item: the rest-state mesh in each mesh format (``STEM-ITEM.EXT``), the
    thickened solid (``STEM-ITEM-solid.EXT``), the FOLD file with the folded frame
    (``STEM-ITEM-folded.fold``, layers only: one FOLD file holds one crease
    pattern) and a preview (``STEM-ITEM-folded.png``).
    """
    from ..errors import SpecError
    from ..fold3d import fold as fold_design
    from ..fold3d import measurements, solidify
    from ..formats import render
    from ..formats.mesh3d import file_meta
    from ..pattern.layout import PRINTED_SIDE_NOTE

    if caps and not solid:
        raise SpecError("--caps", "needs the solid", "drop --no-solid")
    formats = [FoldFormat(f) for f in dict.fromkeys(formats)]
    items = _item_names(design, part)
    bounds.FOLD_CELLS.check(bounds.cells(design), allow_large)
    if progress:
        progress(f"folding and rendering {','.join(formats)}{' + solids' if solid else ''}"
                 f"{' + previews' if preview else ''}")
    folded = fold_design(design)
    out = OutputSet(command)
    report: dict[str, dict[str, Any]] = {}
    for name in items:
        obj = _item(folded, name)
        meta = {"part": name, "spec": obj.spec.to_dict()}
        body = solidify(obj.layers, caps=caps) if solid else None
        for fmt in formats:
            if fmt is FoldFormat.FOLD:
                if name != "assembly":
                    out.add(f"{stem}-{name}-folded.fold", render(obj, "fold"), format="fold", profile="folded",
                            **meta, units="mm")
                continue
            out.add(f"{stem}-{name}.{fmt}", render(obj, fmt), format=fmt.value, profile="mesh", **meta,
                    **file_meta(fmt))
            if body is not None:
                out.add(f"{stem}-{name}-solid.{fmt}", render(body, fmt), format=fmt.value,
                        profile="solid-caps" if caps else "solid", **meta, **file_meta(fmt))
        if preview:
            out.add(f"{stem}-{name}-folded.png", render(obj, "png3d"), format="png", profile="preview",
                    **meta, units=None)
        report[name] = measurements(obj, body)
    out.extra["printed_side"] = PRINTED_SIDE_NOTE
    out.extra["frame"] = FRAME_NOTE
    out.extra["measurements"] = report
    return out.result({"measurements": report}, FoldValues(design, folded, report), spec_warnings(design))


def preview(design: Design, *, part: Part = Part.BOTH, views: Sequence[View] = tuple(View),
            stem: str = "rebo", allow_large: bool = False) -> JobResult[Any]:
    """One PNG of the folded rest state in the named views (both layers of a double design, or one)."""
    from ..fold3d import fold as fold_design
    from ..formats import render
    from ..pattern.double import DoubleSpec, design_parts

    chosen = [View(v).value for v in dict.fromkeys(views)]
    wanted = design_parts(design, part)
    bounds.FOLD_CELLS.check(bounds.cells(design), allow_large)
    folded = fold_design(design)
    if isinstance(design, DoubleSpec) and len(wanted) == 1:
        name = next(iter(wanted))
        folded, spec_dict = getattr(folded, name), wanted[name].to_dict()
    else:
        name = "assembly" if isinstance(design, DoubleSpec) else "single"
        spec_dict = design.to_dict()
    out = OutputSet("preview")
    out.add(f"{stem}-{name}-folded.png", render(folded, "png3d", views=tuple(chosen)), format="png", part=name,
            profile="preview", spec=spec_dict, units=None, views=chosen)
    return out.result({"part": name, "views": chosen}, folded, spec_warnings(design))
