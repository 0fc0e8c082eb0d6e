"""The paper's compression test, done virtually: the curve a test machine records and K as its engineer fits it.

What the Instron did (SPEC.md, "stiffness"): compress the spring from its rest
length until the layers are stacked or the force passes 40 N, record force
against stroke, and take K as the slope of a linear fit over the Hookean region.
Here:

* **The curve.** A full 8-layer path at a converged mesh is out of reach, so the
  spring is a series chain of *units* (``unit_layers`` layers each), every unit
  the nonlinear path of its shell with ply contact (``layer.path.path_solve``,
  its end rings held as the rig holds them).  Every unit carries the same force;
  unit ``i`` is the unit curve with its force scaled by ``strengths`` (evenly over
  +-``spread``/2: a hand-folded spring's layers are not identical, so they give
  way one by one).  ``chain`` builds the equilibrium path with the weakest unit
  giving way first, and ``record`` keeps what displacement control records of
  it: a drop at one stroke where a unit snaps, then the next stable branch.  A
  unit's own path is what displacement control records of it: where it turns
  back in stroke (a snap-back of the unit, as its plies slide into contact),
  the unit snaps at the next stroke to the stable state it falls into
  (``PathSolver.solve(jumps=True)``) and goes on from there, so the record
  reaches solid; ``stopped`` says why it ends.
* **The scale.** The path's mesh is coarse and the unit's end rings are held
  where the spring's inner rings are free, so each layer's record is scaled in
  force so that its tangent at rest is the model's small-strain K of the whole
  layer on the model's mesh (``PhysicsModel.solve``; its discretisation is the
  model's).  The virtual test's slope therefore equals the tangent K in the
  small-stroke limit; what the test adds is where the curve leaves the line.
  Both the scale and the unscaled tangent are reported.
* **The fit** (``hookean_fit``): the rule a test engineer applies to a recorded
  curve, ``RULE``: from rest, the longest stretch over which the least-squares
  line has R^2 >= ``R2_MIN`` and no point lies farther from it than
  ``DEVIATION`` of the stretch's largest force; K is that line's slope, reported
  with the stretch as a share of the travel (rest length to solid) and its R^2,
  beside the tangent at rest.  The test stops at ``FORCE_LIMIT_N`` or when the
  record ends.
* **The cycle** (``cycle``): the paper's first compression was much stiffer than
  the later ones, which repeat.  A sheet whose creases yield (``worked``)
  remembers: ``cycle`` 2 records the loading after one cycle to solid.  Elastic
  creases repeat their first cycle.
* **A mount** (``mount_stiffness``, N/m, never the default) adds a linear
  compliance in series: exactly ``1/K = 1/K_body + 1/K_mount`` on a linear body.

Units: mm, N, N/m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any

import numpy as np

from ....errors import SpecError

FORCE_LIMIT_N = 40.0       # the paper's test stopped at 40 N or when the layers stacked
R2_MIN = 0.998             # the fitted stretch is a straight line to this R^2 ...
DEVIATION = 0.03           # ... and no point is farther from it than 3 % of the stretch's largest force
FIRST_STEP = 1e-3          # of the unit's travel: the path's first step, so the record starts on the tangent
MIN_POINTS = 4             # recorded points (rest included) a fit needs
SNAP_DROP = 0.01           # a drop at one stroke of over 1 % of the force is a snap
MAX_CYCLE = 10             # the latest loading a virtual test may record (each cycle is a full path)
STRENGTH_SPREAD = 0.04     # units' force scale spans +-2 %: layers that do not give way at once
RULE = (f"longest stretch from rest where the least-squares line has R^2 >= {R2_MIN} and no point is off it by more "
        f"than {DEVIATION:.0%} of the stretch's largest force; K = its slope")


@dataclass(frozen=True)
class HookeanFit:
    """The linear fit over the Hookean region of a recorded curve."""

    slope: float            # N/m
    intercept: float        # N
    end_stroke: float       # mm, where the Hookean stretch ends
    travel: float           # mm, rest length to solid
    r_squared: float
    points: int             # recorded points in the stretch (rest included)

    @property
    def fraction(self) -> float:
        return self.end_stroke / self.travel

    def to_dict(self) -> dict[str, Any]:
        return {"stiffness_N_per_m": self.slope, "intercept_N": self.intercept,
                "hookean_end_stroke_mm": self.end_stroke, "hookean_fraction_of_travel": self.fraction,
                "r_squared": self.r_squared, "points": self.points, "rule": RULE}


def hookean_fit(strokes: Any, forces: Any, travel: float) -> HookeanFit:
    """K as the slope of the line over the Hookean region of a recorded curve (``RULE``); strokes mm from 0,
    forces N.  The stretch is a prefix of the record: a curve that is Hookean again later does not count."""
    s, f = np.asarray(strokes, dtype=float), np.asarray(forces, dtype=float)
    if s.shape != f.shape or s.ndim != 1 or not np.all(np.isfinite(s) & np.isfinite(f)):
        raise SpecError("curve", "needs strokes and forces of one length, finite", "a recorded path")
    back = np.flatnonzero(np.diff(s) <= 0)          # a snap (a drop at one stroke) ends any Hookean stretch
    if len(back):
        s, f = s[: back[0] + 1], f[: back[0] + 1]
    if len(s) < MIN_POINTS:
        raise SpecError("curve", f"needs at least {MIN_POINTS} points of increasing stroke from rest",
                        "a finer record of the first part of the stroke")
    best = None
    for k in range(MIN_POINTS, len(s) + 1):
        x, y = s[:k], f[:k]
        slope, intercept = np.polyfit(x, y, 1)
        fitted = slope * x + intercept
        ss_tot = float(np.sum((y - y.mean()) ** 2))
        r2 = 1.0 - float(np.sum((y - fitted) ** 2)) / ss_tot if ss_tot > 0 else 0.0
        off = float(np.abs(y - fitted).max())
        if r2 >= R2_MIN and off <= DEVIATION * float(np.abs(y).max()):      # the longest such stretch wins
            best = HookeanFit(slope=float(slope) * 1000.0, intercept=float(intercept), end_stroke=float(x[-1]),
                              travel=float(travel), r_squared=r2, points=k)
    if best is None:
        raise SpecError("curve", f"has no Hookean stretch from rest (R^2 >= {R2_MIN} over {MIN_POINTS} points)",
                        "a finer record of the first part of the stroke")
    return best


@dataclass(frozen=True)
class UnitCurve:
    """One unit's recorded path split into its branches: rising to the first force maximum (I), falling to
    the valley after it (II), rising again as the plies meet (III).  Strokes mm, forces N."""

    strokes: np.ndarray
    forces: np.ndarray
    peak: int                 # index of the first force maximum (the last point if the force never falls)
    valley: int               # index of the lowest force after it

    @classmethod
    def of(cls, strokes: Any, forces: Any) -> UnitCurve:
        s, f = np.asarray(strokes, dtype=float), np.asarray(forces, dtype=float)
        keep = np.concatenate([[True], np.diff(s) > 0])       # a record: stroke strictly increasing
        s, f = s[keep], f[keep]
        if len(s) < 2 or not f[1] > 0:
            raise SpecError("curve", "needs a rising start from rest", "a recorded path")
        drop = np.flatnonzero(np.diff(f) <= 0)
        peak = int(drop[0]) if len(drop) else len(s) - 1
        valley = peak + int(np.argmin(f[peak:]))
        return cls(s, f, peak, valley)

    @property
    def peaked(self) -> bool:
        return self.peak < len(self.strokes) - 1

    def rising(self, force: np.ndarray) -> np.ndarray:
        """Branch I: the stroke at ``force`` (<= the peak force)."""
        return np.interp(force, self.forces[: self.peak + 1], self.strokes[: self.peak + 1])

    def restiffened(self, force: np.ndarray) -> np.ndarray:
        """Branch III: the first stroke past the valley where the force reaches ``force`` (or the record's end)."""
        f = np.maximum.accumulate(self.forces[self.valley:])
        return np.interp(force, f, self.strokes[self.valley:])


@dataclass(frozen=True)
class Chain:
    """The displacement-controlled record of units in series (see module doc): strokes mm, forces N."""

    strokes: np.ndarray
    forces: np.ndarray
    units: int
    spread: float
    collapsed: int              # units that gave way within the record
    stopped: str

    @property
    def snaps(self) -> int:
        """Drops at one stroke of more than ``SNAP_DROP`` of the force in the record (a unit snapping through;
        smaller ones are the polyline of the unit's path turning at its peak)."""
        return len(snap_indices(self.strokes, self.forces))


def snap_indices(strokes: np.ndarray, forces: np.ndarray) -> np.ndarray:
    """Indices i of the record where it drops at one stroke from point i by more than ``SNAP_DROP``."""
    ds, df = np.diff(strokes), np.diff(forces)
    return np.flatnonzero((ds == 0) & (df < -SNAP_DROP * np.abs(forces[:-1])))


def strengths(units: int, spread: float) -> np.ndarray:
    """Force scale of each unit, weakest first, evenly over +-spread/2."""
    return 1.0 + spread * (np.arange(units) / max(units - 1, 1) - 0.5)


def chain(strokes: Any, forces: Any, units: int, spread: float = STRENGTH_SPREAD,
          force_limit: float = FORCE_LIMIT_N, samples: int = 120) -> Chain:
    """``units`` copies of one unit curve in series under displacement control (see module doc).

    The equilibrium path is built with the weakest unit giving way first and each unit staying on its branch
    while the branch exists (maximal delay): while unit k falls along its branch II, units before it sit on
    branch III (or back on I if the force falls below their valley), units after it on branch I.  The
    machine records that path where its stroke passes every earlier stroke; where the path turns back (a
    snap-back of the chain), the record drops at one stroke to where the path passes it again."""
    if isinstance(units, bool) or not isinstance(units, int) or units < 1:
        raise SpecError("units", f"= {units!r} must be a whole number >= 1", "units = 8")
    if not 0 <= spread < 1:
        raise SpecError("spread", f"= {spread:g} must be in [0, 1)", f"spread = {STRENGTH_SPREAD}")
    u = UnitCurve.of(strokes, forces)
    w = strengths(units, spread)
    f_peak = float(u.forces[u.peak])
    f_valley = float(u.forces[u.valley])
    path_s: list[np.ndarray] = []
    path_f: list[np.ndarray] = []

    def total(force: np.ndarray, k: int, own: np.ndarray | None) -> np.ndarray:
        """Chain stroke at ``force`` with unit k at its own stroke ``own`` (None: k is on branch I too)."""
        s = np.zeros_like(force)
        for j in range(units):
            x = force / w[j]
            if own is not None and j == k:
                s = s + own
            elif j < k:
                s = s + np.where(x >= f_valley, u.restiffened(x), u.rising(np.minimum(x, f_peak)))
            else:
                s = s + u.rising(np.minimum(x, f_peak))
        return s

    # phase 0: every unit on branch I up to the weakest unit's peak
    force = np.linspace(0.0, w[0] * f_peak, samples)
    path_s.append(total(force, 0, None))
    path_f.append(force)
    collapsed = 0
    ended = "no unit reached a force maximum within its record (stacked, or the unit's solve stopped)"
    for k in range(units if u.peaked else 0):
        # unit k walks its record past the peak; the others follow the force
        own = u.strokes[u.peak:]
        f = w[k] * u.forces[u.peak:]
        nxt = w[k + 1] * f_peak if k + 1 < units else np.inf
        past = np.flatnonzero((np.arange(len(f)) >= u.valley - u.peak) & (f >= nxt))
        if len(past):                                          # the next unit's peak comes: hand over there
            own, f = own[: past[0] + 1], f[: past[0] + 1]
            own[-1] = float(u.restiffened(np.array([nxt / w[k]]))[0])
            f[-1] = nxt
        path_s.append(total(f, k, own))
        path_f.append(f)
        collapsed += 1
        if not len(past):
            nth = ("first", "second", "third")[k] if k < 3 else f"{k + 1}{_suffix(k + 1)}"
            ended = ("every unit gave way; the record ends where the unit's does" if k + 1 == units else
                     f"the {nth} unit to give way reached the end of its path before the next one gave way: "
                     "the record ends there")
            break
    s_all, f_all = np.concatenate(path_s), np.concatenate(path_f)
    rec_s, rec_f = record(s_all, f_all)
    stopped = ended
    over = np.flatnonzero(rec_f > force_limit)
    if len(over):
        i = int(over[0])
        s_cut = float(np.interp(force_limit, [rec_f[i - 1], rec_f[i]], [rec_s[i - 1], rec_s[i]]))
        rec_s, rec_f = np.append(rec_s[:i], s_cut), np.append(rec_f[:i], force_limit)
        stopped = f"force reached the test's {force_limit:g} N"
    return Chain(strokes=rec_s, forces=rec_f, units=units, spread=spread, collapsed=collapsed, stopped=stopped)


def _suffix(n: int) -> str:
    return "th" if 11 <= n % 100 <= 13 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")


def record(strokes: np.ndarray, forces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """What displacement control records of an equilibrium path: the points where the stroke passes every
    earlier one; across a stretch where the path turns back, a drop at one stroke to where it passes again."""
    out_s, out_f = [float(strokes[0])], [float(forces[0])]
    top = float(strokes[0])
    behind = False                                             # the path is back inside the record
    for i in range(1, len(strokes)):
        s, f = float(strokes[i]), float(forces[i])
        if s <= top:
            behind = behind or not (s == top and f == out_f[-1])     # a repeated point is not a turn
            continue
        prev_s, prev_f = float(strokes[i - 1]), float(forces[i - 1])
        if behind:                                             # the path passes the record again: a snap
            behind = False
            f_cross = prev_f + (f - prev_f) * (top - prev_s) / (s - prev_s)
            out_s.append(top)
            out_f.append(f_cross)
        out_s.append(s)
        out_f.append(f)
        top = s
    return np.array(out_s), np.array(out_f)


@dataclass(frozen=True)
class VirtualTest:
    """The paper's test of one design, done virtually: the recorded curve and its fit."""

    fit: HookeanFit
    strokes: np.ndarray                  # mm, the recorded curve of the whole design
    forces: np.ndarray                   # N
    raw_tangent: float                   # N/m: the chain's tangent at rest on the path's mesh, before scaling
    model_stiffness: float               # N/m: the model's small-strain K of the whole design = the record's
                                         # tangent at rest (each layer's forces are scaled to it)
    level: int
    unit_layers: int
    spread: float
    stopped: str
    mount_stiffness: float | None = None
    parts: dict[str, Any] = field(default_factory=dict)     # per layer: its unit path and chain
    seconds: float = 0.0
    cycle: int = 1                       # the loading recorded (1: the first, of creases as folded)
    interval: Any = None                 # the K's interval (uncertainty.record_interval)

    def to_dict(self) -> dict[str, Any]:
        from ..design.uncertainty import RECORD_NOTE

        interval = None if self.interval is None else {**self.interval.to_dict(), "note": RECORD_NOTE}
        return {"protocol": "paper", "force_limit_N": FORCE_LIMIT_N, **self.fit.to_dict(),
                "tangent_at_rest_N_per_m": self.model_stiffness, "unscaled_chain_tangent_N_per_m": self.raw_tangent,
                "travel_mm": self.fit.travel, "reached_stroke_mm": float(self.strokes[-1]),
                "stopped": self.stopped, "mount_stiffness_N_per_m": self.mount_stiffness, "cycle": self.cycle,
                "interval": interval,
                "chain": {"unit_layers": self.unit_layers, "strength_spread": self.spread, "level": self.level,
                          "parts": self.parts},
                "curve": {"stroke_mm": self.strokes.tolist(), "force_N": self.forces.tolist()},
                "seconds": self.seconds}


def travel(design) -> float:
    """The test's travel (mm): rest length to solid (the layers stacked)."""
    from ...curve import stack_height

    first = next(iter(design.parts().values())) if hasattr(design, "parts") else design
    return first.geometry.rest_length - stack_height(design)


def unit_spec(spec, unit_layers: int):
    """The unit of the chain: the spec with ``unit_layers`` layers (it must divide the spring's)."""
    if isinstance(unit_layers, bool) or not isinstance(unit_layers, int) or unit_layers < 1 \
            or spec.n_layers % unit_layers:
        raise SpecError("unit_layers", f"= {unit_layers!r} must divide the spring's {spec.n_layers} layers",
                        "unit_layers = 1")
    return replace(spec, n_layers=unit_layers)


@lru_cache(maxsize=16)
def unit_path(unit, level: int, sheet, travel: float, cycle: int = 1):
    """The unit's nonlinear path with ply contact from its rest state to solid: ``travel`` mm, plus what its
    relaxed creases lengthened it by (kept: springs of 2, 4 and 8 layers of one geometry share it).  A
    ``cycle`` > 1 of a sheet whose creases yield is that loading after ``cycle - 1`` cycles to solid
    (``worked.reloaded``); elastic creases repeat their first cycle."""
    from ..layer.path import path_solver

    solver = path_solver(unit, level, sheet, contact=True)
    if cycle > 1 and solver.springs.law.keeps_history:
        from ..layer.worked import reloaded

        return reloaded(solver, travel, cycle, first_step=travel * FIRST_STEP)
    rest = solver.rest_state()
    target = travel + (rest.change if rest is not None else 0.0)
    return solver.solve(target, strict=False, steps=40, first_step=target * FIRST_STEP, jumps=True)


def virtual_test(design, model=None, *, level: int = 1, unit_layers: int = 1, spread: float = STRENGTH_SPREAD,
                 mount_stiffness: float | None = None, force_limit: float = FORCE_LIMIT_N,
                 cycle: int = 1) -> VirtualTest:
    """The paper's test of a single or double design on the physics model (see module doc); ``force_limit``
    (N) is where the test stops (``math.inf``: only when the record ends, for a caller that rescales it);
    ``cycle`` the loading recorded (2: after one cycle to solid, which a sheet whose creases yield remembers)."""
    import time

    from ..design.uncertainty import record_interval
    from ..layer.solve import sheet_for
    from ..layer.worked import refuse_relaxed
    from ..model import PhysicsModel

    if mount_stiffness is not None and not (isinstance(mount_stiffness, (int, float)) and mount_stiffness > 0
                                            and math.isfinite(mount_stiffness)):
        raise SpecError("mount_stiffness", f"= {mount_stiffness!r} must be a number of N/m > 0",
                        "mount_stiffness = 2000")
    if isinstance(cycle, bool) or not isinstance(cycle, int) or not 1 <= cycle <= MAX_CYCLE:
        raise SpecError("cycle", f"= {cycle!r} must be a whole number in [1, {MAX_CYCLE}]", "cycle = 2")
    t0 = time.perf_counter()
    model = model or PhysicsModel()
    parts = design.parts() if hasattr(design, "parts") else {"single": design}
    total = travel(design)
    layers, facts, results = [], {}, []
    raw_tangent = model_k = 0.0
    for name, spec in parts.items():
        unit = unit_spec(spec, unit_layers)
        sheet = sheet_for(spec, model.sheet).replace(end_compliance=0.0)
        refuse_relaxed(sheet, cycle)
        path = unit_path(unit, level, sheet, travel(unit), cycle if sheet.crease_yield_deg > 0 else 1)
        if len(path.points) < MIN_POINTS:
            raise SpecError("protocol", f"the {name} layer's unit path stopped after {path.reached:.3g} mm: "
                            f"{path.stopped or 'too few points'}", "a finer path level")
        units = spec.n_layers // unit_layers
        c = chain(path.strokes, path.forces, units, spread, force_limit=math.inf)
        series = float(np.sum(1.0 / strengths(units, spread)))
        tangent = path.initial_stiffness / series
        result = model.solve(spec)
        results.append(result)
        k_model = result.stiffness
        # the scale ties the stress-free chain to the converged K; a relaxed rest state keeps its own stiffening
        designed = path.designed_stiffness or path.initial_stiffness
        scale = result.body_stiffness / (designed / series)
        forces = c.forces * scale
        ends = result.sheet.end_compliance          # the sheet's measured ends, in series with this layer
        change = units * path.rest_change
        layers.append((c.strokes + forces * ends, forces, c.stopped, change))
        raw_tangent += tangent
        body = result.body_stiffness * path.initial_stiffness / designed     # the relaxed rest state's own
        model_k += 1.0 / (1.0 / body + ends / 1000.0)
        facts[name] = {"units": units, "force_scale": scale, "chain_tangent_N_per_m": tangent,
                       "end_compliance_mm_per_N": ends,
                       "model_small_strain_N_per_m": k_model,
                       "crease_relaxation": result.sheet.crease_relaxation,
                       "crease_yield_deg": result.sheet.crease_yield_deg,
                       "designed_rest_length_mm": spec.geometry.rest_length,
                       "rest_length_mm": spec.geometry.rest_length + change,
                       "unit_path": {"reached_mm": path.reached, "target_mm": path.target, "stopped": path.stopped,
                                     "seconds": path.seconds, "mesh": path.mesh,
                                     "limit_point": None if path.limit_point is None else
                                     {"stroke_mm": path.limit_point[0], "force_N": path.limit_point[1] * scale}},
                       "units_collapsed": c.collapsed, "snaps": c.snaps, "stopped": c.stopped}
    # concentric layers share the plates: the longer rest state meets the plate first, the other after the gap
    longest = max(layer[3] for layer in layers)
    total += longest
    records = [(s + longest - change, f, why) for s, f, why, change in layers]
    strokes, forces, stopped = _in_parallel(records, force_limit)
    if mount_stiffness is not None:
        strokes = with_mount(strokes, forces, mount_stiffness)
        model_k = 1.0 / (1.0 / model_k + 1.0 / mount_stiffness)
    fit = hookean_fit(strokes, forces, total)
    return VirtualTest(fit=fit, strokes=strokes, forces=forces, raw_tangent=raw_tangent,
                       model_stiffness=model_k, level=level, unit_layers=unit_layers, spread=spread,
                       stopped=stopped, mount_stiffness=mount_stiffness, parts=facts, cycle=cycle,
                       interval=record_interval(fit.slope, results, cycle), seconds=time.perf_counter() - t0)


def with_mount(strokes: np.ndarray, forces: np.ndarray, mount_stiffness: float) -> np.ndarray:
    """The record's strokes with a linear mount (N/m) in series: it carries the same force and adds F/K_mount."""
    return np.asarray(strokes, dtype=float) + np.asarray(forces, dtype=float) / mount_stiffness * 1000.0


def _in_parallel(records: list[tuple[np.ndarray, np.ndarray, str]], force_limit: float = FORCE_LIMIT_N
                 ) -> tuple[np.ndarray, np.ndarray, str]:
    """Layers of a concentric pair share the stroke, so their forces add up to the first record's end; the
    test stops at ``force_limit``."""
    if len(records) == 1:
        stroke, force, stopped = records[0]
    else:
        end, _, stopped = min(records, key=lambda r: float(r[0][-1]))
        stroke = np.unique(np.concatenate([s[s <= end[-1]] for s, _, _ in records]))
        force = np.sum([np.interp(stroke, s, f) for s, f, _ in records], axis=0)
    if force.max() > force_limit:
        stopped = f"force reached the test's {force_limit:g} N"
    stroke, force = stop_at(stroke, force, force_limit)
    return stroke, force, stopped


def stop_at(stroke: np.ndarray, force: np.ndarray, force_limit: float = FORCE_LIMIT_N
            ) -> tuple[np.ndarray, np.ndarray]:
    """The record up to where the force first passes ``force_limit`` (the test stops there)."""
    over = np.flatnonzero(force > force_limit)
    if not len(over):
        return stroke, force
    i = int(over[0])
    cut = float(np.interp(force_limit, [force[i - 1], force[i]], [stroke[i - 1], stroke[i]]))
    return np.append(stroke[:i], cut), np.append(force[:i], force_limit)


__all__ = ["FORCE_LIMIT_N", "RULE", "Chain", "HookeanFit", "UnitCurve", "VirtualTest", "chain", "hookean_fit",
           "record", "snap_indices", "stop_at", "strengths", "travel", "virtual_test", "with_mount"]
