"""`rebo workspace`, `rebo trajectory` and `rebo juggle`: the juggler robot.

Only parsing, calling and reporting; numpy, scipy, matplotlib and trimesh
are imported inside the command functions so ``rebo --help`` stays fast.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import SpecError
from . import UserError, app
from .spec_options import check_output_file

UNITS = {"length": "mm", "volume": "mm^3", "time": "s", "angle": "deg", "velocity": "mm/s",
         "mass": "kg", "stiffness": "N/m", "damping": "N*s/m", "energy": "J", "power": "W"}

JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
PlotOpt = Annotated[Optional[Path], typer.Option("--plot", help="Write a PNG figure to this file.", dir_okay=False)]
CsvOpt = Annotated[Optional[Path], typer.Option("--csv", help="Write the data as CSV to this file.", dir_okay=False)]
OutOpt = Annotated[Optional[Path], typer.Option("--out", help="Write every output (+ manifest.json) to this folder.",
                                                file_okay=False)]
ForceOpt = Annotated[bool, typer.Option("--force", help="Overwrite existing files.")]
DOpt = Annotated[float, typer.Option("--d", help="Plate circumradius d, mm.")]
LMaxOpt = Annotated[float, typer.Option("--l-max", help="Actuator rest length l_max (motor zero), mm.")]
LMinOpt = Annotated[Optional[float], typer.Option("--l-min", help="Shortest actuator length, mm [66].")]
PulleyOpt = Annotated[float, typer.Option("--pulley-radius", help="Tendon pulley radius r_p, mm.")]
StiffOpt = Annotated[float, typer.Option("--stiffness", help="Stiffness K_s of one spring, N/m.")]
TorqueOpt = Annotated[Optional[float], typer.Option("--torque-limit",
                                                    help="Motor torque limit tau_c, N*m: sets l_min = l_max - "
                                                         "(tau_c/r_p)/K_s.")]


def _robot(d: float, l_max: float, l_min: float | None, pulley_radius: float, stiffness: float,
           torque_limit: float | None):
    from ..assembly.params import JugglerParams

    common = dict(d=d, l_max=l_max, pulley_radius=pulley_radius, spring_stiffness=stiffness)
    if torque_limit is not None:
        if l_min is not None:
            raise SpecError("--torque-limit", "cannot be combined with --l-min (it sets l_min)", "one of them")
        return JugglerParams.from_torque_limit(torque_limit, **common)
    return JugglerParams(l_min=66.0 if l_min is None else l_min, **common)


def _write_file(path: Path, data: bytes | str, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """One output file, atomically; never overwrites without --force."""
    from ..formats.writer import atomic_write

    check_output_file(path, force, suffixes, flag)
    atomic_write(path, data.encode() if isinstance(data, str) else data)


def _clean(obj):
    """JSON-safe: NaN/inf → None, numpy scalars → floats."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item") and not isinstance(obj, (str, bytes)):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _echo_json(payload: dict) -> None:
    typer.echo(json.dumps(_clean({"units": UNITS, **payload}), indent=1, allow_nan=False))


def _read_text(path: Path, flag: str) -> str:
    if not path.is_file():
        raise SpecError(flag, f"file {path} not found", "a path to a CSV file")
    try:
        return path.read_text()
    except UnicodeDecodeError:
        raise SpecError(flag, f"{path} is not a text CSV file", "a UTF-8 CSV file") from None


# --------------------------------------------------------------------------- workspace

