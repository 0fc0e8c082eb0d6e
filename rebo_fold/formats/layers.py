"""One layer model for all 2D output: operations, and profiles that style them.

An *operation* is what a machine or a person does with a line (cut it,
score it as a mountain or a valley, mark the glue area, engrave a label).  A
*profile* maps each operation to a colour, a DXF colour index (ACI), a line
type and a stroke for one kind of target.  SVG and DXF read the same profile.
Profiles are values: ``Style`` and ``Profile`` are frozen, a profile's styles
and the ``PROFILES`` table are read-only mappings (``dataclasses.replace``
makes a variant).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from types import MappingProxyType


class Operation(StrEnum):
    LABEL = "label"
    MOUNTAIN = "mountain"
    VALLEY = "valley"
    GLUE = "glue"
    CUT = "cut"


# Machines cut in file order: engrave and score first, cuts next, outline last,
# so the part does not move before its creases are made.
CUT_ORDER = (Operation.LABEL, Operation.MOUNTAIN, Operation.VALLEY, Operation.GLUE, Operation.CUT)


@dataclass(frozen=True)
class Style:
    colour: str             # exact SVG colour (#RRGGBB)
    aci: int                # AutoCAD colour index for DXF layers
    linetype: str           # DXF linetype name
    dasharray: str | None   # SVG stroke-dasharray in mm, or None for solid
    width: float            # SVG stroke width in mm


@dataclass(frozen=True)
class Profile:
    name: str
    description: str
    styles: Mapping[Operation, Style]
    border_colour: str | None = None     # simulator: the outline is a "border", not a cut
    opacity_from_angle: bool = False     # simulator: stroke-opacity = |fold angle| / 180
    merge_collinear: bool = True         # chain connected crease segments into polylines
    user_unit: float = 1.0               # mm per SVG user unit
    flat: bool = False                   # no <g> layers: every element at the top level

    def __post_init__(self) -> None:
        styles = dict(self.styles)
        for op, style in styles.items():
            if not isinstance(op, Operation) or not isinstance(style, Style):
                raise TypeError(f"profile {self.name!r}: styles map an Operation to a Style, got {op!r}: {style!r}")
        if self.user_unit <= 0:
            raise ValueError(f"profile {self.name!r}: user_unit = {self.user_unit!r} mm must be > 0")
        object.__setattr__(self, "styles", MappingProxyType(styles))

    def __hash__(self) -> int:             # a read-only mapping is not hashable itself
        return hash((self.name, tuple(self.styles.items()), self.user_unit, self.flat))

    def has(self, op: Operation) -> bool:
        return op in self.styles


HAIR = 0.02   # laser hairline, mm

PROFILES: Mapping[str, Profile] = MappingProxyType({
    "laser": Profile(
        "laser",
        "laser cutter (LightBurn palette colours): red cut, blue mountain score, green valley score, "
        "orange glue mark, black engraved label",
        {
            Operation.CUT: Style("#FF0000", 1, "CONTINUOUS", None, HAIR),
            Operation.MOUNTAIN: Style("#0000FF", 5, "CONTINUOUS", None, HAIR),
            Operation.VALLEY: Style("#00E000", 3, "CONTINUOUS", None, HAIR),
            Operation.GLUE: Style("#FF8000", 30, "CONTINUOUS", None, HAIR),
            Operation.LABEL: Style("#000000", 7, "CONTINUOUS", None, HAIR),
        },
    ),
    "simulator": Profile(
        "simulator",
        "Origami Simulator importer: black border, red mountain, blue valley, green cut; "
        "stroke-opacity = fold angle / 180; 0.1 mm user units so short creases survive its 3-unit merge",
        {
            Operation.CUT: Style("#00FF00", 3, "CONTINUOUS", None, 0.2),
            Operation.MOUNTAIN: Style("#FF0000", 1, "CONTINUOUS", None, 0.2),
            Operation.VALLEY: Style("#0000FF", 5, "CONTINUOUS", None, 0.2),
        },
        border_colour="#000000", opacity_from_angle=True, merge_collinear=False, user_unit=0.1, flat=True,
    ),
    "print": Profile(
        "print",
        "monochrome print for hand cutting and scoring: solid cut, dash-dot mountain, dashed valley, "
        "dotted glue area",
        {
            Operation.CUT: Style("#000000", 7, "CONTINUOUS", None, 0.3),
            Operation.MOUNTAIN: Style("#000000", 7, "DASHDOT", "3 1 0.6 1", 0.2),
            Operation.VALLEY: Style("#000000", 7, "DASHED", "2 1.2", 0.2),
            Operation.GLUE: Style("#000000", 7, "DOT", "0.4 1", 0.15),
            Operation.LABEL: Style("#000000", 7, "CONTINUOUS", None, 0.1),
        },
    ),
})


def profile(name: str) -> Profile:
    if name not in PROFILES:
        from ..errors import SpecError

        raise SpecError("profile", f"unknown profile {name!r}", "one of " + ", ".join(PROFILES))
    return PROFILES[name]
