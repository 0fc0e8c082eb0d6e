"""Task-space trajectories → actuator lengths → motor-angle commands.

A :class:`Trajectory` is a time-stamped list of top-plate points (mm, s)
with the lengths and motor angles the inverse kinematics assigns to them
(computed without refusing, so that an infeasible plan can still be
reported).  :func:`feasibility` says whether every sample is reachable and
how close the plan comes to the actuator limits.

The paper's tracking tests are a horizontal circle of radius 7 mm and a
vertical circle of radius 6 mm centred at ``[0, 0, (l_min + l_max)/2]``;
"vertical" here is the x–z plane ("vertical-yz" gives the y–z plane).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..tolerances import TOL
from .kinematics import LIMIT_TOL, length_margin, lengths_to_motor_angles, position_to_lengths
from .params import JugglerParams

PLANES = {"horizontal": (0, 1), "vertical": (0, 2), "vertical-xz": (0, 2), "vertical-yz": (1, 2)}


@dataclass(frozen=True)
class Trajectory:
    """Commanded motion: ``t`` (s), ``points`` (mm), ``lengths`` (mm), ``motor_angles`` (deg)."""

    params: JugglerParams
    t: np.ndarray
    points: np.ndarray
    lengths: np.ndarray
    motor_angles: np.ndarray
    kind: str = "waypoints"
    radius: float | None = None            # mm, for circles
    center: tuple | None = None            # mm, for circles
    plane: str | None = None


def _plan(params: JugglerParams, t: np.ndarray, points: np.ndarray, **meta) -> Trajectory:
    if np.any(points[:, 2] <= 0):
        raise SpecError("target", "every point needs z > 0 mm (outside the arccos domain)",
                        f"z near {(params.l_min + params.l_max) / 2:g} mm")
    lengths = position_to_lengths(params, points, check=False)
    return Trajectory(params, t, points, lengths, lengths_to_motor_angles(params, lengths), **meta)


def workspace_center(params: JugglerParams) -> tuple[float, float, float]:
    """The paper's circle centre ``[0, 0, (l_min + l_max)/2]`` (mm)."""
    return (0.0, 0.0, 0.5 * (params.l_min + params.l_max))


def _circle_points(center, radius: float, plane: str, phase: np.ndarray) -> np.ndarray:
    a, b = PLANES[plane]
    pts = np.tile(np.asarray(center, dtype=float), (phase.size, 1))
    pts[:, a] += radius * np.cos(phase)
    pts[:, b] += radius * np.sin(phase)
    return pts


def circle(params: JugglerParams, radius: float = 7.0, plane: str = "horizontal", center=None,
           period: float = 2.0, rate: float = 100.0, cycles: float = 1.0) -> Trajectory:
    """A circle of ``radius`` mm traced once per ``period`` s, sampled at ``rate`` Hz.

    The samples run from ``t = 0`` to ``t = cycles·period`` inclusive, so a
    closed circle starts and ends at the same point.
    """
    if plane not in PLANES:
        raise SpecError("plane", f"= {plane!r} is not a circle plane", "horizontal, vertical or vertical-yz")
    for name, value in (("radius", radius), ("period", period), ("rate", rate), ("cycles", cycles)):
        if not (np.isfinite(value) and value > 0):
            raise SpecError(name, f"= {value!r} must be positive", f"{name} = 1")
    center = workspace_center(params) if center is None else tuple(float(c) for c in center)
    n = max(round(cycles * period * rate), 8) + 1
    t = np.linspace(0.0, cycles * period, n)
    points = _circle_points(center, radius, plane, 2 * np.pi * t / period)
    return _plan(params, t, points, kind="circle", radius=float(radius), center=center, plane=plane)


