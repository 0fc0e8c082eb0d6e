"""`rebo workspace`, `rebo trajectory` and `rebo juggle`: the juggler robot.

Only parsing, calling and reporting; numpy, scipy, matplotlib and trimesh
are imported inside the command functions so ``rebo --help`` stays fast.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Optional

import typer

from ..choices import Ball, Plane, Separation, TrajectoryKind
from ..errors import SpecError
from .app import app
from .output import echo_json, say
from .progress import progress
from .spec_options import AllowLargeOpt, ForceOpt, JsonOpt, QuietOpt

if TYPE_CHECKING:  # pragma: no cover
    from ..outputs import JobResult

PlotOpt = Annotated[Optional[Path], typer.Option("--plot", help="Write a PNG figure to this file.", dir_okay=False)]
CsvOpt = Annotated[Optional[Path], typer.Option("--csv", help="Write the data as CSV to this file.", dir_okay=False)]
OutOpt = Annotated[Optional[Path], typer.Option("--out", help="Write every output (+ manifest.json) to this folder.",
                                                file_okay=False)]
DOpt = Annotated[float, typer.Option("--d", help="Plate circumradius d, mm.")]
LMaxOpt = Annotated[float, typer.Option("--l-max", help="Actuator rest length l_max (motor zero), mm.")]
LMinOpt = Annotated[Optional[float], typer.Option("--l-min", help="Shortest actuator length, mm [66].")]
PulleyOpt = Annotated[float, typer.Option("--pulley-radius", help="Tendon pulley radius r_p, mm.")]
StiffOpt = Annotated[float, typer.Option("--stiffness", help="Stiffness K_s of one spring, N/m.")]
TorqueOpt = Annotated[Optional[float], typer.Option("--torque-limit",
                                                    help="Motor torque limit tau_c, N*m: sets l_min = l_max - "
                                                         "(tau_c/r_p)/K_s.")]

SUFFIXES = {"plot": (".png",), "csv": (".csv",), "mesh": (".stl", ".glb")}


def _read_text(path: Path | None, flag: str) -> str | None:
    if path is None:
        return None
    if not path.is_file():
        raise SpecError(flag, f"file {path} not found", "a path to a CSV file")
    try:
        return path.read_text()
    except UnicodeDecodeError:
        raise SpecError(flag, f"{path} is not a text CSV file", "a UTF-8 CSV file") from None


def _check(singles: dict[str, Path | None], out: Path | None, force: bool) -> None:
    """Refuse every single output file (name, folder, existing) before any work is done."""
    from ..outputs import check_file, check_folder

    if out is not None:
        check_folder(out)
    for role, path in singles.items():
        if path is not None:
            check_file(path, force, SUFFIXES[role], f"--{role}")


def _write(result: JobResult[Any], singles: dict[str, Path | None], out: Path | None, force: bool) -> None:
    """The single files the flags name, then the bundle (its clashes checked before any file is written)."""
    from ..outputs import check_result, write_file, write_result

    if out is not None:
        check_result(result, out, force)
    for role, path in singles.items():
        if path is not None:
            key = f"mesh.{path.suffix.lower().lstrip('.')}" if role == "mesh" else role
            write_file(path, result.file(key).data, force, SUFFIXES[role], f"--{role}")
    if out is not None:
        manifest = write_result(result, out, force)
        say(f"wrote {len(result.bundle)} files and {manifest.name} to {out}")


def _params(d, l_max, l_min, pulley_radius, stiffness, torque_limit):
    from ..jobs.juggler import juggler_params

    return juggler_params(d, l_max, l_min, pulley_radius, stiffness, torque_limit)


# --------------------------------------------------------------------------- workspace

@app.command()
def workspace(
    d: DOpt = 35.0, l_max: LMaxOpt = 88.0, l_min: LMinOpt = None, pulley_radius: PulleyOpt = 10.0,
    stiffness: StiffOpt = 1035.0, torque_limit: TorqueOpt = None,
    order: Annotated[int, typer.Option("--order", help="Gauss-Legendre points per axis.")] = 16,
    mesh_resolution: Annotated[int, typer.Option("--mesh-resolution", help="Mesh grid cells per face edge.")] = 32,
    mesh: Annotated[Optional[Path], typer.Option("--mesh", help="Write the workspace solid (.stl in mm, .glb in "
                                                               "m, +Y up).", dir_okay=False)] = None,
    plot: PlotOpt = None, csv: Annotated[Optional[Path], typer.Option(
        "--csv", help="Write the open-loop boundary test (12 edges: lengths, points, motor angles).",
        dir_okay=False)] = None,
    out: OutOpt = None, force: ForceOpt = False, as_json: JsonOpt = False, allow_large: AllowLargeOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Workspace volume (quadrature and mesh), convex hull, bounding box; draw and export it."""
    from .. import jobs
    from ..choices import WorkspaceMesh

    params = _params(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    singles = {"plot": plot, "mesh": mesh, "csv": csv}
    _check(singles, out, force)
    with progress(quiet) as report:
        result = jobs.workspace(params, order=order, mesh_resolution=mesh_resolution, plot=plot is not None,
                                mesh=WorkspaceMesh(mesh.suffix.lower().lstrip(".")) if mesh else None,
                                csv=csv is not None, bundle=out is not None, allow_large=allow_large,
                                progress=report)
    _write(result, singles, out, force)
    if as_json:
        echo_json(result.report)
        return
    summary = result.values
    b = summary.bounds
    rows = [
        (f"volume (Gauss-Legendre, order {order})", f"{summary.volume:.4g} mm^3 ({summary.volume:.6f})"),
        (f"mesh volume ({mesh_resolution}x{mesh_resolution} per face)",
         f"{summary.mesh_volume:.6f} mm^3 (differs by {100 * summary.mesh_relative_difference:.4f} %)"),
        ("convex hull volume", f"{summary.hull_volume:.6f} mm^3 (workspace fills "
                               f"{100 * summary.volume / summary.hull_volume:.1f} %)"),
        ("bounding box x", f"[{b[0, 0]:.3f}, {b[1, 0]:.3f}] mm"),
        ("             y", f"[{b[0, 1]:.3f}, {b[1, 1]:.3f}] mm"),
        ("             z", f"[{b[0, 2]:.3f}, {b[1, 2]:.3f}] mm"),
        ("motor angles", f"[{params.motor_angle_range[0]:.2f}, 0] deg (r_p = {params.pulley_radius:g} mm)"),
    ]
    lines = [f"Juggler workspace: image of [{params.l_min:g}, {params.l_max:g}]^3 mm, d = {params.d:g} mm"]
    lines += [f"  {label:<36}{value}" for label, value in rows]
    lines.append("  quadrature convergence:   order  volume_mm3         rel_error")
    lines += [f"  {'':<24}{n:>7}  {v:<17.10f}  {e:.2e}" for n, v, e in summary.convergence]
    typer.echo("\n".join(lines))


# --------------------------------------------------------------------------- trajectory

@app.command()
def trajectory(
    kind: Annotated[str, typer.Argument(help="circle or waypoints.")],
    radius: Annotated[Optional[float], typer.Option("--radius", help="Circle radius, mm [7 horizontal, "
                                                                     "6 vertical: the paper's tests].")] = None,
    plane: Annotated[Plane, typer.Option("--plane", help="Circle plane (vertical: x-z).")] = Plane.HORIZONTAL,
    center: Annotated[Optional[str], typer.Option("--center", help="Circle centre x,y,z in mm "
                                                                   "[0,0,(l_min+l_max)/2].")] = None,
    period: Annotated[float, typer.Option("--period", help="Time per revolution, s.")] = 2.0,
    cycles: Annotated[float, typer.Option("--cycles", help="Revolutions.")] = 1.0,
    rate: Annotated[float, typer.Option("--rate", help="Command rate, Hz.")] = 100.0,
    waypoints: Annotated[Optional[Path], typer.Option("--waypoints", help="CSV with x_mm,y_mm,z_mm[,t_s].",
                                                      dir_okay=False)] = None,
    speed: Annotated[float, typer.Option("--speed", help="Path speed for waypoints without t_s, mm/s.")] = 20.0,
    measured: Annotated[Optional[Path], typer.Option("--measured", help="Measured CSV t_s,x_mm,y_mm,z_mm: "
                                                                        "report tracking error.",
                                                     dir_okay=False)] = None,
    d: DOpt = 35.0, l_max: LMaxOpt = 88.0, l_min: LMinOpt = None, pulley_radius: PulleyOpt = 10.0,
    stiffness: StiffOpt = 1035.0, torque_limit: TorqueOpt = None,
    csv: CsvOpt = None, plot: PlotOpt = None, out: OutOpt = None, force: ForceOpt = False,
    as_json: JsonOpt = False, allow_large: AllowLargeOpt = False,
) -> None:
    """Plan a circle or a waypoint path, check it is reachable, write motor-angle commands."""
    from .. import jobs
    from ..jobs.juggler import parse_center

    if kind not in ("circle", "waypoints"):
        raise SpecError("KIND", f"= {kind!r} is not a trajectory kind", "circle or waypoints")
    params = _params(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    singles = {"csv": csv, "plot": plot}
    _check(singles, out, force)
    result = jobs.trajectory(params, TrajectoryKind(kind), radius=radius, plane=plane, center=parse_center(center),
                             period=period, cycles=cycles, rate=rate,
                             waypoints_csv=_read_text(waypoints, "--waypoints"), speed=speed,
                             measured_csv=_read_text(measured, "--measured"), plot=plot is not None,
                             csv=csv is not None, bundle=out is not None, allow_large=allow_large)
    _write(result, singles, out, force)
    if as_json:
        echo_json(result.report)
        return
    v = result.values
    path, f, tracking = v.path, v.feasibility, v.tracking
    what = (f"{kind}: radius {path.radius:g} mm, {path.plane}, centre [{', '.join(f'{c:g}' for c in path.center)}] mm"
            if kind == "circle" else f"waypoints: {v.waypoint_count} points from {waypoints}")
    lines = [what,
             f"  feasible                 yes ({f.n_samples} samples over {path.t[-1]:.3f} s at {rate:g} Hz)",
             f"  closest approach         {f.min_margin:.3f} mm to an actuator limit",
             f"  actuator lengths         [{f.length_range[0]:.3f}, {f.length_range[1]:.3f}] mm "
             f"(limits [{params.l_min:g}, {params.l_max:g}])",
             f"  motor angles             [{f.motor_range[0]:.2f}, {f.motor_range[1]:.2f}] deg",
             f"  peak motor speed         {f.max_motor_speed:.1f} deg/s",
             f"  peak path speed          {f.max_speed:.2f} mm/s"]
    if f.max_radius is not None:
        lines.append(f"  largest feasible radius  {f.max_radius:.3f} mm (same centre and plane)")
    if tracking:
        lines.append(f"  tracking RMS error       {tracking.rms:.4f} mm"
                     + (f" ({tracking.rms_percent_radius:.2f} % of radius)" if tracking.rms_percent_radius else ""))
        lines.append(f"  tracking max error       {tracking.max:.4f} mm over {tracking.n_samples} samples")
    if csv:
        lines.append(f"  commands written to      {csv}")
    typer.echo("\n".join(lines))


# --------------------------------------------------------------------------- juggle

@app.command()
def juggle(
    ball: Annotated[Ball, typer.Option("--ball", help="The ball.")] = Ball.SHOT_1KG,
    precompression: Annotated[float, typer.Option("--precompression", help="Spring pre-compression p_com, mm.")]
    = 12.5,
    damping: Annotated[float, typer.Option("--damping", help="Spring damping B_s, N*s/m.")] = 5.0,
    restitution: Annotated[Optional[float], typer.Option("--restitution", help="Override the ball's touchdown "
                                                                              "speed retention (0, 1].")] = None,
    mass: Annotated[Optional[float], typer.Option("--mass", help="Override the ball's mass, kg.")] = None,
    paddle_mass: Annotated[float, typer.Option("--paddle-mass", help="Paddle mass moving with the ball, kg.")] = 0.0,
    separation: Annotated[Separation, typer.Option("--separation", help="When the ball leaves the paddle: at the "
                                                                        "rest length (paper) or at zero force.")]
    = Separation.REST_LENGTH,
    start_apex: Annotated[float, typer.Option("--start-apex", help="Apex of the first drop, mm above the paddle "
                                                                   "rest.")] = 100.0,
    bounces: Annotated[int, typer.Option("--bounces", help="Bounces to simulate.")] = 20,
    calibrate: Annotated[Optional[Path], typer.Option("--calibrate", help="Fit B_s to a CSV precompression_mm,"
                                                                          "apex_mm of steady apexes.",
                                                      dir_okay=False)] = None,
    fit_restitution: Annotated[bool, typer.Option("--fit-restitution", help="With --calibrate, also fit the "
                                                                            "ball's restitution.")] = False,
    d: DOpt = 35.0, l_max: LMaxOpt = 88.0, l_min: LMinOpt = None, pulley_radius: PulleyOpt = 10.0,
    stiffness: StiffOpt = 1035.0, torque_limit: TorqueOpt = None,
    csv: CsvOpt = None, plot: PlotOpt = None, out: OutOpt = None, force: ForceOpt = False,
    as_json: JsonOpt = False, allow_large: AllowLargeOpt = False, quiet: QuietOpt = False,
) -> None:
    """Simulate the juggler bounce by bounce; steady apex, its stability and basin; plots."""
    from .. import jobs

    params = _params(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    singles = {"csv": csv, "plot": plot}
    _check(singles, out, force)
    with progress(quiet) as report:
        result = jobs.juggle(params, ball=ball, precompression=precompression, damping=damping,
                             restitution=restitution, mass=mass, paddle_mass=paddle_mass, separation=separation,
                             start_apex=start_apex, bounces=bounces, calibrate_csv=_read_text(calibrate, "--calibrate"),
                             fit_restitution=fit_restitution, plot=plot is not None, csv=csv is not None,
                             bundle=out is not None, allow_large=allow_large, progress=report)
    _write(result, singles, out, force)
    if as_json:
        echo_json(result.report)
        return
    v = result.values
    _print_juggle(v.model, v.run, v.fixed_point, v.basin, v.calibration)


def _print_juggle(model, run, fp, basin, calibration) -> None:
    b = fp.bounce
    lines = [f"Juggling {model.ball.name} ({model.ball.mass:g} kg, restitution {model.ball.restitution:g}): "
             f"p_com = {model.precompression:g} mm, B_s = {model.damping:.4g} N*s/m, K_es = {model.stiffness:g} N/m",
             "  bounce   apex_mm   contact_mm/s   hit_s    max_comp_mm   next_apex_mm"]
    for i, x in enumerate(run.bounces, 1):
        flag = "  captured" if x.captured else ("  beyond Hookean range" if x.beyond_hookean else "")
        lines.append(f"  {i:>6}  {x.apex:>8.2f}  {x.contact_velocity:>13.1f}  {x.hit_duration:>7.4f}  "
                     f"{x.max_compression:>11.2f}  {x.next_apex:>13.2f}{flag}")
    iv = basin.interval
    lines += [
        f"  steady apex               {fp.apex:.3f} mm above the paddle rest position",
        f"  return-map slope          {fp.slope:.4f} ({'stable' if fp.stable else 'unstable'})",
        f"  contact velocity          {b.contact_velocity:.1f} mm/s",
        f"  hit duration              {b.hit_duration:.4f} s",
        f"  max compression           {b.max_compression:.2f} mm (Hookean limit {model.hookean_limit:g} mm)",
        f"  energy injected           {b.energy_injected:.4f} J (1/2 K_es p_com^2)",
        f"  mean power during hit     {b.mean_power:.2f} W",
        f"  flight time               {b.flight_time:.4f} s (motors must re-compress within it)",
        "  basin of attraction       " + (f"[{iv[0]:.1f}, {iv[1]:.1f}] mm of the swept "
                                          f"[{basin.starts[0]:.1f}, {basin.starts[-1]:.1f}] mm" if iv else "empty"),
    ]
    if calibration:
        lines.append(f"  calibrated                B_s = {calibration.damping:.4g} N*s/m, restitution "
                     f"{calibration.restitution:.4g}, RMS residual {calibration.rms_residual:.3f} mm")
    typer.echo("\n".join(lines))
