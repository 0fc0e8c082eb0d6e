"""The juggler's part kinds: ``plate`` (its bottom and top plates) and ``robot`` (the whole kit).

A ``robot`` entry with ``count = N`` gives N robots: 3N tabbed double-layer
springs (outer and inner sheet, on the entry's ``material``) and N bottom
and N top plates (on ``plate_material``).  A ``plate`` entry gives the plates
alone.  Both read an optional ``spec`` table, exactly what `rebo robot
--spec` reads (``params``, ``plate``, ``tabs``, ``motor``, ``sensor``,
``pulley``, ``tendon``, ``spring.outer``/``spring.inner``; see
``assembly.robot.RobotSpec.from_dict``), and refuse a robot that fails its
consistency checks, so every slot fits the tabs cut beside it.

The project decides what the spec would otherwise say twice: each
material's thickness is its sheet's (springs: the paper, slots follow it;
plates: the acrylic) and the machine's kerf applies to every cut.  A plate's
engraved text has no angle on the sheet, so a plate with text is never
turned; ``engrave_text = false`` leaves the text off and lets it turn.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ..errors import SpecError
from ..formats.drawing import plate_drawing
from ..pattern.double import DoubleSpec
from .parts import Part, PartContext, PartGroup
from .project import Material, PartEntry, rekey
from .springs import spring_part

PLATE_KEYS = ("spec", "design", "plates", "engrave_text")
ROBOT_KEYS = ("spec", "design", "plate_material", "engrave_text")
PLATE_NAMES = ("bottom", "top")


def _check_keys(entry: PartEntry, allowed: tuple[str, ...]) -> None:
    for key in entry.options:
        if key not in allowed:
            raise SpecError(f"{entry.where}.{key}", f"unknown key for a {entry.kind} part",
                            "one of " + ", ".join(allowed))


def _spec_table(entry: PartEntry) -> dict[str, Any]:
    table = entry.options.get("spec", {})
    if not isinstance(table, dict):
        raise SpecError(f"{entry.where}.spec", f"must be a table, got {table!r}", "[parts.spec.params] with d = 35")
    return table


def _same(given: Any, want: float, key: str, material: Material) -> None:
    if given is not None and given != want:
        raise SpecError(key, f"= {given!r} mm differs from material {material.name!r} ({want:g} mm)",
                        "leave the thickness to the material")


def _robot(entry: PartEntry, springs: Material | None, plates: Material, kerf: float):
    """The entry's RobotSpec with the materials' thicknesses and the machine's kerf."""
    from ..assembly.robot import RobotSpec

    where = f"{entry.where}.spec"
    if "design" in entry.options:
        robot = entry.options["design"]
        table: dict[str, Any] = {}
    else:
        table = _spec_table(entry)
        try:
            robot = RobotSpec.from_dict({k: dict(v) if isinstance(v, dict) else v for k, v in table.items()})
        except SpecError as exc:
            raise rekey(exc, where) from None
    plate_table = table.get("plate", {})
    _same(plate_table.get("thickness"), plates.thickness, f"{where}.plate.thickness", plates)
    if plate_table.get("kerf", kerf) != kerf:
        raise SpecError(f"{where}.plate.kerf", f"= {plate_table['kerf']!r} mm differs from the machine's kerf "
                        f"({kerf:g} mm), which every cut of a build uses", f"machine.kerf = {plate_table['kerf']}")
    changes: dict[str, Any] = {"plate": dataclasses.replace(robot.plate, thickness=plates.thickness, kerf=kerf)}
    if springs is not None:
        t = springs.thickness
        for layer, spec_table in table.get("spring", {}).items():
            if isinstance(spec_table, dict):
                _same(spec_table.get("thickness"), t, f"{where}.spring.{layer}.thickness", springs)
        changes["spring"] = DoubleSpec(outer=robot.spring.outer.replace(thickness=t),
                                       inner=robot.spring.inner.replace(thickness=t))
    try:
        return robot.replace(**changes)
    except SpecError as exc:
        raise rekey(exc, where) from None


def _checked(entry: PartEntry, robot) -> tuple[dict[str, Any], dict[str, Any]]:
    """Tabbed patterns and plate layouts of a robot that passes every consistency check."""
    from ..assembly.checks import require, robot_checks
    from ..assembly.plates import plate_layout, tabbed_patterns

    try:
        patterns = tabbed_patterns(robot)
        plates = {n: plate_layout(robot, n, patterns) for n in PLATE_NAMES}
        require(robot_checks(robot, plates, patterns))
    except SpecError as exc:
        raise rekey(_in_spec_terms(exc), f"{entry.where}.spec") from None
    return patterns, plates