def _boundary_csv(params, edges) -> str:
    from ..assembly.kinematics import lengths_to_motor_angles
    from ..formats.csv import boundary_csv

    return boundary_csv(edges, [lengths_to_motor_angles(params, e["lengths"]) for e in edges])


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
    out: OutOpt = None, force: ForceOpt = False, as_json: JsonOpt = False,
) -> None:
    """Workspace volume (quadrature and mesh), convex hull, bounding box; draw and export it."""
    params = _robot(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    if not 1 <= order <= 200:
        raise SpecError("--order", f"= {order} must be in [1, 200]", "--order 16")
    if not 2 <= mesh_resolution <= 400:
        raise SpecError("--mesh-resolution", f"= {mesh_resolution} must be in [2, 400]", "--mesh-resolution 32")
    from ..formats import render
    from ..assembly.workspace import boundary_edges, boundary_mesh, summarize

    summary = summarize(params, order=order, mesh_resolution=mesh_resolution)
    report = summary.as_dict()
    edges = boundary_edges(params)
    solid = boundary_mesh(params, mesh_resolution)

    def picture() -> bytes:
        from ..formats.juggler_plots import workspace_png

        return workspace_png(params, edges, boundary_mesh(params, 12))

    if plot:
        _write_file(plot, picture(), force, (".png",), "--plot")
    if mesh:
        fmt = mesh.suffix.lower().lstrip(".")
        if fmt not in ("stl", "glb"):
            raise UserError(f"--mesh {mesh}: the file name must end in .stl or .glb")
        _write_file(mesh, render(solid, fmt), force, (".stl", ".glb"), "--mesh")
    if csv:
        _write_file(csv, _boundary_csv(params, edges), force, (".csv",), "--csv")
    if out:
        from ..formats.writer import OutputSet, dumps_json

        files = OutputSet("workspace", extra={"params": params.as_dict()})
        files.add("workspace.png", picture(), format="png", part="workspace", profile="-")
        files.add("workspace.stl", render(solid, "stl"), format="stl", part="workspace",
                  profile="-", units="mm")
        files.add("workspace.glb", render(solid, "glb"), format="glb", part="workspace",
                  profile="-", units="m, +Y up")
        files.add("boundary_test.csv", _boundary_csv(params, edges), format="csv", part="boundary edges",
                  profile="-")
        files.add("workspace.json", dumps_json(_clean(report)), format="json", part="summary", profile="-")
        _commit(files, out, force)
    if as_json:
        _echo_json(report)
        return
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

def _parse_center(text: str | None):
    if text is None:
        return None
    try:
        values = [float(v) for v in text.replace(" ", "").split(",")]
    except ValueError:
        values = []
    if len(values) != 3:
        raise SpecError("--center", f"= {text!r} must be three numbers x,y,z in mm", "--center 0,0,77")
    return values


@app.command()
def trajectory(
    kind: Annotated[str, typer.Argument(help="circle or waypoints.")],
    radius: Annotated[Optional[float], typer.Option("--radius", help="Circle radius, mm [7 horizontal, "
                                                                     "6 vertical: the paper's tests].")] = None,
    plane: Annotated[str, typer.Option("--plane", help="horizontal, vertical (x-z) or vertical-yz.")] = "horizontal",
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
    as_json: JsonOpt = False,
) -> None:
    """Plan a circle or a waypoint path, check it is reachable, write motor-angle commands."""
    if kind not in ("circle", "waypoints"):
        raise SpecError("KIND", f"= {kind!r} is not a trajectory kind", "circle or waypoints")
    params = _robot(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    from ..assembly import trajectory as tr
    from ..formats.csv import trajectory_csv

    if kind == "circle":
        if waypoints is not None:
            raise SpecError("--waypoints", "only applies to `rebo trajectory waypoints`", "drop --waypoints")
        if plane not in tr.PLANES:
            raise SpecError("--plane", f"= {plane!r} is not a circle plane", "--plane horizontal, vertical or "
                            "vertical-yz")
        if radius is None:
            radius = 7.0 if plane == "horizontal" else 6.0
        path = tr.circle(params, radius, plane, _parse_center(center), period, rate, cycles)
    else:
        if waypoints is None:
            raise SpecError("--waypoints", "is required for `rebo trajectory waypoints`", "--waypoints path.csv")
        pts, times = tr.read_points_csv(_read_text(waypoints, "--waypoints"), "--waypoints")
        path = tr.waypoints(params, pts, times, speed, rate)
    report = tr.require_feasible(path)
    tracking = None
    mt = mp = None
    if measured is not None:
        mp, mt = tr.read_points_csv(_read_text(measured, "--measured"), "--measured")
        if mt is None:
            raise SpecError("--measured", "CSV needs a t_s column", "a header t_s,x_mm,y_mm,z_mm")
        tracking = tr.tracking_error(path, mt, mp)
    if csv:
        _write_file(csv, trajectory_csv(path), force, (".csv",), "--csv")
    if plot:
        from ..formats.juggler_plots import tracking_png

        _write_file(plot, tracking_png(path, mt, mp), force, (".png",), "--plot")
    payload = {"kind": kind, "params": params.as_dict(), "feasibility": report.as_dict(),
               "tracking": tracking.as_dict() if tracking else None}
    if kind == "circle":
        payload["circle"] = {"radius_mm": path.radius, "plane": path.plane, "center_mm": list(path.center),
                             "period_s": period, "cycles": cycles}
    if out:
        from ..formats.juggler_plots import tracking_png
        from ..formats.writer import OutputSet, dumps_json

        files = OutputSet("trajectory", extra={"kind": kind})
        files.add("commands.csv", trajectory_csv(path), format="csv", part="motor commands", profile="-")
        files.add("trajectory.png", tracking_png(path, mt, mp), format="png", part="trajectory", profile="-")
        files.add("report.json", dumps_json(_clean({"units": UNITS, **payload})), format="json", part="report",
                  profile="-")
        _commit(files, out, force)
    if as_json:
        _echo_json(payload)
        return
    f = report
    what = (f"{kind}: radius {path.radius:g} mm, {path.plane}, centre [{', '.join(f'{c:g}' for c in path.center)}] mm"
            if kind == "circle" else f"waypoints: {len(pts)} points from {waypoints}")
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
    ball: Annotated[str, typer.Option("--ball", help="shot-1kg, shot-1.4kg, medicine-225g or medicine-450g.")]
    = "shot-1kg",
    precompression: Annotated[float, typer.Option("--precompression", help="Spring pre-compression p_com, mm.")]
    = 12.5,
    damping: Annotated[float, typer.Option("--damping", help="Spring damping B_s, N*s/m.")] = 5.0,
    restitution: Annotated[Optional[float], typer.Option("--restitution", help="Override the ball's touchdown "
                                                                              "speed retention (0, 1].")] = None,
    mass: Annotated[Optional[float], typer.Option("--mass", help="Override the ball's mass, kg.")] = None,
    paddle_mass: Annotated[float, typer.Option("--paddle-mass", help="Paddle mass moving with the ball, kg.")] = 0.0,
    separation: Annotated[str, typer.Option("--separation", help="rest-length (paper) or zero-force.")]
    = "rest-length",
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
    as_json: JsonOpt = False,
) -> None:
    """Simulate the juggler bounce by bounce; steady apex, its stability and basin; plots."""
    params = _robot(d, l_max, l_min, pulley_radius, stiffness, torque_limit)
    from ..assembly.juggling import Ball, JugglingModel, Separation, get_ball, simulate
    from ..assembly import juggling_map as jm
    from ..formats.csv import bounces_csv

    chosen = get_ball(ball)
    if restitution is not None or mass is not None:
        chosen = Ball(chosen.name, chosen.mass if mass is None else mass,
                      chosen.restitution if restitution is None else restitution, chosen.description)
    if separation not in [s.value for s in Separation]:
        raise SpecError("--separation", f"= {separation!r} is not a separation rule", "rest-length or zero-force")
    if not 1 <= bounces <= 100000:
        raise SpecError("--bounces", f"= {bounces} must be in [1, 100000]", "--bounces 20")
    model = JugglingModel(ball=chosen, precompression=precompression, damping=damping, robot=params,
                          paddle_mass=paddle_mass, separation=separation)
    if start_apex <= -precompression:
        raise SpecError("--start-apex", f"= {start_apex:g} mm must be above the pre-compressed paddle "
                        f"(> -{precompression:g} mm)", "--start-apex 100")

    calibration = None
    if calibrate is not None:
        pairs = jm.read_calibration_csv(_read_text(calibrate, "--calibrate"))
        calibration = jm.calibrate(pairs, chosen, model, fit_restitution=fit_restitution)
        chosen = Ball(chosen.name, chosen.mass, calibration.restitution, chosen.description)
        model = model.replace(ball=chosen, damping=calibration.damping)

    run = simulate(model, start_apex, bounces)
    fp = jm.fixed_point(model, guess=max(run.apexes[-1], 1.0) if math.isfinite(run.apexes[-1]) else 100.0)
    basin = jm.basin(model, fp=fp)
    payload = {"model": model.as_dict(), "params": params.as_dict(), "start_apex_mm": start_apex,
               "bounces": [{"bounce": i + 1, **b.as_dict()} for i, b in enumerate(run.bounces)],
               "fixed_point": fp.as_dict(), "basin": basin.as_dict(),
               "calibration": calibration.as_dict() if calibration else None}

    def artefacts():
        import numpy as np

        from ..formats import juggler_plots as plots

        heights = np.linspace(0.0, max(3 * fp.apex, 2 * start_apex, 50.0), 61)
        nxt = jm.return_map_curve(model, heights)
        starts = sorted({start_apex, 0.0, 0.5 * fp.apex, 2.5 * fp.apex + 20})
        runs = [run] + [simulate(model, s, max(bounces, 12)) for s in starts if s != start_apex]
        title = f"{chosen.name}, p_com = {precompression:g} mm, B_s = {model.damping:.3g} N·s/m"
        from ..formats.csv import return_map_csv

        rmap_csv = return_map_csv(heights, nxt)
        return heights, nxt, runs, title, rmap_csv, plots

    if csv:
        _write_file(csv, bounces_csv(run), force, (".csv",), "--csv")
    if plot:
        heights, nxt, runs, title, _, plots = artefacts()
        _write_file(plot, plots.juggle_png(runs, heights, nxt, fp, title), force, (".png",), "--plot")
    if out:
        import numpy as np

        from ..assembly.juggling import BALLS
        from ..formats.writer import OutputSet, dumps_json

        heights, nxt, runs, title, rmap_csv, plots = artefacts()
        pre = np.linspace(1.0, params.stroke, 12)
        states = jm.steady_states(list(BALLS.values()), pre, model)
        curves = {n: np.array([fp.apex if fp else np.nan for fp in row]) for n, row in states.items()}
        beyond = {n: np.array([bool(fp and fp.bounce.beyond_hookean) for fp in row]) for n, row in states.items()}
        from ..formats.csv import apex_csv

        curve_csv = apex_csv(pre, curves, beyond)
        files = OutputSet("juggle", extra={"model": _clean(model.as_dict())})
        files.add("bounces.csv", bounces_csv(run), format="csv", part="bounces", profile="-")
        files.add("return_map.csv", rmap_csv, format="csv", part="return map", profile="-")
        files.add("apex_vs_precompression.csv", curve_csv, format="csv", part="apex vs precompression", profile="-")
        files.add("juggle.png", plots.juggle_png(runs, heights, nxt, fp, title), format="png", part="summary",
                  profile="-")
        files.add("transient.png", plots.transient_png(runs, fp.apex, title), format="png", part="transient",
                  profile="-")
        files.add("return_map.png", plots.return_map_png(heights, nxt, fp, run.apexes, title), format="png",
                  part="return map", profile="-")
        files.add("apex_vs_precompression.png", plots.apex_vs_precompression_png(pre, curves, beyond), format="png",
                  part="apex vs precompression", profile="-")
        files.add("summary.json", dumps_json(_clean({"units": UNITS, **payload})), format="json", part="summary",
                  profile="-")
        _commit(files, out, force)
    if as_json:
        _echo_json(payload)
        return
    _print_juggle(model, run, fp, basin, calibration)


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


def _commit(files, out: Path, force: bool) -> None:
    manifest = files.commit(out, force)
    typer.echo(f"rebo: wrote {len(files.files)} files and {manifest.name} to {out}", err=True)
