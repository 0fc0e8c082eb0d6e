"""The project file: what to make (parts), from what (materials), on what (machine), and how to write it.

A project is one frozen value.  ``load_project(path)`` reads TOML and
``project_from_dict`` validates it; every problem is one ``SpecError`` whose
parameter is the key path in the file (``machine.kerf``, ``parts[1].count``,
``materials.paper.thickness``), so the CLI prints one clear line::

    [project]
    name = "juggler"
    [machine]
    bed = "laser-600x400"        # a preset, "600x400", "24x12in" or [w, h] in mm
    profile = "laser"            # colour/layer profile of SVG and DXF (laser or print)
    kerf = 0.0                   # mm; cut outlines are offset by kerf / 2
    perforation = [2.0, 1.0]     # optional: score lines as cut/bridge dashes, mm
    margin = 10.0                # blank border of the sheet, mm
    gap = 3.0                    # space between parts, mm (> 0: parts never share a line)
    [materials.synthetic-paper]
    thickness = 0.2              # mm
    areal_density = 250          # g/m^2 (optional; gives part and sheet masses)
    sheet = [600, 400]           # stock sheet size (optional; default: the bed)
    [materials.acrylic-3mm]
    thickness = 3.0
    density = 1.19               # g/cm^3 (optional, instead of areal_density)
    [[parts]]
    preset = "juggler"           # or a [parts.spec] table, as in `rebo pattern --spec`
    count = 3
    [[parts]]
    kind = "robot"               # the juggler kit: 3 tabbed springs and both plates per robot
    material = "synthetic-paper" # the springs' material
    plate_material = "acrylic-3mm"
    [output]
    formats = ["svg", "dxf", "pdf", "tiled"]
    tile_paper = "a4"            # a4 or letter
    tile_overlap = 10.0          # mm
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import SpecError
from ..formats.drawing import MAX_DASH, MIN_DASH
from .beds import BEDS, PAPERS, Size, parse_size

SHEET_PROFILES = ("laser", "print")
FORMATS = ("svg", "dxf", "pdf", "tiled", "png")
DEFAULT_FORMATS = ("svg", "dxf", "pdf", "tiled")
_NAME = re.compile(r"\A[A-Za-z0-9][A-Za-z0-9_.-]{0,63}\Z")       # \Z: "$" would let a trailing newline in
MIN_PDF_MARGIN = 5.0      # the true-size PDF's scale bar lives in the bottom margin


def rekey(exc: SpecError, prefix: str) -> SpecError:
    """The same error, its parameter prefixed with where it sits in the project file."""
    text = str(exc)
    message = text[len(exc.parameter) + 2:] if text.startswith(exc.parameter + ": ") else text
    if exc.feasible and message.endswith("; try " + exc.feasible):
        message = message[: -len("; try " + exc.feasible)]
    feasible = exc.feasible
    if prefix and feasible and feasible.startswith(exc.parameter + " = "):
        feasible = f"{prefix}.{feasible}"          # "kerf = 0.15" -> "machine.kerf = 0.15"
    return SpecError(f"{prefix}.{exc.parameter}" if prefix else exc.parameter, message, feasible)


def check_name(value: Any, key: str) -> str:
    """Names end up in file names: letters, digits, '-', '_', '.' only."""
    if not isinstance(value, str) or not _NAME.match(value) or ".." in value:
        raise SpecError(key, f"= {value!r} must be 1-64 letters, digits, '-', '_' or '.' "
                        "(it becomes part of file names)", f'{key.rsplit(".", 1)[-1]} = "rebo"')
    return value


def _number(value: Any, key: str, lo: float = 0.0, hi: float = math.inf, *, strict: bool = False,
            example: str = "1") -> float:
    bad = isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
    if bad or value < lo or value > hi or (strict and value <= lo):
        bound = (f"> {lo:g}" if strict else f">= {lo:g}") + ("" if hi == math.inf else f" and <= {hi:g}")
        raise SpecError(key, f"= {value!r} must be a number {bound}", f"{key} = {example}")
    return float(value)


def _keys(data: Any, allowed: tuple[str, ...], where: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise SpecError(where, f"must be a table, got {data!r}", f"[{where}]")
    for key in data:
        if key not in allowed:
            raise SpecError(f"{where}.{key}" if where else key, "unknown key", "one of " + ", ".join(allowed))
    return data


MAX_THICKNESS = 20.0      # mm: paper up to laser-cut acrylic plates
MM2_PER_M2 = 1e6
G_PER_M2_PER_G_CM3_MM = 1e3   # 1 g/cm^3 over 1 mm of thickness weighs 1000 g/m^2


@dataclass(frozen=True)
class Material:
    """A sheet material: thickness (mm); areal density (g/m^2) or density (g/cm^3), both
    optional; stock sheet size."""

    name: str
    thickness: float = 0.2
    areal_density: float | None = None
    sheet: Size | None = None
    description: str = ""
    density: float | None = None

    def __post_init__(self) -> None:
        check_name(self.name, "name")
        object.__setattr__(self, "thickness", _number(self.thickness, "thickness", 0.0, MAX_THICKNESS, strict=True,
                                                      example="0.2"))
        if self.areal_density is not None:
            object.__setattr__(self, "areal_density", _number(self.areal_density, "areal_density", 0.0, 1e5,
                                                              strict=True, example="250"))
        if self.density is not None:
            object.__setattr__(self, "density", _number(self.density, "density", 0.0, 30.0, strict=True,
                                                        example="1.19"))
            if self.areal_density is not None:
                raise SpecError("density", f"= {self.density:g} g/cm^3 and areal_density = "
                                f"{self.areal_density:g} g/m^2 are both given; a material's mass per area comes "
                                "from one of them", "only density = 1.19 (g/cm^3), or only areal_density = 250 "
                                "(g/m^2)")
        if self.sheet is not None:
            object.__setattr__(self, "sheet", parse_size(self.sheet, "sheet"))

    @property
    def grams_per_m2(self) -> float | None:
        """Mass per sheet area: the areal density, or density x thickness (None if neither is known)."""
        if self.areal_density is not None:
            return self.areal_density
        return None if self.density is None else self.density * self.thickness * G_PER_M2_PER_G_CM3_MM

    def mass_g(self, area_mm2: float) -> float | None:
        per_m2 = self.grams_per_m2
        return None if per_m2 is None else area_mm2 / MM2_PER_M2 * per_m2


@dataclass(frozen=True)
class Machine:
    """The cutter: bed size, colour/layer profile, kerf, perforation, sheet margin and part gap (mm)."""

    bed: Size = BEDS["laser-600x400"]
    profile: str = "laser"
    kerf: float = 0.0
    perforation: tuple[float, float] | None = None
    margin: float = 10.0
    gap: float = 3.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "bed", parse_size(self.bed, "bed"))
        if self.profile not in SHEET_PROFILES:
            raise SpecError("profile", f"= {self.profile!r} is not a sheet profile "
                            "(the simulator profile is for single patterns)", "one of " + ", ".join(SHEET_PROFILES))
        object.__setattr__(self, "kerf", _number(self.kerf, "kerf", 0.0, 1.0, example="0.15"))
        object.__setattr__(self, "margin", _number(self.margin, "margin", 0.0, 100.0, example="10"))
        # A gap > 0 is what guarantees that no two parts share (and double) a cut line.
        object.__setattr__(self, "gap", _number(self.gap, "gap", 0.0, 100.0, strict=True, example="3"))
        if self.gap < self.kerf:
            raise SpecError("gap", f"= {self.gap:g} mm is less than the kerf {self.kerf:g} mm: "
                            "neighbouring cuts would merge", f"gap >= {self.kerf:g}")
        if self.perforation is not None:
            p = self.perforation
            if isinstance(p, str):
                try:
                    p = tuple(float(v) for v in p.split("/"))
                except ValueError:
                    p = (p,)
            if not isinstance(p, (list, tuple)) or len(p) != 2:
                raise SpecError("perforation", f"= {self.perforation!r} must be [cut, bridge] in mm", "[2.0, 1.0]")
            cut = _number(p[0], "perforation", MIN_DASH, MAX_DASH, example="[2.0, 1.0]")
            bridge = _number(p[1], "perforation", MIN_DASH, MAX_DASH, example="[2.0, 1.0]")
            object.__setattr__(self, "perforation", (cut, bridge))


@dataclass(frozen=True)
class OutputOptions:
    """What to write: formats, tiled paper and overlap (mm), labels, job sheet, archive."""

    stem: str = "rebo"
    formats: tuple[str, ...] = DEFAULT_FORMATS
    tile_paper: Size = PAPERS["a4"]
    tile_overlap: float = 10.0
    printer_margin: float = 12.0
    labels: bool = True
    glue_marks: bool = True
    jobsheet: bool = True
    zip: bool = False

    def __post_init__(self) -> None:
        check_name(self.stem, "stem")
        fmts = (self.formats,) if isinstance(self.formats, str) else self.formats
        if not isinstance(fmts, (list, tuple)) or not all(isinstance(f, str) for f in fmts):
            raise SpecError("formats", f"= {self.formats!r} must be a list of strings", '["svg", "dxf", "pdf"]')
        bad = [f for f in fmts if f not in FORMATS]
        if bad or not fmts:
            raise SpecError("formats", f"unknown format {bad[0]!r}" if bad else "names no format",
                            "a list of " + ", ".join(FORMATS))
        object.__setattr__(self, "formats", tuple(dict.fromkeys(fmts)))
        object.__setattr__(self, "tile_paper", parse_size(self.tile_paper, "tile_paper", PAPERS))
        object.__setattr__(self, "tile_overlap", _number(self.tile_overlap, "tile_overlap", 0.0, 50.0, example="10"))
        object.__setattr__(self, "printer_margin", _number(self.printer_margin, "printer_margin", 8.0, 30.0,
                                                           example="12"))
        for key in ("labels", "glue_marks", "jobsheet", "zip"):
            if not isinstance(getattr(self, key), bool):
                raise SpecError(key, f"= {getattr(self, key)!r} must be true or false", f"{key} = true")


@dataclass(frozen=True)
class PartEntry:
    """One line of the part list: a kind (``spring``, or one another module registered),
    a name, a count, a material, whether 90-degree rotation is allowed, and the
    kind's own options (for a spring: ``preset`` or a ``spec`` table)."""

    kind: str
    name: str
    count: int = 1
    material: str = ""
    rotate: bool = True
    options: Mapping[str, Any] = field(default_factory=dict)
    index: int = 0                  # position in the file, for error messages

    def __post_init__(self) -> None:
        check_name(self.name, "name")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or not 1 <= self.count <= 10000:
            raise SpecError("count", f"= {self.count!r} must be a whole number from 1 to 10000", "count = 1")
        if not isinstance(self.rotate, bool):
            raise SpecError("rotate", f"= {self.rotate!r} must be true or false", "rotate = true")
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))

    @property
    def where(self) -> str:
        return f"parts[{self.index}]"