def _in_spec_terms(exc: SpecError) -> SpecError:
    """A check names ``d``; the spec table says ``params.d`` (and so does the value to try)."""
    from ..assembly.params import JugglerParams

    if exc.parameter not in {f.name for f in dataclasses.fields(JugglerParams)}:
        return exc
    key = f"params.{exc.parameter}"
    text = str(exc)[len(exc.parameter) + 2:]
    feasible = exc.feasible
    if feasible:
        text = text.removesuffix(f"; try {feasible}")
        if feasible.startswith(exc.parameter + " "):
            feasible = key + feasible[len(exc.parameter):]
    return SpecError(key, text, feasible)


def _engrave_text(entry: PartEntry) -> bool:
    value = entry.options.get("engrave_text", True)
    if not isinstance(value, bool):
        raise SpecError(f"{entry.where}.engrave_text", f"= {value!r} must be true or false", "engrave_text = true")
    return value


def plate_part(name: str, layout, robot, material: Material, count: int, rotate: bool, ctx: PartContext,
               engrave_text: bool = True) -> Part:
    """One plate, drawn tight (the sheet adds margins, gaps and its label), kerf applied to its cuts."""
    drawing = plate_drawing(layout, margin=0.0, kerf=ctx.options.kerf, engrave_text=engrave_text)
    label = f"{name}: d={robot.d:g} mm, {layout.thickness:g} mm, top face up" if ctx.output.labels else ""
    return Part(name=name, drawing=drawing, material=material.name, count=count, rotate=rotate, label=label,
                source=layout, info={"kind": "plate", "plate": layout.name, "thickness_mm": layout.thickness,
                                     "plate_centre_mm": drawing.metadata["plate_centre_mm"],
                                     "seen_from": "+z (above)"})


def _plate_material(entry: PartEntry, ctx: PartContext) -> Material:
    key = f"{entry.where}.plate_material"
    name = entry.options.get("plate_material")
    others = [m for m in ctx.materials if m != entry.material]
    if name is None:
        raise SpecError(key, "is needed: the plates are cut from a material of their own, not from "
                        f"{entry.material!r}", f'plate_material = "{others[0]}"' if others else
                        'plate_material = "acrylic-3mm" with [materials.acrylic-3mm] thickness = 3, density = 1.19')
    if name not in ctx.materials:
        raise SpecError(key, f"= {name!r} is not a material of the project", "one of " + ", ".join(ctx.materials))
    if name == entry.material:
        raise SpecError(key, f"= {name!r} is the springs' material too; plates and springs need different sheets",
                        f'plate_material = "{others[0]}"' if others else "a second [materials.NAME] table")
    return ctx.materials[name]


def robot_group(entry: PartEntry, material: Material, ctx: PartContext) -> PartGroup:
    """``count`` juggler robots: three tabbed double-layer springs and both plates each."""
    from ..assembly.robot import N_LEGS

    _check_keys(entry, ROBOT_KEYS)
    plates_material = _plate_material(entry, ctx)
    robot = _robot(entry, material, plates_material, ctx.options.kerf)
    patterns, plates = _checked(entry, robot)
    tabs = robot.layer_tabs()
    parts = [spring_part(f"{entry.name}-{layer}", pat, layer, material, N_LEGS * entry.count, entry.rotate, ctx,
                         dataclasses.asdict(tabs[layer])) for layer, pat in patterns.items()]
    parts += [plate_part(f"{entry.name}-{p.part}", p, robot, plates_material, entry.count, entry.rotate, ctx,
                         _engrave_text(entry)) for p in plates.values()]
    return PartGroup(name=entry.name, kind="robot", count=entry.count, parts=tuple(parts), design=robot,
                     info={"robot": robot.to_dict(), "springs_per_robot": N_LEGS,
                           "nesting_clearance_mm": robot.spring.clearance})


def plate_group(entry: PartEntry, material: Material, ctx: PartContext) -> PartGroup:
    """The juggler's plates (``plates = ["bottom", "top"]`` by default), ``count`` of each."""
    _check_keys(entry, PLATE_KEYS)
    which = entry.options.get("plates", list(PLATE_NAMES))
    which = [which] if isinstance(which, str) else which
    if not isinstance(which, list) or not which or any(w not in PLATE_NAMES for w in which) or \
            len(set(which)) != len(which):
        raise SpecError(f"{entry.where}.plates", f"= {which!r} must list bottom and/or top once each",
                        'plates = ["bottom", "top"]')
    robot = _robot(entry, None, material, ctx.options.kerf)
    _, plates = _checked(entry, robot)
    parts = tuple(plate_part(f"{entry.name}-{plates[w].part}", plates[w], robot, material, entry.count,
                             entry.rotate, ctx, _engrave_text(entry)) for w in which)
    return PartGroup(name=entry.name, kind="plate", count=entry.count, parts=parts, design=robot,
                     info={"robot": robot.to_dict()})
