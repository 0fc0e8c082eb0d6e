"""`rebo robot`: every file needed to build the juggler (springs, plates, pulleys, BOM, preview)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..errors import SpecError
from .app import app
from .output import out_folder, print_files, say, write_bundle
from .progress import progress
from .spec_options import ForceOpt, QuietOpt


def _opt(flag: str, text: str, **kw: Any):
    return typer.Option(flag, help=text, **kw)


@app.command()
def robot(
    spec: Annotated[Optional[Path], _opt("--spec", "TOML robot spec: tables params, plate, tabs, motor, sensor, "
                                         "pulley, tendon, spring.outer, spring.inner.", dir_okay=False)] = None,
    plate_radius: Annotated[Optional[float], _opt("--plate-radius",
                                                  "Plate circumradius d (spring axes), mm [35].")] = None,
    pulley_radius: Annotated[Optional[float], _opt("--pulley-radius", "Pulley winding radius r_p, mm [10].")] = None,
    plate_thickness: Annotated[Optional[float], _opt("--plate-thickness", "Acrylic thickness, mm [3].")] = None,
    motor_torque: Annotated[Optional[float], _opt("--motor-torque", "Motor torque limit tau_c, N·m "
                                                  "(sets l_min = l_max - (tau_c/r_p)/K_s).")] = None,
    l_max: Annotated[Optional[float], _opt("--l-max", "Actuator rest length, mm [88].")] = None,
    l_min: Annotated[Optional[float], _opt("--l-min", "Shortest actuator length, mm [66].")] = None,
    stiffness: Annotated[Optional[float], _opt("--stiffness", "K_s of one spring, N/m [1035].")] = None,
    motor_holes: Annotated[Optional[int], _opt("--motor-holes", "Bracket holes per motor, 2 or 4 [4].")] = None,
    motor_hole_diameter: Annotated[Optional[float], _opt("--motor-hole-diameter", "Bracket hole Ø, mm [3.4].")] = None,
    motor_hole_spacing: Annotated[Optional[float], _opt("--motor-hole-spacing", "Hole spacing across the radial "
                                                        "line, mm [16].")] = None,
    motor_hole_pitch: Annotated[Optional[float], _opt("--motor-hole-pitch", "Hole spacing along the radial "
                                                      "line (4 holes), mm [8].")] = None,
    motor_offset: Annotated[Optional[float], _opt("--motor-offset", "Hole pattern centre beyond the spring "
                                                  "axis, mm [28].")] = None,
    sensor_diameter: Annotated[Optional[float], _opt("--sensor-diameter", "Force sensor Ø, mm [18.3].")] = None,
    sensor_wire_hole: Annotated[Optional[float], _opt("--sensor-wire-hole", "Sensor wire hole Ø, mm [3].")] = None,
    tab_count: Annotated[Optional[int], _opt("--tab-count", "Mounting tabs per spring end and layer [3].")] = None,
    tab_width: Annotated[Optional[float], _opt("--tab-width", "Mounting tab width, mm [10].")] = None,
    tab_length: Annotated[Optional[float], _opt("--tab-length", "Mounting tab length, mm [8].")] = None,
    slot_clearance: Annotated[Optional[float], _opt("--slot-clearance",
                                                    "Slot clearance over the tab, mm [0.3].")] = None,
    tendon_hole: Annotated[Optional[float], _opt("--tendon-hole", "Tendon hole Ø, mm [2.5].")] = None,
    bore: Annotated[Optional[float], _opt("--bore", "Pulley shaft bore Ø, mm [6.2].")] = None,
    kerf: Annotated[Optional[float], _opt("--kerf", "Laser kerf for the plates, mm [0].")] = None,
    preview: Annotated[bool, _opt("--preview/--no-preview", "Write the assembly GLB and PNG.")] = True,
    out: Annotated[Path, _opt("--out", "Output folder.", file_okay=False)] = Path("out/robot"),
    force: ForceOpt = False, quiet: QuietOpt = False,
) -> None:
    """Write the juggler's springs (with tabs), plates, pulley, BOM and assembly preview, plus a manifest."""
    from .. import jobs
    from ..jobs.hardware import FLAG_TARGETS, in_flag_terms, robot_spec, summary

    flags = {k: v for k, v in locals().items() if k in FLAG_TARGETS or k == "motor_torque"}
    out_folder(out)
    try:
        with progress(quiet) as report:
            result = jobs.robot(robot_spec(spec, flags), preview=preview, progress=report)
    except SpecError as exc:
        raise in_flag_terms(exc) from None
    print_files(result, out, write_bundle(result, out, force), "format", "part")
    for line in summary(result):
        say(line)
