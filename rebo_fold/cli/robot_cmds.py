"""`rebo robot`: every file needed to build the juggler (springs, plates, pulleys, BOM, preview)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..errors import SpecError
from . import app


def _opt(flag: str, text: str, **kw: Any):
    return typer.Option(flag, help=text, **kw)


# flag value -> (table, key) in the robot spec (see assembly.robot.RobotSpec.from_dict)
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


def _load_toml(path: Path) -> dict[str, Any]:
    import tomllib

    if not path.is_file():
        raise SpecError("--spec", f"file {path} not found", "a path to a .toml file")
    try:
        return tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SpecError("--spec", f"{path} is not valid TOML ({exc})") from None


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


def robot_spec(spec_file: Path | None, flags: dict[str, Any]):
    """The RobotSpec from an optional TOML file ([robot] table or top level), flags on top."""
    from ..assembly.robot import RobotSpec

    data: dict[str, Any] = {}
    if spec_file:
        raw = _load_toml(spec_file)
        data = raw.get("robot", raw)
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for name, value in flags.items():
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
    out: Annotated[Path, _opt("--out", "Output folder.", file_okay=False)] = Path("build/robot"),
    force: Annotated[bool, _opt("--force", "Overwrite existing files.")] = False,
) -> None:
    """Write the juggler's springs (with tabs), plates, pulley, BOM and assembly preview, plus a manifest."""
    flags = {k: v for k, v in locals().items() if k in FLAG_TARGETS or k == "motor_torque"}
    from ..formats.robot_bundle import robot_outputs, robot_summary

    try:
        design = robot_spec(spec, flags)
        outputs = robot_outputs(design, preview=preview, note=lambda t: typer.echo(f"rebo: {t}", err=True))
    except SpecError as exc:
        raise in_flag_terms(exc) from None
    manifest = outputs.commit(out, force=force)
    for rel, data, meta in outputs.files:
        typer.echo(f"{out / rel}  ({meta['format']}, {meta['part']}, {len(data)} bytes)")
    typer.echo(f"{manifest}  (manifest)")
    for line in robot_summary(outputs):
        typer.echo(f"rebo: {line}", err=True)