def waypoints(params: JugglerParams, points, times=None, speed: float = 20.0, rate: float = 100.0) -> Trajectory:
    """Straight segments through ``points`` (mm), sampled at ``rate`` Hz.

    Timing comes from ``times`` (s, increasing) when given, otherwise from a
    constant ``speed`` (mm/s) along the path.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2:
        raise SpecError("waypoints", f"need at least two [x, y, z] points, got shape {pts.shape}",
                        "a CSV with columns x_mm,y_mm,z_mm and two or more rows")
    if not np.all(np.isfinite(pts)):
        raise SpecError("waypoints", "contain NaN or infinite values", "finite coordinates in mm")
    if times is None:
        if not (np.isfinite(speed) and speed > 0):
            raise SpecError("speed", f"= {speed!r} mm/s must be positive", "speed = 20")
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        times = np.concatenate([[0.0], np.cumsum(seg)]) / speed
    times = np.asarray(times, dtype=float)
    if times.shape != (len(pts),) or np.any(np.diff(times) <= 0):
        raise SpecError("t_s", "waypoint times must strictly increase (and no two waypoints may coincide)",
                        "distinct waypoints with increasing t_s")
    if not (np.isfinite(rate) and rate > 0):
        raise SpecError("rate", f"= {rate!r} Hz must be positive", "rate = 100")
    n = max(int(np.ceil((times[-1] - times[0]) * rate)), 1) + 1
    t = np.union1d(np.linspace(times[0], times[-1], n), times)   # keep every waypoint as a sample
    sampled = np.column_stack([np.interp(t, times, pts[:, k]) for k in range(3)])
    return _plan(params, t, sampled, kind="waypoints")


@dataclass(frozen=True)
class Feasibility:
    feasible: bool
    n_samples: int
    n_unreachable: int
    first_unreachable_t: float | None
    min_margin: float           # mm to the nearest length limit (negative = outside)
    length_range: tuple         # (min, max) over all legs, mm
    motor_range: tuple          # (min, max) over all motors, deg
    max_motor_speed: float      # deg/s
    max_speed: float            # mm/s, task space
    max_radius: float | None = None   # mm, largest feasible circle with the same centre and plane

    def as_dict(self) -> dict:
        return {"feasible": self.feasible, "n_samples": self.n_samples, "n_unreachable": self.n_unreachable,
                "first_unreachable_t_s": self.first_unreachable_t, "min_margin_mm": self.min_margin,
                "length_range_mm": list(self.length_range), "motor_range_deg": list(self.motor_range),
                "max_motor_speed_deg_per_s": self.max_motor_speed, "max_speed_mm_per_s": self.max_speed,
                "max_feasible_radius_mm": self.max_radius}


def max_circle_radius(params: JugglerParams, center=None, plane: str = "horizontal", samples: int = 720) -> float:
    """Largest circle radius (mm) about ``center`` in ``plane`` that stays reachable (bisection)."""
    center = workspace_center(params) if center is None else center
    phase = np.linspace(0, 2 * np.pi, samples, endpoint=False)

    def inside(radius: float) -> bool:
        pts = _circle_points(center, radius, plane, phase)
        if np.any(pts[:, 2] <= 0):
            return False
        return bool(np.all(length_margin(params, position_to_lengths(params, pts, check=False)) >= -LIMIT_TOL))

    if not inside(0.0):
        return 0.0
    lo, hi = 0.0, 1.0
    while inside(hi) and hi < 1e4:
        lo, hi = hi, 2 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if inside(mid) else (lo, mid)
    return lo


def feasibility(traj: Trajectory) -> Feasibility:
    """Is every sample reachable, and how close does the plan come to the limits?"""
    margin = length_margin(traj.params, traj.lengths)
    bad = margin < -LIMIT_TOL
    dt = np.diff(traj.t)
    motor_speed = np.abs(np.diff(traj.motor_angles, axis=0)) / dt[:, None] if len(dt) else np.zeros((0, 3))
    speed = np.linalg.norm(np.diff(traj.points, axis=0), axis=1) / dt if len(dt) else np.zeros(0)
    max_radius = (max_circle_radius(traj.params, traj.center, traj.plane or "horizontal") if traj.kind == "circle"
                  else None)
    return Feasibility(
        feasible=not bad.any(), n_samples=len(traj.t), n_unreachable=int(bad.sum()),
        first_unreachable_t=float(traj.t[np.argmax(bad)]) if bad.any() else None,
        min_margin=float(margin.min()),
        length_range=(float(traj.lengths.min()), float(traj.lengths.max())),
        motor_range=(float(traj.motor_angles.min()), float(traj.motor_angles.max())),
        max_motor_speed=float(motor_speed.max()) if motor_speed.size else 0.0,
        max_speed=float(speed.max()) if speed.size else 0.0, max_radius=max_radius)


def require_feasible(traj: Trajectory, report: Feasibility | None = None) -> Feasibility:
    """The report, or a SpecError naming the first unreachable sample and a feasible setting."""
    report = report or feasibility(traj)
    if report.feasible:
        return report
    i = int(np.argmax(length_margin(traj.params, traj.lengths) < -LIMIT_TOL))
    l = traj.lengths[i]
    leg = int(np.argmax(np.maximum(traj.params.l_min - l, l - traj.params.l_max))) + 1
    bound = (f"below l_min = {traj.params.l_min:g}" if l[leg - 1] < traj.params.l_min
             else f"above l_max = {traj.params.l_max:g}")
    what = (f"a {traj.radius:g} mm circle leaves the workspace" if traj.kind == "circle"
            else "the path leaves the workspace")
    message = (f"{what}: at t = {traj.t[i]:.3f} s the point [{', '.join(f'{c:.3f}' for c in traj.points[i])}] "
               f"mm needs l{leg} = {l[leg - 1]:.3f} mm, {bound} mm ({report.n_unreachable} of "
               f"{report.n_samples} samples unreachable)")
    if traj.kind == "circle" and not report.max_radius:
        raise SpecError("center", f"[{', '.join(f'{c:g}' for c in traj.center or ())}] mm is outside the workspace",
                        "center = [" + ", ".join(f"{c:g}" for c in workspace_center(traj.params)) + "]")
    if traj.kind == "circle" and report.max_radius:
        raise SpecError("radius", message, f"radius ≤ {np.floor(report.max_radius * 1000) / 1000:g}")
    raise SpecError("waypoints", message, "waypoints inside the workspace (see `rebo workspace`)")


def read_points_csv(text: str, parameter: str = "waypoints") -> tuple[np.ndarray, np.ndarray | None]:
    """Points (mm) and optional times (s) from a CSV with a ``x_mm,y_mm,z_mm[,t_s]`` header."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise SpecError(parameter, "file is empty", "a CSV with header x_mm,y_mm,z_mm")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in ("x_mm", "y_mm", "z_mm") if c not in header]
    if missing:
        raise SpecError(parameter, f"CSV header lacks {', '.join(missing)} (got {','.join(header)})",
                        "a header naming units, e.g. t_s,x_mm,y_mm,z_mm")
    try:
        rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]], dtype=float)
    except ValueError as exc:
        raise SpecError(parameter, f"CSV has a non-numeric value ({exc})", "numbers only below the header") from None
    if rows.ndim != 2 or rows.shape[0] == 0 or rows.shape[1] != len(header):
        raise SpecError(parameter, "CSV rows must all have one value per header column", "a rectangular table")
    cols = {h: rows[:, k] for k, h in enumerate(header)}
    pts = np.column_stack([cols["x_mm"], cols["y_mm"], cols["z_mm"]])
    return pts, cols.get("t_s")


