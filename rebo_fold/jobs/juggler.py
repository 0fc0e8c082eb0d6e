"""Jobs of the juggler robot: ``workspace``, ``trajectory`` and ``juggle``.

Each renders its single files (``role`` plot, csv, mesh.stl, mesh.glb) when
asked and its whole bundle with ``bundle=True``; the report is what ``--json``
prints (units first).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..choices import Ball, Plane, Separation, TrajectoryKind, WorkspaceMesh
from ..errors import SpecError
from ..outputs import JobResult, OutputSet
from ..units import JUGGLER_UNITS
from ..validate import number, whole
from . import bounds


def juggler_params(d: float = 35.0, l_max: float = 88.0, l_min: float | None = None, pulley_radius: float = 10.0,
                   stiffness: float = 1035.0, torque_limit: float | None = None) -> Any:
    """JugglerParams from the juggler commands' flags (``torque_limit`` sets l_min instead)."""
    from ..assembly.params import JugglerParams

    common = dict(d=d, l_max=l_max, pulley_radius=pulley_radius, spring_stiffness=stiffness)
    if torque_limit is not None:
        if l_min is not None:
            raise SpecError("torque_limit", "cannot be combined with l_min (it sets l_min)", "one of them")
        return JugglerParams.from_torque_limit(torque_limit, **common)
    return JugglerParams(l_min=66.0 if l_min is None else l_min, **common)


class _Files:
    """Adds a file when it is wanted as a single file (its role) or as part of the bundle."""

    def __init__(self, out: OutputSet, singles: set[str], bundle: bool) -> None:
        self.out, self.singles, self.bundle = out, singles, bundle

    def add(self, path: str, make: Callable[[], bytes | str], role: str | None = None, **meta: Any) -> None:
        if self.bundle or role in self.singles:
            self.out.add(path, make(), role=role, bundle=self.bundle, **meta)


# --------------------------------------------------------------------------- workspace

def workspace(params: Any, *, order: int = 16, mesh_resolution: int = 32, plot: bool = False,
              mesh: WorkspaceMesh | None = None, csv: bool = False, bundle: bool = False,
              allow_large: bool = False, progress: Callable[..., None] | None = None) -> JobResult[Any]:
    """Workspace volume (quadrature and mesh), convex hull, bounding box; its picture, solid and boundary test."""
    order = whole(order, "order", 1, 200, example=16)
    mesh_resolution = whole(mesh_resolution, "mesh_resolution", 2, 1000, example=32)
    bounds.WORKSPACE_CELLS.check(6 * mesh_resolution ** 2, allow_large)
    from ..assembly.kinematics import lengths_to_motor_angles
    from ..assembly.workspace import boundary_edges, boundary_mesh, summarize
    from ..formats import render
    from ..formats.csv import boundary_csv
    from ..formats.strict_json import dumps, json_ready

    report = progress or (lambda *_a, **_k: None)
    report("volume by quadrature and by mesh")
    summary = summarize(params, order=order, mesh_resolution=mesh_resolution)
    report("boundary and solid")
    values = summary.as_dict()
    edges = boundary_edges(params)
    solid = boundary_mesh(params, mesh_resolution)

    def picture() -> bytes:
        from ..formats.juggler_plots import workspace_png

        return workspace_png(params, edges, boundary_mesh(params, 12))

    singles = {r for r, on in (("plot", plot), ("csv", csv), (f"mesh.{mesh}", mesh is not None)) if on}
    out = OutputSet("workspace", extra={"params": params.as_dict()})
    files = _Files(out, singles, bundle)
    files.add("workspace.png", picture, "plot", format="png", part="workspace", profile="-")
    files.add("workspace.stl", lambda: render(solid, "stl"), "mesh.stl", format="stl", part="workspace", profile="-",
              units="mm")
    files.add("workspace.glb", lambda: render(solid, "glb"), "mesh.glb", format="glb", part="workspace",
              profile="-", units="m, +Y up")
    files.add("boundary_test.csv",
              lambda: boundary_csv(edges, [lengths_to_motor_angles(params, e["lengths"]) for e in edges]), "csv",
              format="csv", part="boundary edges", profile="-")
    files.add("workspace.json", lambda: dumps(values), format="json", part="summary", profile="-")
    return out.result(json_ready({"units": JUGGLER_UNITS, **values}), summary)