@dataclass(frozen=True)
class Project:
    name: str
    parts: tuple[PartEntry, ...]
    materials: Mapping[str, Material]
    machine: Machine = Machine()
    output: OutputOptions = OutputOptions()

    def __post_init__(self) -> None:
        check_name(self.name, "project.name")
        if not self.parts:
            raise SpecError("parts", "the project lists no parts", '[[parts]] with preset = "juggler"')
        if not self.materials:
            raise SpecError("materials", "the project has no material", "[materials.paper] with thickness = 0.2")
        object.__setattr__(self, "materials", MappingProxyType(dict(self.materials)))
        seen: set[str] = set()
        for p in self.parts:
            if p.name in seen:
                raise SpecError(f"{p.where}.name", f"= {p.name!r} is used by two parts", "a unique name per part")
            seen.add(p.name)
            if p.material not in self.materials:
                raise SpecError(f"{p.where}.material", f"= {p.material!r} is not a material of the project",
                                "one of " + ", ".join(self.materials))
        if ("pdf" in self.output.formats or "tiled" in self.output.formats) and \
                self.machine.margin < MIN_PDF_MARGIN:
            raise SpecError("machine.margin", f"= {self.machine.margin:g} mm leaves no room for the PDF scale bar "
                            f"(needs >= {MIN_PDF_MARGIN:g} mm)", "machine.margin = 10, or no pdf/tiled in "
                            "output.formats")

    def sheet_size(self, material: str) -> Size:
        """Where parts of ``material`` may go: the stock sheet laid on the bed, trimmed to the bed."""
        bed, sheet = self.machine.bed, self.materials[material].sheet
        if sheet is None:
            return bed
        w, h = sheet.width, sheet.height
        if (w > bed.width or h > bed.height) and (h <= bed.width and w <= bed.height):
            w, h = h, w                      # turn the sheet to lie on the bed
        w, h = min(w, bed.width), min(h, bed.height)
        return Size(f"{w:g}x{h:g}mm", w, h, f"{material} sheet on {bed.name}")

    def with_changes(self, **changes: Any) -> Project:
        return replace(self, **changes)


