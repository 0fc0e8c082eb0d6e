"""Turning what a user typed into validated values: the design, comma lists, CUT/BRIDGE pairs.

The CLI and the server both call these, so a bad value gets the same words
from either.  A design comes from, in order: a TOML spec file or a preset
(default: the paper's juggler outer layer), then any spec field overrides
it.  For a double-layer design only the fields both layers share may be
overridden; per-layer values go in a TOML file with [outer] and [inner] tables.
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Any, TypeVar

from ..errors import SpecError
from ..pattern.double import DoubleSpec
from ..pattern.spec import ReboSpec

Design = ReboSpec | DoubleSpec
C = TypeVar("C", bound=StrEnum)

# spec field -> the CLI flag that sets it
FLAG_NAMES = {
    "n_sides": "--sides", "n_layers": "--layers", "layer_height": "--layer-height",
    "cone_angle": "--cone-angle", "base_side": "--base-side", "tuck": "--tuck",
    "theta_rule": "--theta-rule", "thickness": "--thickness", "glue_tab": "--glue-tab",
}
PER_LAYER = ("cone_angle", "base_side", "tuck", "glue_tab")


def overrides(**fields: Any) -> dict[str, Any]:
    """The spec fields actually given (value not None)."""
    return {k: v for k, v in fields.items() if v is not None}


def read_toml(path: Path, parameter: str = "spec") -> dict[str, Any]:
    from ..tomlfile import read_toml as read

    return read(path, parameter)


SPEC_EXAMPLE = "a [spring] table of spec fields, such as cone_angle = 45"


def design_from_dict(data: Any) -> Design:
    """A ReboSpec or DoubleSpec from parsed TOML: top-level keys, a [spring] table, or [outer] + [inner]."""
    from ..tomlfile import check_depth, table

    data = table(data, "spec", SPEC_EXAMPLE)
    check_depth(data, "spec")
    if "outer" in data or "inner" in data:
        return DoubleSpec.from_dict(data)
    if "spring" in data:
        others = sorted(k for k in data if k != "spring")
        if others:
            raise SpecError(others[0], "is given beside a [spring] table", "every spec field inside [spring]")
        return ReboSpec.from_dict(table(data["spring"], "spring", SPEC_EXAMPLE))
    return ReboSpec.from_dict(data)


TEXT_EXAMPLE = "a spec TOML (as --spec takes) or a FOLD file that rebo pattern or rebo fold wrote"


def design_in_text(name: str, text: str) -> Design:
    """The design in a file's text: a TOML spec (as ``--spec`` reads it) or the ``rebo:spec`` that a FOLD file
    of this toolkit carries (one layer: a FOLD file holds one crease pattern).  ``name``'s extension says which."""
    import json
    import tomllib

    from ..tomlfile import DEPTH_EXAMPLE, MAX_DEPTH

    suffix = name.rsplit(".", 1)[-1].lower() if "." in name else ""
    if suffix not in ("toml", "fold"):
        raise SpecError("name", f"= {name!r} is neither a .toml spec nor a .fold file", TEXT_EXAMPLE)
    try:
        data = tomllib.loads(text) if suffix == "toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, ValueError) as exc:
        kind = "TOML" if suffix == "toml" else "FOLD JSON"
        raise SpecError("text", f"{name} is not valid {kind} ({exc})", TEXT_EXAMPLE) from None
    except RecursionError:
        raise SpecError("text", f"{name} is nested deeper than {MAX_DEPTH} levels", DEPTH_EXAMPLE) from None
    if suffix == "fold":
        data = data.get("rebo:spec") if isinstance(data, dict) else None
        if not isinstance(data, dict):
            raise SpecError("text", f"{name} has no rebo:spec, so it was not written by rebo_fold", TEXT_EXAMPLE)
    return design_from_dict(data)          # depth-checked there, like a --spec file


def load_spec_file(path: Path) -> Design:
    return design_from_dict(read_toml(path))