# --------------------------------------------------------------------------- trajectory

def parse_center(text: str | None) -> list[float] | None:
    """``"0,0,77"`` -> [0.0, 0.0, 77.0] (mm)."""
    if text is None:
        return None
    try:
        values = [float(v) for v in text.replace(" ", "").split(",")]
    except ValueError:
        values = []
    if len(values) != 3:
        raise SpecError("center", f"= {text!r} must be three numbers x,y,z in mm", "center = 0,0,77")
    return values


@dataclass(frozen=True)
class TrajectoryValues:
    path: Any                   # assembly.trajectory.Trajectory
    feasibility: Any
    tracking: Any | None
    waypoint_count: int | None


def trajectory(params: Any, kind: TrajectoryKind, *, radius: float | None = None,
               plane: Plane = Plane.HORIZONTAL, center: Sequence[float] | None = None, period: float = 2.0,
               cycles: float = 1.0, rate: float = 100.0, waypoints_csv: str | None = None, speed: float = 20.0,
               measured_csv: str | None = None, plot: bool = False, csv: bool = False,
               bundle: bool = False, allow_large: bool = False) -> JobResult[TrajectoryValues]:
    """Plan a circle or a waypoint path (CSV text x_mm,y_mm,z_mm[,t_s]), check it is reachable, and the
    motor-angle commands; with ``measured_csv`` (t_s,x_mm,y_mm,z_mm) the tracking error."""
    if kind not in tuple(TrajectoryKind):
        raise SpecError("KIND", f"= {kind!r} is not a trajectory kind", "circle or waypoints")
    import numpy as np

    from ..assembly import trajectory as tr
    from ..formats.csv import trajectory_csv
    from ..formats.strict_json import dumps, json_ready

    # the smallest values are what a motor can be told at all; below them the samples fall on top of each other
    period = number(period, "period", 0.01, 3600.0, unit="s", example=2.0)
    cycles = number(cycles, "cycles", 0.01, 1000.0, example=1.0)
    rate = number(rate, "rate", 1.0, 1e5, unit="Hz", example=100.0)
    speed = number(speed, "speed", 0.01, 1e4, unit="mm/s", example=20.0)
    if radius is not None:
        radius = number(radius, "radius", 0.01, 1000.0, unit="mm", example=7.0)
    if center is not None:
        center = [number(c, "center", -1e4, 1e4, unit="mm", example=0.0) for c in center]
    count = None
    if kind == TrajectoryKind.CIRCLE:
        bounds.TRAJECTORY_SAMPLES.check(cycles * period * rate, allow_large)
        if waypoints_csv is not None:
            raise SpecError("waypoints", "only apply to waypoint trajectories", "no waypoints for a circle")
        if plane not in tr.PLANES:
            raise SpecError("plane", f"= {plane!r} is not a circle plane", "plane = horizontal, vertical or "
                            "vertical-yz")
        if radius is None:
            radius = 7.0 if plane == Plane.HORIZONTAL else 6.0
        path = tr.circle(params, radius, str(plane), center, period, rate, cycles)
    else:
        if waypoints_csv is None:
            raise SpecError("waypoints", "are required for a waypoint trajectory", "waypoints = path.csv")
        pts, times = tr.read_points_csv(waypoints_csv, "waypoints")
        count = len(pts)
        length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0
        duration = float(times[-1] - times[0]) if times is not None and len(times) > 1 else length / speed
        bounds.TRAJECTORY_SAMPLES.check(duration * rate, allow_large)
        path = tr.waypoints(params, pts, times, speed, rate)
    feasible = tr.require_feasible(path)
    tracking = mt = mp = None
    if measured_csv is not None:
        mp, mt = tr.read_points_csv(measured_csv, "measured")
        if mt is None:
            raise SpecError("measured", "CSV needs a t_s column", "a header t_s,x_mm,y_mm,z_mm")
        tracking = tr.tracking_error(path, mt, mp)
    payload: dict[str, Any] = {"kind": str(kind), "params": params.as_dict(), "feasibility": feasible.as_dict(),
                               "tracking": tracking.as_dict() if tracking else None}
    if kind == TrajectoryKind.CIRCLE:
        payload["circle"] = {"radius_mm": path.radius, "plane": path.plane, "center_mm": list(path.center or ()),
                             "period_s": period, "cycles": cycles}
    report = json_ready({"units": JUGGLER_UNITS, **payload})

    def picture() -> bytes:
        from ..formats.juggler_plots import tracking_png

        return tracking_png(path, mt, mp)

    out = OutputSet("trajectory", extra={"kind": str(kind)})
    files = _Files(out, {r for r, on in (("plot", plot), ("csv", csv)) if on}, bundle)
    files.add("commands.csv", lambda: trajectory_csv(path), "csv", format="csv", part="motor commands", profile="-")
    files.add("trajectory.png", picture, "plot", format="png", part="trajectory", profile="-")
    files.add("report.json", lambda: dumps(report), format="json", part="report", profile="-")
    return out.result(report, TrajectoryValues(path, feasible, tracking, count))


