"""Parts: the Drawings a job cuts, grouped as the user listed them.

A ``PartGroup`` is one entry of the part list (a spring, a plate, a whole
robot); it holds one ``Part`` per distinct drawing (a double-layer spring
has an outer and an inner sheet, a robot its springs' sheets and both
plates, each on its own material) and the design it came from.  Kinds are
looked up in ``PART_KINDS``; another module contributes parts by
registering a provider ``provider(entry, material, context) -> PartGroup``
(``kinds.register_part_kind``) or by handing ready ``PartGroup`` values to
``bundle.build_bundle(..., extra_groups=...)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any

from ..errors import SpecError
from ..formats.drawing import Drawing, DrawOptions
from ..formats.layers import Operation, Profile
from .project import Material, OutputOptions, check_name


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
