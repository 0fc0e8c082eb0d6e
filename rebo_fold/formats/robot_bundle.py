"""Every file a lab needs to build the juggler, rendered in memory as one OutputSet.

Springs (tabbed crease patterns: SVG, DXF, FOLD), both plates (SVG, DXF with
true circles and arcs, from the same drawing model and writers), the pulley (STL, 3MF), the bill of materials
(Markdown, JSON) and the assembly preview (GLB, PNG).  Everything is derived
from one ``RobotSpec`` and the same tabbed patterns, so slots, holes and
tabs agree by construction; ``assembly.checks`` verifies the rest.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable


from ..assembly.robot import N_LEGS, RobotSpec
from ..pattern.layout import PRINTED_SIDE_NOTE
from . import render
from .drawing import DrawOptions, build_drawing, plate_drawing
from .writer import OutputSet


def _progress(note: Callable[[str], None] | None, text: str) -> None:
    if note:
        note(text)


def robot_outputs(robot: RobotSpec, *, preview: bool = True, options: DrawOptions | None = None,
                  note: Callable[[str], None] | None = None) -> OutputSet:
    """Render every file of ``robot``; nothing is written until ``commit``."""
    from ..assembly.bom import build_bom
    from .bom import bom_json, bom_markdown
    from ..assembly.checks import require, robot_checks, stroke_report
    from ..assembly.plates import plate_layout, tabbed_patterns
    from ..assembly.pulley import pulley_mesh
    from .dxf import drawing_to_dxf
    from .layers import profile as get_profile
    from .svg import drawing_to_svg

    patterns = tabbed_patterns(robot)
    plates = {n: plate_layout(robot, n, patterns) for n in ("bottom", "top")}
    checks = robot_checks(robot, plates, patterns)
    require(checks)                                   # refuse a robot that cannot be built
    out = OutputSet("robot")
    files: dict[str, str] = {}
    opts = options or DrawOptions()

    _progress(note, "springs")
    for layer, pat in patterns.items():
        part = f"spring-{layer}"
        drawing = build_drawing(pat, "laser", opts)
        meta = dict(part=part, quantity=N_LEGS, units="mm", spec=pat.spec.to_dict(),
                    tabs=dataclasses.asdict(robot.layer_tabs()[layer]))
        out.add(f"{part}.svg", render(drawing, "svg", profile="laser"), format="svg", profile="laser", **meta)
        out.add(f"{part}.dxf", render(drawing, "dxf", profile="laser"), format="dxf", profile="laser", **meta)
        out.add(f"{part}.fold", render(pat, "fold"), format="fold", profile="-", **meta)
        files[part] = f"{part}.svg, {part}.dxf, {part}.fold"

    _progress(note, "plates")
    laser = get_profile("laser")
    for name, plate in plates.items():
        drawing = plate_drawing(plate, kerf=robot.plate.kerf)
        meta = dict(part=plate.part, quantity=1, units="mm", profile="laser", thickness_mm=plate.thickness,
                    plate_centre_mm=drawing.metadata["plate_centre_mm"], seen_from="+z (above)")
        out.add(f"{plate.part}.svg", drawing_to_svg(drawing, laser), format="svg", **meta)
        out.add(f"{plate.part}.dxf", drawing_to_dxf(drawing, laser), format="dxf", **meta)
        files[plate.part] = f"{plate.part}.svg, {plate.part}.dxf"

    _progress(note, "pulley")
    pulley = pulley_mesh(robot.params.pulley_radius, robot.pulley)
    meta = dict(part="pulley", quantity=N_LEGS, profile="-", radius_mm=robot.params.pulley_radius)
    out.add("pulley.stl", render(pulley, "stl"), format="stl", units="mm (STL has no units)", **meta)
    out.add("pulley.3mf", render(pulley, "3mf"), format="3mf", units="mm", **meta)
    files["pulley"] = "pulley.stl, pulley.3mf"

    _progress(note, "bill of materials")
    bom = build_bom(robot, patterns, plates, float(pulley.volume), files)
    out.add("bom.md", bom_markdown(bom), format="md", part="bom", profile="-", units="mm, g")
    out.add("bom.json", bom_json(bom), format="json", part="bom", profile="-", units="mm, g")

    if preview:
        _progress(note, "assembly preview")
        from ..assembly.preview import assembly_parts
        from .robot_preview import glb_bytes, preview_png

        parts = assembly_parts(robot, patterns, plates, pulley)
        out.add("assembly.glb", glb_bytes(parts), format="glb", part="assembly", profile="-",
                units="m, +Y up (glTF)", nodes=[p.name for p in parts])
        out.add("assembly.png", preview_png(parts), format="png", part="assembly", profile="preview")

    out.extra.update({
        "robot": robot.to_dict(),
        "printed_side": PRINTED_SIDE_NOTE,
        "stroke": stroke_report(robot),
        "checks": [c.as_dict() for c in checks],
        "masses_g": bom["masses"],
    })
    return out


def robot_summary(out: OutputSet) -> list[str]:
    """Short human lines about a rendered robot (for the CLI)."""
    s: dict[str, Any] = out.extra["stroke"]
    m: dict[str, Any] = out.extra["masses_g"]
    return [f"stroke: l_min = {s['l_min_mm']:.2f} mm (l_max {s['l_max_mm']:g} mm, tau_c {s['torque_limit_Nm']:.4f} "
            f"N·m, r_p {s['pulley_radius_mm']:g} mm, K_s {s['spring_stiffness_N_per_m']:g} N/m)",
            f"mass: spring {m['spring_g']:.1f} g (paper 16 g), compliant body {m['compliant_body_g']:.0f} g "
            f"(paper 220 g)",
            f"checks: {sum(c['ok'] for c in out.extra['checks'])}/{len(out.extra['checks'])} pass"]
