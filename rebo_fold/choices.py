"""The named choices a user makes (parts, profiles, formats, views, planes, ...), as enums.

Each is a ``StrEnum``: a member equals its text (``Part.BOTH == "both"``), so
it works as a dict key, in file names and in messages, and the CLI accepts
it by that text.  This module imports nothing, so ``rebo --help`` can list
the choices without loading the toolkit.
"""

from __future__ import annotations

from enum import StrEnum


class Part(StrEnum):
    """Which layers of a design: the one layer of a single design, or one or both of a double."""

    SINGLE = "single"
    OUTER = "outer"
    INNER = "inner"
    BOTH = "both"


class Profile(StrEnum):
    """Colour and line profile of 2D files (see ``formats.layers``)."""

    LASER = "laser"
    SIMULATOR = "simulator"
    PRINT = "print"


class PatternFormat(StrEnum):
    SVG = "svg"
    DXF = "dxf"
    FOLD = "fold"
    PNG = "png"


class FoldFormat(StrEnum):
    STL = "stl"
    THREEMF = "3mf"
    OBJ = "obj"
    PLY = "ply"
    GLB = "glb"
    FOLD = "fold"


class View(StrEnum):
    """Views of the folded-state preview."""

    ISOMETRIC = "isometric"
    SIDE = "side"
    TOP = "top"
    CUT_AWAY = "cut-away"
    SECTIONS = "sections"


class DesignKind(StrEnum):
    """Springs ``rebo design`` may propose: single layers, concentric pairs, or both."""

    SINGLE = "single"
    DOUBLE = "double"
    BOTH = "both"


class ModelName(StrEnum):
    """The stiffness model of ``rebo stiffness`` and ``rebo design``: the paper's fitted law or the shell model."""

    LAW = "law"
    PHYSICS = "physics"


class Twist(StrEnum):
    """The physics rig's top plate: twist held (the default) or free."""

    HELD = "held"
    FREE = "free"


class TrajectoryKind(StrEnum):
    CIRCLE = "circle"
    WAYPOINTS = "waypoints"


class Plane(StrEnum):
    """Plane of a circle trajectory (vertical is the x-z plane)."""

    HORIZONTAL = "horizontal"
    VERTICAL = "vertical"
    VERTICAL_XZ = "vertical-xz"
    VERTICAL_YZ = "vertical-yz"


class Ball(StrEnum):
    """The paper's balls (see ``assembly.juggling.BALLS``)."""

    SHOT_1KG = "shot-1kg"
    SHOT_1_4KG = "shot-1.4kg"
    MEDICINE_225G = "medicine-225g"
    MEDICINE_450G = "medicine-450g"


class Separation(StrEnum):
    """When the ball leaves the paddle: at the spring's rest length (the paper) or where force is zero."""

    REST_LENGTH = "rest-length"
    ZERO_FORCE = "zero-force"


class WorkspaceMesh(StrEnum):
    STL = "stl"
    GLB = "glb"


def names(choice: type[StrEnum]) -> tuple[str, ...]:
    """The accepted texts of a choice, in order."""
    return tuple(m.value for m in choice)


class Protocol(StrEnum):
    """How the stiffness is measured: ``paper``, the paper's compression test done virtually."""

    PAPER = "paper"
