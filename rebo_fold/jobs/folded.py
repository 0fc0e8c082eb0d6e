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


def _compressed(design: Design, folded: Any, stroke: float, model: Any, allow_large: bool,
                nonlinear: bool = False) -> tuple[Any, dict]:
    """The folded design compressed by ``stroke`` mm by the physics model: the same meshes with every
    vertex moved, and what the state is (force, the stroke the model can reach, its source)."""
    import dataclasses

    from ..errors import SpecError
    from ..pattern.double import DoubleSpec
    from ..stiffness.physics.layer.stroke import compressed_state
    from .inputs import stiffness_model

    model = stiffness_model("physics") if model is None else model
    if not hasattr(model, "calibration_text"):
        raise SpecError("model", f"'{model.name}' is a fitted law: it has no mechanics to give a compressed shape",
                        "model = physics")
    level = compressed_level(model)
    if nonlinear:
        bounds.PATH_DOFS.check(bounds.path_dofs(design, level), allow_large)
    else:
        bounds.PHYSICS_DOFS.check(bounds.physics_dofs(design, dataclasses.replace(model, level=level)), allow_large)
    state = compressed_state(design, stroke, model, level=level, nonlinear=nonlinear)
    if isinstance(design, DoubleSpec):
        outer = dataclasses.replace(folded.outer, coords3d=state.coords["outer"])
        inner = dataclasses.replace(folded.inner, coords3d=state.coords["inner"])
        moved = dataclasses.replace(folded, outer=outer, inner=inner)
    else:
        moved = dataclasses.replace(folded, coords3d=state.coords["single"])
    report = {"stroke_mm": state.stroke, "force_N": state.force, "max_stroke_mm": state.max_stroke,
              "length_mm": float(next(iter(design.parts().values())).geometry.rest_length - stroke)
              if isinstance(design, DoubleSpec) else float(design.geometry.rest_length - stroke),
              "model": model.name, "calibration": model.calibration_text(), "level": level, "field": state.note}
    return moved, report


def compressed_level(model: Any) -> int:
    """The mesh level of a compressed shape: the model's finest level."""
    return max(model.solve_levels())


def fold(design: Design, *, part: Part = Part.BOTH, formats: Sequence[FoldFormat] = tuple(FoldFormat),
         solid: bool = True, caps: bool = False, preview: bool = True, stem: str = "rebo",
         command: str = "fold", progress: Callable[[str], None] | None = None,
         allow_large: bool = False, stroke: float | None = None, model: Any = None,
         nonlinear: bool = False) -> JobResult[FoldValues]:
    """Every file of ``rebo fold`` and the measurements of each item.

    Per item: the rest-state mesh in each mesh format (``STEM-ITEM.EXT``), the
    thickened solid (``STEM-ITEM-solid.EXT``), the FOLD file with the folded frame
    (``STEM-ITEM-folded.fold``, layers only: one FOLD file holds one crease
    pattern) and a preview (``STEM-ITEM-folded.png``).

    With ``stroke`` (mm) the spring is compressed by the physics ``model`` (default: the registered
    one): the meshes, the FOLD frame and the preview are of the compressed state
    (``STEM-ITEM-strokeXmm.EXT``; no solids: a thickened deformed sheet is not checked), and
    ``report["stroke"]`` says the force, the model and the largest stroke it can reach: the linear
    field's small-rotation range, or any stroke up to the solid with ``nonlinear`` (the corotational
    path with ply contact, bounded by ``bounds.PATH_DOFS``; the mesh level is the model's finest).
    """
    from ..errors import SpecError
    from ..fold3d import fold as fold_design
    from ..fold3d import measurements, solidify
    from ..formats import render
    from ..formats.mesh3d import file_meta
    from ..pattern.layout import PRINTED_SIDE_NOTE

    if caps and not solid:
        raise SpecError("--caps", "needs the solid", "drop --no-solid")
    if nonlinear and stroke is None:
        raise SpecError("nonlinear", "follows the path to a stroke", "stroke = 2")
    formats = [FoldFormat(f) for f in dict.fromkeys(formats)]
    items = _item_names(design, part)
    bounds.FOLD_CELLS.check(bounds.cells(design), allow_large)
    if stroke is not None:
        from ..validate import number

        stroke = number(stroke, "stroke", 0.0, 1e4, unit="mm", example=2.0)
        if caps:
            raise SpecError("--caps", "needs the solid, and a compressed state has none", "drop --caps")
        solid = False
    if progress:
        progress(f"folding{' and compressing' if stroke is not None else ''}, rendering {','.join(formats)}"
                 f"{' + solids' if solid else ''}{' + previews' if preview else ''}")
    folded = fold_design(design)
    state: dict[str, Any] | None = None
    if stroke is not None:
        folded, state = _compressed(design, folded, stroke, model, allow_large, nonlinear)
    tag = "folded" if state is None else f"stroke{stroke:g}mm"
    frame = None if state is None else f"compressed by {stroke:g} mm ({state['model']}, level {state['level']})"
    out = OutputSet(command)
    report: dict[str, dict[str, Any]] = {}
    for name in items:
        obj = _item(folded, name)
        meta: dict[str, Any] = {"part": name, "spec": obj.spec.to_dict()}
        if state is not None:
            meta.update(stroke_mm=stroke, model=state["model"])
        body = solidify(obj.layers, caps=caps) if solid else None
        for fmt in formats:
            if fmt is FoldFormat.FOLD:
                if name != "assembly":
                    out.add(f"{stem}-{name}-{tag}.fold", render(obj, "fold", frame_title=frame), format="fold",
                            profile="folded" if state is None else "compressed", **meta, units="mm")
                continue
            mesh_name = f"{stem}-{name}.{fmt}" if state is None else f"{stem}-{name}-{tag}.{fmt}"
            out.add(mesh_name, render(obj, fmt), format=fmt.value, profile="mesh", **meta, **file_meta(fmt))
            if body is not None:
                out.add(f"{stem}-{name}-solid.{fmt}", render(body, fmt), format=fmt.value,
                        profile="solid-caps" if caps else "solid", **meta, **file_meta(fmt))
        if preview:
            first = obj.layers[0].spec
            title = None if state is None else (
                f"{obj.part}: n={first.n_sides}, {first.n_layers} layers, compressed by {stroke:g} mm "
                f"to {state['length_mm']:g} mm at {state['force_N']:.2f} N ({state['model']})")
            out.add(f"{stem}-{name}-{tag}.png", render(obj, "png3d", title=title), format="png", profile="preview",
                    **meta, units=None)
        report[name] = measurements(obj, body)
    out.extra["printed_side"] = PRINTED_SIDE_NOTE
    out.extra["frame"] = FRAME_NOTE
    out.extra["measurements"] = report
    full: dict[str, Any] = {"measurements": report}
    if state is not None:
        out.extra["stroke"] = state
        full["stroke"] = state
    return out.result(full, FoldValues(design, folded, report), spec_warnings(design))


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