# -- reading a file --------------------------------------------------------------------------------

TOP_KEYS = ("project", "machine", "materials", "parts", "output")
MACHINE_KEYS = ("bed", "profile", "kerf", "perforation", "margin", "gap")
MATERIAL_KEYS = ("thickness", "areal_density", "density", "sheet", "description")
OUTPUT_KEYS = ("stem", "formats", "tile_paper", "tile_overlap", "printer_margin", "labels", "glue_marks",
               "jobsheet", "zip")
PART_COMMON = ("kind", "name", "count", "material", "rotate")
DEFAULT_MATERIAL = "paper"


def _build(cls, data: dict[str, Any], where: str, **extra: Any):
    try:
        return cls(**data, **extra)
    except SpecError as exc:
        raise rekey(exc, where) from None


def project_from_dict(data: dict[str, Any]) -> Project:
    """Validate a parsed project file; raises SpecError naming the offending key."""
    _keys(data, TOP_KEYS, "")
    head = _keys(data.get("project", {}), ("name",), "project")
    name = head.get("name", "rebo")
    machine = _build(Machine, dict(_keys(data.get("machine", {}), MACHINE_KEYS, "machine")), "machine")
    out_table = dict(_keys(data.get("output", {}), OUTPUT_KEYS, "output"))
    if "stem" not in out_table and isinstance(name, str) and _NAME.match(name):
        out_table["stem"] = name             # files are named after the project unless told otherwise
    output = _build(OutputOptions, out_table, "output")
    raw_materials = data.get("materials") or {DEFAULT_MATERIAL: {}}
    if not isinstance(raw_materials, dict):
        raise SpecError("materials", "must be a table of named materials", "[materials.paper]")
    materials = {}
    for key, table in raw_materials.items():
        check_name(key, f"materials.{key}")
        materials[key] = _build(Material, dict(_keys(table, MATERIAL_KEYS, f"materials.{key}")),
                                f"materials.{key}", name=key)
    raw_parts = data.get("parts")
    if raw_parts is None:
        raise SpecError("parts", "the project lists no parts", '[[parts]] with preset = "juggler"')
    if not isinstance(raw_parts, list):
        raise SpecError("parts", "must be an array of tables ([[parts]])", '[[parts]] with preset = "juggler"')
    entries = []
    for i, table in enumerate(raw_parts):
        where = f"parts[{i}]"
        if not isinstance(table, dict):
            raise SpecError(where, f"must be a table, got {table!r}", '[[parts]] with preset = "juggler"')
        common = {k: table[k] for k in PART_COMMON if k in table}
        common.setdefault("kind", "spring")
        common.setdefault("name", _default_name(table, i))
        if "material" not in common:
            if len(materials) > 1:
                raise SpecError(f"{where}.material", "is needed when the project has several materials",
                                "one of " + ", ".join(materials))
            common["material"] = next(iter(materials))
        options = {k: v for k, v in table.items() if k not in PART_COMMON}
        entries.append(_build(PartEntry, common, where, options=options, index=i))
    return _build(Project, {}, "", name=name, parts=tuple(entries), materials=materials, machine=machine,
                  output=output)


