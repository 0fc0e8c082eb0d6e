"""Parts: the Drawings a job cuts, grouped as the user listed them.

A ``PartGroup`` is one entry of the part list (a spring, a plate, a whole
robot); it holds one ``Part`` per distinct drawing (a double-layer spring
has an outer and an inner sheet, a robot its springs' sheets and both
plates, each on its own material) and the design it came from.  Kinds are
looked up in ``PART_KINDS``; another module contributes parts by
registering a provider ``provider(entry, material, context) -> PartGroup``
(``register_part_kind``) or by handing ready ``PartGroup`` values to
``bundle.build_bundle(..., extra_groups=...)``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property
from types import MappingProxyType
from typing import Any

from ..errors import SpecError
from ..formats.drawing import Drawing, DrawOptions
from ..formats.layers import Operation, Profile
from ..formats.layers import profile as get_profile
from .project import Machine, Material, OutputOptions, PartEntry, Project, check_name, rekey


@dataclass(frozen=True, eq=False)
class Part:
    """One drawing to cut ``count`` times, in its own frame (mm, y up)."""

    name: str                   # unique in the job, used in labels and the manifest
    drawing: Drawing
    material: str
    count: int = 1
    rotate: bool = True         # may be turned by 90 degrees on the sheet
    label: str = ""             # engraved next to every copy on the sheet
    source: Any = None          # what the drawing was made from (a CreasePattern for springs)
    info: dict[str, Any] = field(default_factory=dict)   # JSON-ready facts for the manifest

    def __post_init__(self) -> None:
        check_name(self.name, "part.name")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 1:
            raise SpecError("part.count", f"= {self.count!r} must be a whole number >= 1", "count = 1")
        if self.drawing.texts and self.rotate:
            # Texts have no angle in the 2D model, so a turned part would carry a sideways-running label.
            object.__setattr__(self, "rotate", False)

    @cached_property
    def footprint(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1): every line, arc, circle and text of the drawing, and its nominal box
        (computed once: the sheet asks for it for every line it places)."""
        return self.drawing.extent()

    @property
    def area(self) -> float:
        """Material in one copy (mm^2): outlines (arcs included) minus closed inner cuts and holes."""
        d = self.drawing
        total = 0.0
        for p in d.paths:
            if p.op is Operation.CUT and p.closed and len(p.points) >= 3:
                a = abs(p.area)
                total += a if p.role == "outline" else -a
        return total - sum(c.area for c in d.circles if c.op is Operation.CUT)


@dataclass(frozen=True, eq=False)
class PartGroup:
    """One entry of the part list: its parts (each ``count`` copies) and the design."""

    name: str
    kind: str
    count: int
    parts: tuple[Part, ...]
    design: Any = None
    info: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class PartContext:
    """What a provider needs besides its entry: the drawing profile and options, and every
    material of the project (a robot puts its plates on a second one)."""

    profile: Profile
    options: DrawOptions
    output: OutputOptions
    materials: Mapping[str, Material] = field(default_factory=lambda: MappingProxyType({}))


# -- kinds -----------------------------------------------------------------------------------------

Provider = Callable[[PartEntry, Material, PartContext], PartGroup]
PART_KINDS: dict[str, str | Provider] = {"spring": "rebo_fold.fabrication.springs:spring_group",
                                         "plate": "rebo_fold.fabrication.robot_parts:plate_group",
                                         "robot": "rebo_fold.fabrication.robot_parts:robot_group"}


def register_part_kind(kind: str, provider: str | Provider) -> None:
    """Let the part list name ``kind``; ``provider`` is a callable or "module:function"."""
    PART_KINDS[kind] = provider


def _provider(kind: str, where: str) -> Provider:
    if kind not in PART_KINDS:
        raise SpecError(f"{where}.kind", f"= {kind!r} is not a known part kind", "one of " + ", ".join(PART_KINDS))
    target = PART_KINDS[kind]
    if callable(target):
        return target
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)


def part_context(project: Project) -> PartContext:
    m: Machine = project.machine
    # Parts are drawn tight (no margin, no label band): the sheet adds margins, gaps and labels.
    options = DrawOptions(margin=0.0, kerf=m.kerf, perforation=m.perforation, label=False,
                          glue_marks=project.output.glue_marks)
    return PartContext(get_profile(m.profile), options, project.output, project.materials)


def resolve_groups(project: Project, extra_groups: tuple[PartGroup, ...] = ()) -> list[PartGroup]:
    """Every part group of the job, validated; SpecError names the part-list key."""
    ctx = part_context(project)
    groups = []
    for entry in project.parts:
        material = project.materials[entry.material]
        try:
            group = _provider(entry.kind, entry.where)(entry, material, ctx)
        except SpecError as exc:
            if exc.parameter.startswith("parts["):
                raise
            raise rekey(exc, entry.where) from None
        if not entry.rotate:
            group = replace(group, parts=tuple(replace(p, rotate=False) for p in group.parts))
        groups.append(group)
    groups.extend(extra_groups)
    seen: set[str] = set()
    for g in groups:
        for p in g.parts:
            if p.name in seen:
                raise SpecError("parts", f"two parts are named {p.name!r}", "a unique name per part-list entry")
            if p.material not in project.materials:
                raise SpecError(f"part {p.name}", f"material {p.material!r} is not a material of the project",
                                "one of " + ", ".join(project.materials))
            seen.add(p.name)
    return groups
