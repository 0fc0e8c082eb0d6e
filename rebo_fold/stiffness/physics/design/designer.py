"""Inverse design with the physics model: a scaling-law surrogate shortlists, the shell model confirms.

The fitted law can only move the cone angle; the shell model can change every
dimension and the sheet, but one solve takes about a second.  So:

1. per sheet, a surrogate ``scaling.Surrogate`` (a few cheap solves of short springs:
   K(beta) at the reference geometry and the exponents of K in sides, side
   length and layer height; K ~ 1/n_layers) scores every candidate of the
   design space at once (vectorised);
2. the best distinct candidates are *confirmed*: the cone angle is solved with
   the full model (default ``fast`` level) by a secant iteration until K is
   within the tolerance of the target;
3. above 45 deg a confirmed design must also pass the linearised buckling check
   (first bifurcation past the solid stroke), else it is dropped.

Every returned number is from step 2 (the full model); the surrogate only
chooses where to look, and ``origin`` says so.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from ....errors import SpecError
from ....pattern.spec import BUCKLING_WARN_DEG, ReboSpec
from ..sheets.presets import PRESETS, resolve_sheet
from ..sheets.sheet import Sheet
from .scaling import surrogate_for

TOLERANCE = 0.02


@dataclass(frozen=True)
class DesignSpace:
    """What ``design`` may vary (mm, deg).  ``tuck_ratio`` sets the fin width as a fraction of the side."""

    n_sides: tuple[int, ...] = tuple(range(4, 13))
    base_sides: tuple[float, ...] = (15.0, 20.0, 25.0, 30.0)
    layer_heights: tuple[float, ...] = (8.0, 10.0, 12.0)
    sheets: tuple[str | Sheet, ...] = PRESETS
    cone_angle: tuple[float, float] = (15.0, 60.0)
    n_layers: int = 8
    tuck_ratio: float = 0.3
    max_diameter: float | None = None
    min_stroke: float | None = None           # usable (Hookean) stroke needed, mm
    confirm: int = 4


def _candidates(space: DesignSpace, sheets: list[Sheet], step: float = 0.5):
    beta = np.arange(space.cone_angle[0], space.cone_angle[1] + 1e-9, step)
    S, N, A, H, B = np.meshgrid(np.arange(len(sheets)), np.array(space.n_sides, float),
                                np.array(space.base_sides), np.array(space.layer_heights), beta, indexing="ij")
    S, N, A, H, B = (x.ravel() for x in (S, N, A, H, B))
    t = np.array([s.thickness for s in sheets])[S]
    drop = H * np.tan(np.pi / N) / np.tan(np.radians(B))
    ok = A - drop > 2.0 * t * 1.01
    tuck = space.tuck_ratio * A
    diameter = 2.0 * np.hypot(A / (2 * np.tan(np.pi / N)), A / 2 + tuck / 2)
    if space.max_diameter is not None:
        ok &= diameter <= space.max_diameter
    return {"sheet": S[ok], "n_sides": N[ok], "base_side": A[ok], "layer_height": H[ok], "cone_angle": B[ok],
            "tuck": tuck[ok], "thickness": t[ok]}


def _candidate_spec(n_sides: int, n_layers: int, layer_height: float, base_side: float, tuck: float,
                    thickness: float, beta: float) -> ReboSpec:
    """One candidate of the design space at cone angle ``beta`` (deg, rounded to 0.01)."""
    return ReboSpec(n_sides=n_sides, n_layers=n_layers, layer_height=layer_height, cone_angle=round(float(beta), 2),
                    base_side=base_side, tuck=tuck, thickness=thickness, glue_tab=min(6.0, 0.9 * base_side))


@dataclass(frozen=True)
class Confirmation:
    """One shortlisted candidate to confirm with the shell model: all a worker process needs."""

    target: float
    tolerance: float
    space: DesignSpace
    model: Any                  # the PhysicsModel whose level, rig and seam confirm (its sheet is replaced)
    sheet: Sheet
    n_sides: int
    layer_height: float
    base_side: float
    tuck: float
    cone_angle: float           # the surrogate's cone angle, where the search starts
    slope: float                # the surrogate's d log K / d beta there


def confirm(job: Confirmation):
    """The candidate's cone angle solved for the target with the full model, its curve checked; a ``Design``,
    or None where it misses the target, has a limit point inside its stroke or too short a stroke."""
    from ...design import Design
    from ..layer.stroke import physics_force_stroke

    sheet, space, target = job.sheet, job.space, job.target
    m = dataclasses.replace(job.model, sheet=sheet)
    make = partial(_candidate_spec, job.n_sides, space.n_layers, job.layer_height, job.base_side, job.tuck,
                   sheet.thickness)
    spec = _solve_beta(m, make, job.cone_angle, target, job.tolerance, space, job.slope)
    if spec is None:
        return None
    r = m.solve(spec)
    if abs(r.stiffness - target) / target > job.tolerance:
        return None
    curve = physics_force_stroke(spec, m, bifurcation=spec.cone_angle > BUCKLING_WARN_DEG)
    if curve.bifurcation_stroke < curve.solid_stroke:
        return None               # a limit point inside the stroke: not a spring to build
    if space.min_stroke is not None and curve.usable_stroke < space.min_stroke:
        return None
    flags = (f"sheet {sheet.name} ({sheet.thickness:g} mm)",) + r.flags
    from .uncertainty import interval

    return Design(spec=spec, kind="single", cone_angles=(spec.cone_angle,), stiffness=r.stiffness,
                  interval=interval(r),
                  target=float(target), usable_stroke=curve.usable_stroke,
                  stored_energy=curve.stored_energy, buckling_margin=BUCKLING_WARN_DEG - spec.cone_angle,
                  outer_diameter=2.0 * spec.geometry.outer_radius, flags=flags,
                  origin=f"surrogate shortlist, confirmed by the shell model ({r.method})")


def design_physics(target: float, *, model, space: DesignSpace = DesignSpace(), tolerance: float = TOLERANCE,
                   top: int = 5, map_fn: Callable | None = None):
    """Rank buildable single springs within ``tolerance`` of ``target`` N/m (see module doc).  ``map_fn``
    (``map(confirm, jobs)``'s shape) runs the confirmation solves, e.g. on Dask (``jobs.design``)."""
    from ...design import DesignResult, TargetOutOfReach

    if isinstance(target, bool) or not isinstance(target, (int, float)) or not math.isfinite(target) or target <= 0:
        raise SpecError("stiffness", f"= {target!r} must be a positive number of N/m", "stiffness = 1000")
    base = model
    sheets = [resolve_sheet(s) for s in space.sheets]
    surr = [surrogate_for(s, space.n_layers) for s in sheets]
    c = _candidates(space, sheets)
    k = np.empty(len(c["sheet"]))
    for i, s in enumerate(surr):
        sel = c["sheet"] == i
        k[sel] = s.predict(c["n_sides"][sel], c["base_side"][sel], c["layer_height"][sel], c["cone_angle"][sel],
                           space.n_layers)
    reach = (float(np.nanmin(k)), float(np.nanmax(k))) if len(k) else None
    err = np.abs(k - target) / target
    above = c["cone_angle"] > BUCKLING_WARN_DEG
    order = np.lexsort((err, above, np.floor(err * 10)))
    seen, shortlist = set(), []
    for i in order:
        key = (int(c["sheet"][i]), int(c["n_sides"][i]), float(c["base_side"][i]), float(c["layer_height"][i]))
        if key in seen or err[i] > 0.5:
            continue
        seen.add(key)
        shortlist.append(i)
        if len(shortlist) >= space.confirm:
            break
    jobs = []
    for i in shortlist:
        sg = surr[int(c["sheet"][i])]
        b_i = float(c["cone_angle"][i])
        args = (c["n_sides"][i], c["base_side"][i], c["layer_height"][i])
        slope = (np.log(sg.predict(*args, b_i + 1.0, space.n_layers)) -
                 np.log(sg.predict(*args, b_i - 1.0, space.n_layers))) / 2.0
        jobs.append(Confirmation(target=float(target), tolerance=tolerance, space=space, model=base,
                                 sheet=sheets[int(c["sheet"][i])],
                                 n_sides=int(c["n_sides"][i]), layer_height=float(c["layer_height"][i]),
                                 base_side=float(c["base_side"][i]), tuck=float(c["tuck"][i]), cone_angle=b_i,
                                 slope=float(slope)))
    # each shortlisted candidate is confirmed on its own: in turn here, or in parallel by a caller's map
    answers = [d for d in (map_fn or map)(confirm, jobs) if d is not None]
    answers.sort(key=lambda d: (d.cone_angles[0] > BUCKLING_WARN_DEG, math.floor(abs(d.error) * 100),
                                -d.buckling_margin, abs(d.error)))
    if not answers:
        near = f"surrogate range {reach[0]:.0f}-{reach[1]:.0f} N/m" if reach else "no foldable candidate"
        raise TargetOutOfReach(f"= {target:g} N/m: no confirmed design within {tolerance * 100:g}% ({near})",
                               "another target or a wider design space", {"single": reach}, [])
    return DesignResult(target=float(target), tolerance=tolerance, designs=tuple(answers[:top]),
                        reachable={"single": reach}, model=base.name + " + scaling surrogate")


def _solve_beta(model, make, beta0: float, target: float, tolerance: float, space: DesignSpace,
                slope0: float, iterations: int = 4) -> ReboSpec | None:
    """Secant iteration on log K(beta) with the full model; the first step uses the surrogate's slope."""
    lo, hi = space.cone_angle
    try:
        b0 = float(np.clip(beta0, lo, hi))
        k0 = model.solve(make(b0)).stiffness
        if abs(k0 - target) / target <= tolerance:
            return make(b0)
        step = (math.log(target) - math.log(k0)) / slope0 if slope0 > 0 else (3.0 if k0 < target else -3.0)
        b1 = float(np.clip(b0 + step, lo, hi))
        for _ in range(iterations):
            k1 = model.solve(make(b1)).stiffness
            if abs(k1 - target) / target <= tolerance:
                return make(b1)
            slope = (math.log(k1) - math.log(k0)) / (b1 - b0) if b1 != b0 else 0.0
            if slope <= 0:
                return None
            b0, k0, b1 = b1, k1, float(np.clip(b1 + (math.log(target) - math.log(k1)) / slope, lo, hi))
            if b1 == b0:
                return None
    except SpecError:
        return None
    return None