KIND_NAMES = {"robot": "juggler", "plate": "juggler"}     # a default name for kinds without a preset


def _default_name(table: dict[str, Any], index: int) -> str:
    preset = table.get("preset")
    if isinstance(preset, str) and _NAME.match(preset):
        return preset
    return KIND_NAMES.get(table.get("kind", "spring"), f"part{index + 1}")


def load_project(path: Path) -> Project:
    from ..tomlfile import read_toml

    return project_from_dict(read_toml(path, "project", "a path to a project .toml file"))


JUGGLER = "juggler"


def project_for_design(design: Any, name: str = "rebo", count: int = 1) -> Project:
    """A one-part project for `rebo build --preset NAME` or a spec given by flags
    (``design`` is a ReboSpec or DoubleSpec), with every other setting at its default;
    the material's thickness is the design's.  The unchanged ``juggler`` preset stands for
    the whole juggler: ``count`` robots (``juggler_project``)."""
    from ..pattern.presets import preset

    if name == JUGGLER and design == preset(JUGGLER):
        return juggler_project(count=count)
    layers = design.parts().values() if hasattr(design, "parts") else [design]
    thickness = max(s.thickness for s in layers)
    project = project_from_dict({"project": {"name": name}, "parts": [{"name": name, "count": count}],
                                 "materials": {DEFAULT_MATERIAL: {"thickness": thickness}},
                                 "output": {"stem": name}})
    entry = replace(project.parts[0], options={"design": design})
    return replace(project, parts=(entry,))


def juggler_project(robot: Any = None, name: str = JUGGLER, count: int = 1) -> Project:
    """``count`` juggler robots (``assembly.robot.RobotSpec``, default: the paper's): their tabbed
    springs on paper, their plates on acrylic, with the densities the bill of materials uses."""
    from ..assembly.bom import ACRYLIC_DENSITY
    from ..assembly.robot import RobotSpec
    from ..fold3d.measure import AREAL_DENSITY_G_M2

    robot = robot if robot is not None else RobotSpec()
    paper = max(s.thickness for s in robot.spring.parts().values())
    acrylic = f"acrylic-{robot.plate.thickness:g}mm"
    project = project_from_dict({
        "project": {"name": name}, "output": {"stem": name},
        "materials": {DEFAULT_MATERIAL: {"thickness": paper, "areal_density": AREAL_DENSITY_G_M2},
                      acrylic: {"thickness": robot.plate.thickness, "density": ACRYLIC_DENSITY,
                                "description": "cast acrylic (PMMA)"}},
        "parts": [{"kind": "robot", "name": name, "count": count, "material": DEFAULT_MATERIAL,
                   "plate_material": acrylic}]})
    entry = replace(project.parts[0], options={**project.parts[0].options, "design": robot})
    return replace(project, parts=(entry,))