# --------------------------------------------------------------------------- juggle

@dataclass(frozen=True)
class JuggleValues:
    model: Any
    run: Any
    fixed_point: Any
    basin: Any
    calibration: Any | None


def juggle(params: Any, *, ball: Ball = Ball.SHOT_1KG, precompression: float = 12.5, damping: float = 5.0,
           restitution: float | None = None, mass: float | None = None, paddle_mass: float = 0.0,
           separation: Separation = Separation.REST_LENGTH, start_apex: float = 100.0, bounces: int = 20,
           calibrate_csv: str | None = None, fit_restitution: bool = False, plot: bool = False, csv: bool = False,
           bundle: bool = False, allow_large: bool = False,
           progress: Callable[..., None] | None = None) -> JobResult[JuggleValues]:
    """Simulate the juggler bounce by bounce: steady apex, its stability and basin; with
    ``calibrate_csv`` (precompression_mm,apex_mm of steady apexes) fit B_s (and the restitution)."""
    import numpy as np

    from ..assembly import juggling_map as jm
    from ..assembly.juggling import BALLS, JugglingModel, get_ball, simulate
    from ..assembly.juggling import Ball as BallSpec
    from ..formats.csv import apex_csv, bounces_csv, return_map_csv
    from ..formats.strict_json import dumps, json_ready

    bounces = whole(bounces, "bounces", 1, 1_000_000, example=20)
    bounds.JUGGLE_BOUNCES.check(bounces, allow_large)
    damping = number(damping, "damping", 0.0, 1e4, unit="N*s/m", example=5.0)
    paddle_mass = number(paddle_mass, "paddle_mass", 0.0, 100.0, unit="kg", example=0.0)
    start_apex = number(start_apex, "start_apex", -1e4, 1e5, unit="mm", example=100.0)
    if mass is not None:
        mass = number(mass, "mass", 0.001, 100.0, unit="kg", example=1.0)           # a gram to a heavy shot
    if restitution is not None:
        restitution = number(restitution, "restitution", 0.01, 1.0, example=0.9)
    precompression = number(precompression, "precompression", 0.01, 1e4, unit="mm", example=12.5)
    chosen = get_ball(ball)
    if restitution is not None or mass is not None:
        chosen = BallSpec(chosen.name, chosen.mass if mass is None else mass,
                          chosen.restitution if restitution is None else restitution, chosen.description)
    if separation not in tuple(Separation):
        raise SpecError("separation", f"= {separation!r} is not a separation rule", "rest-length or zero-force")
    model = JugglingModel(ball=chosen, precompression=precompression, damping=damping, robot=params,
                          paddle_mass=paddle_mass, separation=separation)
    if start_apex <= -precompression:
        raise SpecError("start_apex", f"= {start_apex:g} mm must be above the pre-compressed paddle "
                        f"(> -{precompression:g} mm)", "start_apex = 100")
    calibration = None
    if calibrate_csv is not None:
        pairs = jm.read_calibration_csv(calibrate_csv)
        calibration = jm.calibrate(pairs, chosen, model, fit_restitution=fit_restitution)
        chosen = BallSpec(chosen.name, chosen.mass, calibration.restitution, chosen.description)
        model = model.replace(ball=chosen, damping=calibration.damping)

    report = progress or (lambda *_a, **_k: None)
    step = max(1, bounces // 200)            # a few hundred updates are plenty for a bar
    run = simulate(model, start_apex, bounces,
                   each=lambda i: report(f"bounce {i}/{bounces}", i / bounces) if i % step == 0 else None)
    report("fixed point and basin of attraction")
    fp = jm.fixed_point(model, guess=max(run.apexes[-1], 1.0) if math.isfinite(run.apexes[-1]) else 100.0)
    basin = jm.basin(model, fp=fp)
    payload = {"model": model.as_dict(), "params": params.as_dict(), "start_apex_mm": start_apex,
               "bounces": [{"bounce": i + 1, **b.as_dict()} for i, b in enumerate(run.bounces)],
               "fixed_point": fp.as_dict(), "basin": basin.as_dict(),
               "calibration": calibration.as_dict() if calibration else None}
    report = json_ready({"units": JUGGLER_UNITS, **payload})
    out = OutputSet("juggle", extra={"model": json_ready(model.as_dict())})
    files = _Files(out, {r for r, on in (("plot", plot), ("csv", csv)) if on}, bundle)
    files.add("bounces.csv", lambda: bounces_csv(run), "csv", format="csv", part="bounces", profile="-")
    if plot or bundle:
        from ..formats import juggler_plots as plots

        heights = np.linspace(0.0, max(3 * fp.apex, 2 * start_apex, 50.0), 61)
        nxt = jm.return_map_curve(model, heights)
        starts = sorted({start_apex, 0.0, 0.5 * fp.apex, 2.5 * fp.apex + 20})
        runs = [run] + [simulate(model, s, max(bounces, 12)) for s in starts if s != start_apex]
        title = f"{chosen.name}, p_com = {precompression:g} mm, B_s = {model.damping:.3g} N·s/m"
    if bundle:
        pre = np.linspace(1.0, params.stroke, 12)
        states = jm.steady_states(list(BALLS.values()), pre, model)
        curves = {n: np.array([s.apex if s else np.nan for s in row]) for n, row in states.items()}
        beyond = {n: np.array([bool(s and s.bounce.beyond_hookean) for s in row]) for n, row in states.items()}
        files.add("return_map.csv", lambda: return_map_csv(heights, nxt), format="csv", part="return map",
                  profile="-")
        files.add("apex_vs_precompression.csv", lambda: apex_csv(pre, curves, beyond), format="csv",
                  part="apex vs precompression", profile="-")
    files.add("juggle.png", lambda: plots.juggle_png(runs, heights, nxt, fp, title), "plot", format="png",
              part="summary", profile="-")
    if bundle:
        files.add("transient.png", lambda: plots.transient_png(runs, fp.apex, title), format="png",
                  part="transient", profile="-")
        files.add("return_map.png", lambda: plots.return_map_png(heights, nxt, fp, run.apexes, title), format="png",
                  part="return map", profile="-")
        files.add("apex_vs_precompression.png", lambda: plots.apex_vs_precompression_png(pre, curves, beyond),
                  format="png", part="apex vs precompression", profile="-")
        files.add("summary.json", lambda: dumps(report), format="json", part="summary", profile="-")
    return out.result(report, JuggleValues(model, run, fp, basin, calibration))
