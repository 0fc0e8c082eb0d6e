"""Part kinds: which provider turns an entry of the part list into its ``PartGroup``.

Kinds are looked up in ``PART_KINDS`` (a spring, a plate, a whole robot); another
module contributes parts by registering a provider ``provider(entry, material,
context) -> PartGroup`` (``register_part_kind``).  The providers sit above the
part values (``parts``) they make, so this table is the one place that names them.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import replace

from ..errors import SpecError
from ..formats.drawing import DrawOptions
from ..formats.layers import profile as get_profile
from .parts import PartContext, PartGroup
from .project import Machine, Material, PartEntry, Project, rekey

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
