"""The juggler's build job: tabbed springs, plates, pulleys, bill of materials and assembly preview.

Everything is derived from one ``RobotSpec`` and the same tabbed patterns, so
slots, holes and tabs agree by construction; ``assembly.checks`` verifies the
rest and a robot that cannot be built is refused.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..outputs import JobResult, OutputSet
from .inputs import read_toml

# CLI flag (underscored) -> (table, key) in the robot spec (see assembly.robot.RobotSpec.from_dict)
FLAG_TARGETS = {
    "plate_radius": ("params", "d"), "pulley_radius": ("params", "pulley_radius"),
    "l_max": ("params", "l_max"), "l_min": ("params", "l_min"), "stiffness": ("params", "spring_stiffness"),
    "plate_thickness": ("plate", "thickness"), "slot_clearance": ("plate", "slot_clearance"),
    "tendon_hole": ("plate", "tendon_hole"), "kerf": ("plate", "kerf"),
    "motor_holes": ("motor", "holes"), "motor_hole_diameter": ("motor", "hole_diameter"),
    "motor_hole_spacing": ("motor", "spacing"), "motor_hole_pitch": ("motor", "pitch"),
    "motor_offset": ("motor", "offset"),
    "sensor_diameter": ("sensor", "diameter"), "sensor_wire_hole": ("sensor", "wire_hole"),
    "tab_count": ("tabs", "count"), "tab_width": ("tabs", "width"), "tab_length": ("tabs", "length"),
    "bore": ("pulley", "bore"),
}


def _flag_of(parameter: str) -> str | None:
    """The CLI flag that sets a spec parameter (``params.d`` or ``d`` -> ``--plate-radius``)."""
    for flag, (table, key) in FLAG_TARGETS.items():
        if parameter in (f"{table}.{key}", key if table == "params" else None):
            return "--" + flag.replace("_", "-")
    return "--motor-torque" if parameter in ("motor_torque", "torque_limit") else None


def in_flag_terms(exc: SpecError) -> SpecError:
    """The same refusal, naming the flag a CLI user would change (and the spec key)."""
    flag = _flag_of(exc.parameter)
    if flag is None:
        return exc
    text = str(exc)[len(exc.parameter) + 2:]
    if exc.feasible and text.endswith(f"; try {exc.feasible}"):
        text = text[: -len(f"; try {exc.feasible}")]
    feasible = exc.feasible
    if feasible and feasible.startswith(exc.parameter + " "):
        feasible = flag + feasible[len(exc.parameter):].replace(" = ", " ", 1)
    return SpecError(f"{flag} ({exc.parameter})", text, feasible)


def robot_spec(spec_file: Path | None = None, flags: dict[str, Any] | None = None) -> Any:
    """The RobotSpec from an optional TOML file ([robot] table or top level), flags on top."""
    from ..assembly.robot import RobotSpec

    data: dict[str, Any] = {}
    if spec_file:
        from ..tomlfile import table as a_table

        raw = read_toml(spec_file)
        data = a_table(raw["robot"], "robot", "[robot.params] with d = 35") if "robot" in raw else raw
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for name, value in (flags or {}).items():
        if value is None:
            continue
        if name == "motor_torque":
            data["motor_torque"] = value
            continue
        table, key = FLAG_TARGETS[name]
        target = data.setdefault(table, {})
        if not isinstance(target, dict):
            raise SpecError(table, "must be a table", f"[{table}]")
        target[key] = value
    return RobotSpec.from_dict(data)


def robot(spec: Any, *, preview: bool = True, options: Any = None,
          progress: Callable[[str], None] | None = None) -> JobResult[Any]:
    """Every file of the juggler ``spec``: springs (SVG, DXF, FOLD), plates (SVG, DXF with true
    circles and arcs), the pulley (STL, 3MF), the BOM (Markdown, JSON), the assembly (GLB, PNG)."""
    from ..assembly.bom import build_bom
    from ..assembly.checks import require, robot_checks, stroke_report
    from ..assembly.plates import plate_layout, tabbed_patterns
    from ..assembly.pulley import pulley_mesh
    from ..assembly.robot import N_LEGS
    from ..formats import render
    from ..formats.bom import bom_json, bom_markdown
    from ..formats.drawing import DrawOptions, build_drawing, plate_drawing
    from ..formats.dxf import drawing_to_dxf
    from ..formats.layers import PROFILES
    from ..formats.svg import drawing_to_svg
    from ..pattern.layout import PRINTED_SIDE_NOTE

    say = progress or (lambda _text: None)
    patterns = tabbed_patterns(spec)
    plates = {n: plate_layout(spec, n, patterns) for n in ("bottom", "top")}
    checks = robot_checks(spec, plates, patterns)
    require(checks)                                   # refuse a robot that cannot be built
    out = OutputSet("robot")
    files: dict[str, str] = {}
    meta: dict[str, Any]
    opts = options or DrawOptions()

    say("springs")
    for layer, pat in patterns.items():
        part = f"spring-{layer}"
        drawing = build_drawing(pat, "laser", opts)
        meta = dict(part=part, quantity=N_LEGS, units="mm", spec=pat.spec.to_dict(),
                    tabs=dataclasses.asdict(spec.layer_tabs()[layer]))
        out.add(f"{part}.svg", render(drawing, "svg", profile="laser"), format="svg", profile="laser", **meta)
        out.add(f"{part}.dxf", render(drawing, "dxf", profile="laser"), format="dxf", profile="laser", **meta)
        out.add(f"{part}.fold", render(pat, "fold"), format="fold", profile="-", **meta)
        files[part] = f"{part}.svg, {part}.dxf, {part}.fold"

    say("plates")
    laser = PROFILES["laser"]
    for plate in plates.values():
        plate_d = plate_drawing(plate, kerf=spec.plate.kerf)
        meta = dict(part=plate.part, quantity=1, units="mm", profile="laser", thickness_mm=plate.thickness,
                    plate_centre_mm=plate_d.metadata["plate_centre_mm"], seen_from="+z (above)")
        out.add(f"{plate.part}.svg", drawing_to_svg(plate_d, laser), format="svg", **meta)
        out.add(f"{plate.part}.dxf", drawing_to_dxf(plate_d, laser), format="dxf", **meta)
        files[plate.part] = f"{plate.part}.svg, {plate.part}.dxf"

    say("pulley")
    pulley = pulley_mesh(spec.params.pulley_radius, spec.pulley)
    meta = dict(part="pulley", quantity=N_LEGS, profile="-", radius_mm=spec.params.pulley_radius)
    out.add("pulley.stl", render(pulley, "stl"), format="stl", units="mm (STL has no units)", **meta)
    out.add("pulley.3mf", render(pulley, "3mf"), format="3mf", units="mm", **meta)
    files["pulley"] = "pulley.stl, pulley.3mf"

    say("bill of materials")
    bom = build_bom(spec, patterns, plates, float(pulley.volume), files)
    out.add("bom.md", bom_markdown(bom), format="md", part="bom", profile="-", units="mm, g")
    out.add("bom.json", bom_json(bom), format="json", part="bom", profile="-", units="mm, g")

    if preview:
        say("assembly preview")
        from ..assembly.preview import assembly_parts
        from ..formats.robot_preview import glb_bytes, preview_png

        parts = assembly_parts(spec, patterns, plates, pulley)
        out.add("assembly.glb", glb_bytes(parts), format="glb", part="assembly", profile="-",
                units="m, +Y up (glTF)", nodes=[p.name for p in parts])
        out.add("assembly.png", preview_png(parts), format="png", part="assembly", profile="preview")

    out.extra.update({
        "robot": spec.to_dict(),
        "printed_side": PRINTED_SIDE_NOTE,
        "stroke": stroke_report(spec),
        "checks": [c.as_dict() for c in checks],
        "masses_g": bom["masses"],
    })
    report = {k: out.extra[k] for k in ("stroke", "checks", "masses_g")}
    report["files"] = [{"path": f.path, "format": f.format, "part": f.meta.get("part"), "bytes": len(f.data)}
                       for f in out.files]
    return out.result(report, spec)


def summary(result: JobResult[Any]) -> list[str]:
    """Short human lines about a built robot (stroke, masses, checks)."""
    s: dict[str, Any] = result.report["stroke"]
    m: dict[str, Any] = result.report["masses_g"]
    checks = result.report["checks"]
    return [f"stroke: l_min = {s['l_min_mm']:.2f} mm (l_max {s['l_max_mm']:g} mm, tau_c {s['torque_limit_Nm']:.4f} "
            f"N·m, r_p {s['pulley_radius_mm']:g} mm, K_s {s['spring_stiffness_N_per_m']:g} N/m)",
            f"mass: spring {m['spring_g']:.1f} g (paper 16 g), compliant body {m['compliant_body_g']:.0f} g "
            f"(paper 220 g)",
            f"checks: {sum(c['ok'] for c in checks)}/{len(checks)} pass"]
