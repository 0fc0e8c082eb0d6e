"""The ``spring`` part kind: a REBO (single or double layer) from a preset or a spec table."""

from __future__ import annotations

from typing import Any

from ..errors import SpecError
from ..formats.drawing import build_drawing, spec_label
from ..pattern.double import DoubleSpec
from ..pattern.layout import PRINTED_SIDE_NOTE, CreasePattern, build_pattern
from ..pattern.presets import preset as get_preset
from ..pattern.spec import ReboSpec
from .parts import Part, PartContext, PartGroup
from .project import Material, PartEntry, rekey

SPRING_KEYS = ("preset", "spec", "design", "mount_tabs")


def spring_design(entry: PartEntry, material: Material) -> ReboSpec | DoubleSpec:
    opts, where = entry.options, entry.where
    for key in opts:
        if key not in SPRING_KEYS:
            raise SpecError(f"{where}.{key}", "unknown key for a spring part", "one of " + ", ".join(SPRING_KEYS))
    given = [k for k in ("preset", "spec", "design") if k in opts]
    if len(given) != 1:
        raise SpecError(where, "a spring needs exactly one of preset or spec" +
                        (f" (got {', '.join(given)})" if given else ""), 'preset = "juggler"')
    t = material.thickness
    if "design" in opts:
        design = opts["design"]
        layers = design.parts().values() if isinstance(design, DoubleSpec) else [design]
        for s in layers:
            if s.thickness != t:
                raise SpecError(f"{where}.thickness", f"= {s.thickness:g} mm differs from material "
                                f"{material.name!r} ({t:g} mm)", f"materials.{material.name}.thickness = "
                                f"{s.thickness:g}")
        return design
    if "preset" in opts:
        name = opts["preset"]
        try:
            design = get_preset(name)
        except SpecError as exc:
            raise rekey(exc, where) from None
        prefix = where
    else:
        table = opts["spec"]
        prefix = f"{where}.spec"
        if not isinstance(table, dict):
            raise SpecError(prefix, f"must be a table, got {table!r}", "[parts.spec] with cone_angle = 35")
        layers_tables = [table[k] for k in ("outer", "inner") if k in table] or [table]
        for lt in layers_tables:
            if isinstance(lt, dict) and "thickness" in lt and lt["thickness"] != t:
                raise SpecError(f"{prefix}.thickness", f"= {lt['thickness']!r} mm differs from material "
                                f"{material.name!r} ({t:g} mm)", "leave thickness to the material")
        try:
            design = DoubleSpec.from_dict(table) if ("outer" in table or "inner" in table) \
                else ReboSpec.from_dict(table)
        except SpecError as exc:
            raise rekey(exc, prefix) from None
    try:                                    # the material decides the sheet thickness
        if isinstance(design, DoubleSpec):
            return DoubleSpec(outer=design.outer.replace(thickness=t), inner=design.inner.replace(thickness=t))
        return design.replace(thickness=t)
    except SpecError as exc:
        raise rekey(exc, prefix) from None


def _tabs(pat, option: Any, where: str):
    if option is False or option is None:
        return pat
    from ..pattern.mount_tabs import add_mount_tabs

    kwargs = {} if option is True else option
    if not isinstance(kwargs, dict):
        raise SpecError(f"{where}.mount_tabs", f"= {option!r} must be true or a table "
                        "(count, width, length, first_panel)", "mount_tabs = true")
    try:
        return add_mount_tabs(pat, **kwargs)
    except TypeError as exc:
        raise SpecError(f"{where}.mount_tabs", f"bad option ({exc})", "count, width, length, first_panel") from None
    except SpecError as exc:
        raise rekey(exc, f"{where}.mount_tabs") from None


def spring_part(name: str, pat: CreasePattern, layer: str, material: Material, count: int, rotate: bool,
                ctx: PartContext, mount_tabs: Any = False) -> Part:
    """One layer's crease pattern as a part (its label: the name and the spec)."""
    label = f"{name}: {spec_label(pat)}" if ctx.output.labels else ""
    return Part(name=name, drawing=build_drawing(pat, ctx.profile, ctx.options), material=material.name,
                count=count, rotate=rotate, label=label, source=pat,
                info={"kind": "spring", "layer": layer, "spec": pat.spec.to_dict(), "printed_side": PRINTED_SIDE_NOTE,
                      "mount_tabs": mount_tabs})


def spring_group(entry: PartEntry, material: Material, ctx: PartContext) -> PartGroup:
    design = spring_design(entry, material)
    layers = design.parts() if isinstance(design, DoubleSpec) else {"single": design}
    parts = []
    for layer, spec in layers.items():
        pat = _tabs(build_pattern(spec), entry.options.get("mount_tabs"), entry.where)
        name = entry.name if layer == "single" else f"{entry.name}-{layer}"
        parts.append(spring_part(name, pat, layer, material, entry.count, entry.rotate, ctx,
                                 bool(entry.options.get("mount_tabs"))))
    info: dict[str, Any] = {"design": design.to_dict()}
    if isinstance(design, DoubleSpec):
        info["nesting_clearance_mm"] = design.clearance
    return PartGroup(name=entry.name, kind="spring", count=entry.count, parts=tuple(parts), design=design,
                     info=info)