@dataclass(frozen=True)
class TrackingError:
    rms: float                  # mm, 3D position error
    max: float                  # mm
    rms_percent_radius: float | None
    n_samples: int

    def as_dict(self) -> dict:
        return {"rms_error_mm": self.rms, "max_error_mm": self.max,
                "rms_error_percent_of_radius": self.rms_percent_radius, "n_samples": self.n_samples}


def tracking_error(commanded: Trajectory, measured_t, measured_points) -> TrackingError:
    """Compare measured positions (mm at times s) with the command interpolated to the same times."""
    t = np.asarray(measured_t, dtype=float)
    pts = np.asarray(measured_points, dtype=float)
    if t.shape != (len(pts),) or pts.ndim != 2 or pts.shape[1] != 3 or len(t) == 0:
        raise SpecError("measured", "needs columns t_s,x_mm,y_mm,z_mm with one time per row", "the CSV header "
                        "t_s,x_mm,y_mm,z_mm")
    lo, hi = commanded.t[0], commanded.t[-1]
    if t.min() < lo - TOL.bound or t.max() > hi + TOL.bound:
        raise SpecError("measured", f"times span [{t.min():g}, {t.max():g}] s, outside the command's "
                        f"[{lo:g}, {hi:g}] s", "a measurement recorded during the commanded motion "
                        "(or more --cycles)")
    ref = np.column_stack([np.interp(t, commanded.t, commanded.points[:, k]) for k in range(3)])
    err = np.linalg.norm(pts - ref, axis=1)
    rms = float(np.sqrt(np.mean(err ** 2)))
    pct = 100.0 * rms / commanded.radius if commanded.radius else None
    return TrackingError(rms=rms, max=float(err.max()), rms_percent_radius=pct, n_samples=len(t))