def resolve_design(preset: str | None = None, spec_file: Path | None = None,
                   changes: dict[str, Any] | None = None, spec_data: dict[str, Any] | None = None) -> Design:
    """The design a command works on, validated.

    ``spec_data`` is what a spec file holds, already parsed (the server's JSON
    body); it takes the place of ``spec_file``.
    """
    from ..pattern.presets import preset as get_preset

    changes = changes or {}
    if preset is not None and (spec_file is not None or spec_data is not None):
        raise SpecError("preset", "cannot be combined with a spec file", "one of them")
    if spec_data is not None:
        design = design_from_dict(spec_data)
    elif spec_file is not None:
        design = load_spec_file(spec_file)
    elif preset is not None:
        design = get_preset(preset)          # an empty name is an unknown preset, not "no preset"
    else:
        return ReboSpec(**changes)
    if isinstance(design, DoubleSpec):
        per_layer = [FLAG_NAMES[k] for k in changes if k in PER_LAYER]
        if per_layer:
            raise SpecError(per_layer[0], "sets one layer, but the design has two",
                            "a TOML spec file with [outer] and [inner] tables")
        return DoubleSpec(outer=design.outer.replace(**changes), inner=design.inner.replace(**changes))
    return design.replace(**changes)


def choice_list(text: str, choice: type[C], flag: str) -> list[C]:
    """The members named by a comma list such as ``svg,dxf`` (each checked, duplicates dropped)."""
    known = tuple(m.value for m in choice)
    names = [f.strip().lower().lstrip(".") for f in text.split(",") if f.strip()]
    bad = [f for f in names if f not in known]
    if bad or not names:
        raise SpecError(flag, f"unknown value {bad[0] if bad else text!r}", "a comma list of " + ",".join(known))
    return [choice(n) for n in dict.fromkeys(names)]


def cut_bridge(text: str | None, flag: str = "--perforate") -> tuple[float, float] | None:
    """``"2/1"`` -> (2.0, 1.0): perforation cut and bridge lengths in mm."""
    if text is None:
        return None
    try:
        cut, bridge = (float(v) for v in text.split("/"))
    except ValueError:
        raise SpecError(flag, f"= {text!r} is not CUT/BRIDGE in mm", f"{flag} 2/1") from None
    return cut, bridge


def spec_warnings(design: Design, part: str = "both") -> tuple[str, ...]:
    """Each layer's spec warnings (e.g. buckling above 45 deg), prefixed with the layer's name."""
    from ..pattern.double import design_parts

    return tuple(f"{name}: {w}" for name, spec in design_parts(design, part).items() for w in spec.warnings())


def choice(value: Any, kind: type[C], name: str) -> C:
    """One member of ``kind`` from itself or its text; SpecError naming ``name`` otherwise."""
    try:
        return kind(str(value).strip().lower())
    except ValueError:
        known = ", ".join(m.value for m in kind)
        raise SpecError(name, f"= {value!r} is not one of {known}", f"{name} = {next(iter(kind)).value}") from None


def physics_level(level: Any) -> int | str:
    """``fast``, ``converged`` or a whole mesh level 1-40 (the physics model's discretisation)."""
    from ..stiffness.physics.layer.mesh import MAX_LEVEL, MIN_LEVEL
    from ..stiffness.physics.layer.solve import CONVERGED, FAST

    if level is None:
        return FAST
    text = str(level).strip().lower()
    if text in (FAST, CONVERGED):
        return text
    if not isinstance(level, bool) and text.isdigit() and MIN_LEVEL <= int(text) <= MAX_LEVEL:
        return int(text)
    raise SpecError("level", f"= {level!r} must be fast, converged or a whole number in "
                    f"[{MIN_LEVEL}, {MAX_LEVEL}]", "level = fast")


def stiffness_model(model: Any = None, *, sheet: Any = None, level: Any = None, twist: Any = None,
                    calibration: Path | None = None) -> Any:
    """The StiffnessModel a command names: ``law`` (the paper's fitted law, or a user calibration of it)
    or ``physics`` (the shell model on a preset or TOML sheet, at a level, with the twist held or free).
    Options of the other model are refused, naming them."""
    from ..choices import ModelName, Twist

    name = ModelName.LAW if model is None else choice(model, ModelName, "model")
    if name is ModelName.LAW:
        for field, value in (("sheet", sheet), ("level", level), ("twist", twist)):
            if value is not None:
                raise SpecError(field, "applies to the physics model only", "model = physics")
        from ..stiffness.calibration import load_calibration
        from ..stiffness.model import PAPER_LAW

        return load_calibration(calibration) if calibration is not None else PAPER_LAW
    if calibration is not None:
        raise SpecError("calibration", "fits the law to measured points; the physics model takes a sheet",
                        "sheet = FILE.toml")
    from ..stiffness.physics.layer.assemble import Rig
    from ..stiffness.physics.model import PhysicsModel
    from ..stiffness.physics.sheets.presets import resolve_sheet

    rig = Rig(twist=choice(twist, Twist, "twist").value) if twist is not None else Rig()
    return PhysicsModel(sheet=resolve_sheet(sheet), level=physics_level(level), rig=rig)
