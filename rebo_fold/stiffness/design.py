"""Inverse design: the single or concentric-pair springs that reach a target stiffness.

Candidates (all on the model's measured geometry, changed only where a pair
must be changed to nest):

* singles at every grid cone angle and at the exactly solved angle;
* pairs on the grid x grid, and pairs whose outer (or inner) angle is on the
  grid and whose other angle is solved so that K_outer + K_inner = target;
* the softest and the stiffest pair that nest (found along the nesting edge),
  which also bound the reachable range.

Every candidate is scored vectorised (K, error, buckling margin), ranked, and
only then -- lazily, in rank order -- checked for nesting with the pattern
package's ``clearance`` / ``required_clearance``: the inner layer gets tuck 0
(its fins would otherwise reach into the outer layer, as in the paper's
juggler) and the largest base side, on a 0.1 mm grid and inside the model's
flagged band, that leaves the required clearance plus ``fit_allowance``.

Ranking: single layers before pairs (a single if one can), then the error in
whole percent (finer differences are false precision next to the law's
scatter, R^2 = 0.955), then the margin to the 45 deg buckling limit, then the
exact error.  Only designs within ``tolerance`` of the target are answers; if
none is, the target is out of reach and ``TargetOutOfReach`` says what is.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecError
from ..pattern.double import DoubleSpec, clearance, required_clearance
from ..pattern.geometry import smallest_feasible_beta
from ..pattern.spec import BUCKLING_WARN_DEG, MIN_FEATURE, ReboSpec
from ..tolerances import TOL
from .curve import force_stroke
from .model import PAPER_LAW, REFUSED, StiffnessModel, predict

TOLERANCE = 0.02         # relative error still counted as reaching the target
FIT_ALLOWANCE = 0.2      # mm beyond the required clearance, for hand folding; the paper's 19-in-20 mm pair passes
GRID_STEP = 1.0          # deg
DEDUP_DEG = 0.5          # candidates whose angles all lie this close are one design


class TargetOutOfReach(SpecError):
    """No design within tolerance; ``reachable`` lists the (lo, hi) N/m ranges, ``nearest`` designs."""

    def __init__(self, message: str, feasible: str, reachable: dict[str, tuple[float, float] | None],
                 nearest: list[Design]):
        super().__init__("stiffness", message, feasible)
        self.reachable = reachable
        self.nearest = nearest


@dataclass(frozen=True)
class DesignLimits:
    """Constraints of a design (mm, degrees)."""

    max_cone_angle: float = BUCKLING_WARN_DEG
    max_diameter: float | None = None      # across the outermost fin tips
    min_stroke: float | None = None        # usable (Hookean) stroke needed
    thickness: float | None = None         # sheet; default: the model's
    n_layers: int | None = None
    layer_height: float | None = None
    theta_rule: str = "exact"
    kinds: tuple[str, ...] = ("single", "double")


@dataclass(frozen=True)
class Design:
    """One answer: a buildable spec with its predicted numbers (N/m, mm, J, deg)."""

    spec: ReboSpec | DoubleSpec
    kind: str                       # "single" or "double"
    cone_angles: tuple[float, ...]  # (beta,) or (outer, inner)
    stiffness: float
    target: float
    usable_stroke: float
    stored_energy: float
    buckling_margin: float
    outer_diameter: float
    clearance: float | None = None
    required_clearance: float | None = None
    flags: tuple[str, ...] = ()
    origin: str = "grid"            # which angles came from the grid and which were solved
    interval: Any = None            # physics designs: the K's interval (stiffness.physics.design.uncertainty.KInterval)

    @property
    def error(self) -> float:
        """Relative error (K - target) / target."""
        return (self.stiffness - self.target) / self.target

    def to_dict(self) -> dict[str, Any]:
        d = {"kind": self.kind, "cone_angles_deg": list(self.cone_angles),
             "stiffness_N_per_m": self.stiffness, "target_N_per_m": self.target, "error": self.error,
             "usable_stroke_mm": self.usable_stroke, "stored_energy_J": self.stored_energy,
             "buckling_margin_deg": self.buckling_margin, "outer_diameter_mm": self.outer_diameter,
             "origin": self.origin, "flags": list(self.flags), "spec": self.spec.to_dict()}
        if self.clearance is not None:
            d["clearance_mm"] = self.clearance
            d["required_clearance_mm"] = self.required_clearance
        if self.interval is not None:
            d["interval"] = self.interval.to_dict()
        return d


@dataclass(frozen=True)
class DesignResult:
    target: float
    tolerance: float
    designs: tuple[Design, ...]
    reachable: dict[str, tuple[float, float] | None] = field(default_factory=dict)
    model: str = PAPER_LAW.name

    @property
    def best(self) -> Design:
        return self.designs[0]

    def inside(self) -> list[int]:
        """Ranks (1-based) of the designs whose K interval holds the target: the model cannot tell them apart."""
        return [i for i, d in enumerate(self.designs, 1) if d.interval is not None and d.interval.contains(self.target)]

    def to_dict(self) -> dict[str, Any]:
        out = {"units": {"stiffness": "N/m", "length": "mm", "angle": "deg", "energy": "J"},
               "target_N_per_m": self.target, "tolerance": self.tolerance, "model": self.model,
               "reachable_N_per_m": {k: list(v) if v else None for k, v in self.reachable.items()},
               "designs": [d.to_dict() for d in self.designs]}
        if any(d.interval is not None for d in self.designs):
            out["target_inside_interval_of_ranks"] = self.inside()
        return out


# -- vectorised helpers ------------------------------------------------------

def solve_beta(model: StiffnessModel, target: np.ndarray, params: Mapping[str, Any],
               lo: float, hi: float, iterations: int = 60) -> np.ndarray:
    """Cone angles (deg) where the model gives ``target`` N/m, by vectorised bisection
    (K rises with beta); NaN where the target lies outside [K(lo), K(hi)]."""
    target = np.asarray(target, dtype=float)
    a = np.full(target.shape, float(lo))
    b = np.full(target.shape, float(hi))
    k_lo = model.stiffness({**params, "cone_angle": a})
    k_hi = model.stiffness({**params, "cone_angle": b})
    ok = (target >= k_lo) & (target <= k_hi)
    for _ in range(iterations):
        mid = 0.5 * (a + b)
        below = model.stiffness({**params, "cone_angle": mid}) < target
        a, b = np.where(below, mid, a), np.where(below, b, mid)
    return np.where(ok, 0.5 * (a + b), np.nan)


def sweep(params: Mapping[str, Any], model: StiffnessModel = PAPER_LAW) -> dict[str, np.ndarray]:
    """Score many candidate specs at once: K (N/m), foldability and domain status.

    ``params`` maps spec field names to broadcastable arrays (mm, deg).  A spec
    is foldable when its smaller polygon side exceeds two sheet thicknesses and its
    tuck is 0 or cuttable (``pattern.spec.MIN_FEATURE``).
    """
    beta = np.radians(np.asarray(params["cone_angle"], dtype=float))
    n = np.asarray(params["n_sides"], dtype=float)
    drop = np.asarray(params["layer_height"], dtype=float) * np.tan(np.pi / n) / np.tan(beta)
    foldable = np.asarray(params["base_side"], dtype=float) - drop > 2.0 * np.asarray(params["thickness"])
    tuck = np.asarray(params.get("tuck", 0.0), dtype=float)
    foldable = foldable & ((tuck == 0.0) | (tuck >= MIN_FEATURE))
    status = model.domain.classify(params)
    k = model.stiffness(params)
    usable = foldable & (status != REFUSED)
    return {"stiffness": np.where(usable, k, np.nan), "foldable": foldable, "status": status}


# -- building and checking candidates -------------------------------------------

def _template(model: StiffnessModel, limits: DesignLimits) -> ReboSpec:
    ref = model.domain.reference
    kwargs: dict[str, Any] = dict(n_sides=int(ref["n_sides"]), n_layers=int(limits.n_layers or ref["n_layers"]),
                  layer_height=limits.layer_height or ref["layer_height"], base_side=ref["base_side"],
                  tuck=ref["tuck"], thickness=limits.thickness or ref["thickness"], theta_rule=limits.theta_rule,
                  cone_angle=model.domain.beta_range[1])
    spec = ReboSpec(**kwargs)
    model.domain.check(spec, model.name)          # refuses a sheet or size the model does not cover
    return spec


def largest_nesting_inner(outer: ReboSpec, inner: ReboSpec, a_min: float, allowance: float) -> ReboSpec | None:
    """The inner layer with the largest base side (0.1 mm grid, >= a_min) that nests, or None."""
    def nests(tenths: int) -> bool:
        try:
            cand = inner.replace(base_side=tenths / 10.0)
        except SpecError:
            return False
        return clearance(outer, cand) >= required_clearance(outer, cand) + allowance

    lo, hi = math.ceil(a_min * 10 - TOL.bound), math.floor(outer.base_side * 10 + TOL.bound)
    if lo > hi or not nests(lo):
        return None
    while lo < hi:                       # clearance falls as the inner grows: bisect the last good one
        mid = (lo + hi + 1) // 2
        lo, hi = (mid, hi) if nests(mid) else (lo, mid - 1)
    return inner.replace(base_side=lo / 10.0)


def _finish(spec: ReboSpec | DoubleSpec, kind: str, target: float, model: StiffnessModel,
            origin: str) -> Design:
    pred = predict(spec, model)
    curve = force_stroke(spec, model, stiffness=pred.stiffness)
    outer = spec.outer if isinstance(spec, DoubleSpec) else spec
    betas = (spec.outer.cone_angle, spec.inner.cone_angle) if isinstance(spec, DoubleSpec) else (spec.cone_angle,)
    return Design(spec=spec, kind=kind, cone_angles=betas, stiffness=pred.stiffness, target=target,
                  usable_stroke=curve.usable_stroke, stored_energy=curve.stored_energy,
                  buckling_margin=pred.buckling_margin, outer_diameter=2.0 * outer.geometry.outer_radius,
                  clearance=spec.clearance if isinstance(spec, DoubleSpec) else None,
                  required_clearance=spec.required_clearance if isinstance(spec, DoubleSpec) else None,
                  flags=pred.flags, origin=origin)


def _angle(x: float) -> float:
    return round(float(x), 2)


def design(target_N_per_m: float, *, model: StiffnessModel = PAPER_LAW, limits: DesignLimits = DesignLimits(),
           tolerance: float = TOLERANCE, grid_step: float = GRID_STEP, top: int = 8,
           fit_allowance: float = FIT_ALLOWANCE) -> DesignResult:
    """Rank the single and double designs that reach ``target_N_per_m`` (see module doc).

    A model with its own design space (the physics model) designs itself: see
    ``stiffness.physics.design.designer`` (sides, size, layer height, cone angle and sheet)."""
    if hasattr(model, "design_for"):
        return model.design_for(target_N_per_m, limits=limits, tolerance=tolerance, top=top)
    target = _check_inputs(target_N_per_m, tolerance, grid_step, top, limits, model)
    tmpl = _template(model, limits)
    lo_dom, hi_dom = model.domain.beta_range
    hi = min(hi_dom, limits.max_cone_angle)
    a_min = next(b.flag[0] for b in model.domain.bands if b.parameter == "base_side")
    _check_size_limits(tmpl, limits, model)

    def beta_floor(base_side: float) -> float:
        need = 2.0 * tmpl.thickness * 1.0001
        b = math.degrees(smallest_feasible_beta(tmpl.n_sides, tmpl.layer_height, base_side, need))
        return max(lo_dom, math.ceil(b * 100) / 100)

    lo_single = beta_floor(tmpl.base_side)
    lo_inner = beta_floor(a_min)
    if lo_single > hi:
        raise SpecError("max_cone_angle", f"= {limits.max_cone_angle:g} deg is below the smallest foldable "
                        f"cone angle {lo_single:.2f} deg of this geometry", f"max_cone_angle >= {lo_single:.1f}")
    base = {k: float(getattr(tmpl, k)) for k in ("n_sides", "n_layers", "layer_height", "thickness")}
    outer_params = {**base, "base_side": tmpl.base_side, "tuck": tmpl.tuck}
    inner_params = {**base, "base_side": tmpl.base_side - 1.0, "tuck": 0.0}

    def grid(lo: float) -> np.ndarray:
        # the ends of the feasible range are included so that the reachable range is exact
        g = np.arange(math.ceil(lo / grid_step - TOL.bound) * grid_step, hi + TOL.bound, grid_step)
        return np.unique(np.concatenate([[lo], g, [hi]]))

    cands: list[tuple[str, tuple[float, ...], str]] = []
    if "single" in limits.kinds:
        g = grid(lo_single)
        cands += [("single", (_angle(b),), "grid") for b in g]
        solved = solve_beta(model, np.array([target]), outer_params, lo_single, hi)
        if np.isfinite(solved[0]):
            cands.append(("single", (_angle(solved[0]),), "solved"))
    if "double" in limits.kinds:
        go, gi = grid(lo_single), grid(lo_inner)
        cands += [("double", (_angle(o), _angle(i)), "grid") for o in go for i in gi]
        k_o = model.stiffness({**outer_params, "cone_angle": go})
        for o, bi in zip(go, solve_beta(model, target - k_o, inner_params, lo_inner, hi)):
            if np.isfinite(bi):
                cands.append(("double", (_angle(o), _angle(bi)), "outer grid, inner solved"))
        k_i = model.stiffness({**inner_params, "cone_angle": gi})
        for i, bo in zip(gi, solve_beta(model, target - k_i, outer_params, lo_single, hi)):
            if np.isfinite(bo):
                cands.append(("double", (_angle(bo), _angle(i)), "inner grid, outer solved"))
    if not cands:
        raise SpecError("kinds", "no single or double candidates requested", "kinds = single, double")
    builder = _Builder(tmpl, model, target, a_min, fit_allowance, limits)
    reach, ends = _reachable({c[0] for c in cands}, builder, lo_single, lo_inner, hi)
    cands += [(d.kind, d.cone_angles, d.origin) for d in ends]     # the extreme designs are candidates too

    is_pair = np.array([c[0] == "double" for c in cands])
    beta_o = np.array([c[1][0] for c in cands])
    beta_i = np.array([c[1][-1] for c in cands])       # singles: ignored below
    k = model.stiffness({**outer_params, "cone_angle": beta_o}) + np.where(
        is_pair, model.stiffness({**inner_params, "cone_angle": beta_i}), 0.0)
    err = (k - target) / target
    margin = np.array([BUCKLING_WARN_DEG - max(c[1]) for c in cands])
    order = np.lexsort((np.abs(err), -margin, np.floor(np.abs(err) * 100), is_pair))

    answers: list[Design] = []
    for idx in order:
        if abs(err[idx]) > tolerance * 1.5:      # estimate; exact K is checked after building
            continue
        kind, betas, origin = cands[idx]
        if any(_same(kind, betas, d) for d in answers):
            continue
        d = builder.build(kind, betas, origin)
        if d is not None and abs(d.error) <= tolerance:
            answers.append(d)
            if len(answers) >= top:
                break
    answers.sort(key=lambda d: (d.kind != "single", math.floor(abs(d.error) * 100), -d.buckling_margin,
                                abs(d.error)))
    if not answers:
        raise _out_of_reach(target, tolerance, reach, cands, k, builder, limits, tmpl)
    return DesignResult(target=target, tolerance=tolerance, designs=tuple(answers), reachable=reach,
                        model=model.name)


def _same(kind: str, betas: tuple[float, ...], d: Design) -> bool:
    return d.kind == kind and all(abs(a - b) < DEDUP_DEG for a, b in zip(betas, d.cone_angles))


class _Builder:
    """Builds (and caches) the spec of a candidate, or None when it cannot be made."""

    def __init__(self, tmpl: ReboSpec, model, target, a_min, allowance, limits: DesignLimits):
        self.tmpl, self.model, self.target = tmpl, model, target
        self.a_min, self.allowance, self.limits = a_min, allowance, limits
        self.cache: dict[tuple, Design | None] = {}

    def build(self, kind: str, betas: tuple[float, ...], origin: str) -> Design | None:
        key = (kind, betas)
        if key not in self.cache:
            self.cache[key] = self._build(kind, betas, origin)
        d = self.cache[key]
        return d if d is None or d.origin == origin else dataclasses.replace(d, origin=origin)

    def _build(self, kind, betas, origin) -> Design | None:
        try:
            outer = self.tmpl.replace(cone_angle=betas[0])
            if kind == "single":
                return _finish(outer, kind, self.target, self.model, origin)
            inner0 = self.tmpl.replace(cone_angle=betas[1], tuck=0.0,
                                       base_side=max(self.a_min, self.tmpl.base_side - 1.0))
            inner = largest_nesting_inner(outer, inner0, self.a_min, self.allowance)
            if inner is None:
                return None
            return _finish(DoubleSpec(outer=outer, inner=inner), kind, self.target, self.model, origin)
        except SpecError:
            return None


def _edge(builder: _Builder, fixed: float, lo: float, hi: float, outer_fixed: bool) -> Design | None:
    """Along the nesting edge: with one angle fixed, the pair with the other angle (0.01 deg steps)
    as small (inner fixed: the softest outer that nests) or as large (outer fixed) as nesting allows."""
    def make(c: int) -> Design | None:
        betas = (fixed, c / 100) if outer_fixed else (c / 100, fixed)
        return builder.build("double", betas, "nesting edge")

    a, b = math.ceil(lo * 100), math.floor(hi * 100)
    good_end = a if outer_fixed else b          # where nesting is easiest
    if a > b or make(good_end) is None:
        return None
    bad = b + 1 if outer_fixed else a - 1
    good = good_end
    while abs(bad - good) > 1:                  # nesting is monotone in either angle
        mid = (good + bad) // 2
        good, bad = (mid, bad) if make(mid) is not None else (good, mid)
    return make(good)


def _reachable(kinds: set[str], builder: _Builder, lo_single: float, lo_inner: float,
               hi: float) -> tuple[dict[str, tuple[float, float] | None], list[Design]]:
    """The lowest and highest K (N/m) that can be built per kind, and the designs at those ends.
    Singles span [K(lo), K(hi)]; pairs are bounded along the nesting edge (softest: inner at its
    lowest angle; stiffest: outer at the largest angle)."""
    out: dict[str, tuple[float, float] | None] = {}
    ends: list[Design] = []
    if "single" in kinds:
        pair = [builder.build("single", (_angle(b),), "range end") for b in (lo_single, hi)]
        lo, hi_end = pair
        out["single"] = (lo.stiffness, hi_end.stiffness) if lo and hi_end else None
        ends += [d for d in pair if d]
    if "double" in kinds:
        soft = _edge(builder, _angle(lo_inner), lo_inner, hi, outer_fixed=False)
        stiff = _edge(builder, _angle(hi), lo_inner, hi, outer_fixed=True)
        out["double"] = (soft.stiffness, stiff.stiffness) if soft and stiff else None
        ends += [d for d in (soft, stiff) if d]
    return out, ends


def _out_of_reach(target, tolerance, reach, cands, k, builder, limits, tmpl) -> TargetOutOfReach:
    text = ", ".join(f"{kind}s {v[0]:.0f}-{v[1]:.0f} N/m" for kind, v in reach.items() if v) or "nothing"
    ends = [x for v in reach.values() if v for x in v]
    below = max((x for x in ends if x < target), default=None)
    above = min((x for x in ends if x > target), default=None)
    found = 0
    for i in np.argsort(np.abs(k - target)):
        if builder.build(*cands[i]) is not None:
            found += 1
            if found >= 3:
                break
    # everything built so far, the ends of the reachable ranges included, nearest first
    nearest = sorted((d for d in builder.cache.values() if d is not None), key=lambda d: abs(d.stiffness - target))
    nearest = [d for i, d in enumerate(nearest) if not any(_same(d.kind, d.cone_angles, e) for e in nearest[:i])][:3]
    where = (f"cone angle <= {min(limits.max_cone_angle, BUCKLING_WARN_DEG):g} deg, {tmpl.n_layers} layers, "
             f"{tmpl.thickness:g} mm sheet")
    best = (f"; nearest design: {nearest[0].kind} " + "/".join(f"{b:g}" for b in nearest[0].cone_angles)
            + f" deg at {nearest[0].stiffness:.0f} N/m") if nearest else ""
    msg = f"= {target:g} N/m is out of reach within {tolerance * 100:g}% ({where}): reachable {text}{best}"
    hints = []
    if below is not None:
        hints.append(f"--stiffness {math.floor(below):.0f}")
    if above is not None:
        hints.append(f"--stiffness {math.ceil(above):.0f}")
    if above is None:
        hints.append("several springs in parallel")
    if below is None:
        hints.append("more layers (K falls as 1/n_layers)")
    return TargetOutOfReach(msg, " or ".join(hints), reach, nearest)


def _check_inputs(target, tolerance, grid_step, top, limits: DesignLimits, model) -> float:
    if isinstance(target, bool) or not isinstance(target, (int, float)) or not math.isfinite(target) or target <= 0:
        raise SpecError("stiffness", f"= {target!r} must be a positive number of N/m", "stiffness = 1000")
    if not 0 < tolerance < 1:
        raise SpecError("tolerance", f"= {tolerance:g} must lie in (0, 1) (a fraction)", "tolerance = 0.02")
    if not 0.05 <= grid_step <= 10:
        raise SpecError("grid_step", f"= {grid_step:g} deg must lie in [0.05, 10]", "grid_step = 1")
    if top < 1:
        raise SpecError("top", f"= {top} must be >= 1", "top = 8")
    hi = model.domain.beta_range[1]
    if limits.max_cone_angle > hi + TOL.bound:
        raise SpecError("max_cone_angle", f"= {limits.max_cone_angle:g} deg is above {hi:g} deg, the largest "
                        f"angle model '{model.name}' was measured on (and the paper's buckling limit is "
                        f"{BUCKLING_WARN_DEG:g} deg)", f"max_cone_angle = {hi:g}")
    bad = [k for k in limits.kinds if k not in ("single", "double")]
    if bad:
        raise SpecError("kinds", f"unknown kind {bad[0]!r}", "single or double")
    return float(target)


def _check_size_limits(tmpl: ReboSpec, limits: DesignLimits, model) -> None:
    d_min = 2.0 * tmpl.geometry.outer_radius
    if limits.max_diameter is not None and limits.max_diameter < d_min:
        raise SpecError("max_diameter", f"= {limits.max_diameter:g} mm is below the {d_min:.1f} mm across the "
                        f"fin tips of the geometry model '{model.name}' covers",
                        f"max_diameter >= {math.ceil(d_min * 10) / 10:.1f}")
    if limits.min_stroke is not None:
        curve = force_stroke(tmpl, model, stiffness=100.0)     # the stroke does not depend on K
        if curve.usable_stroke < limits.min_stroke:
            per_layer = curve.usable_stroke / tmpl.n_layers
            need = math.ceil(limits.min_stroke / per_layer)
            raise SpecError("stroke", f"= {limits.min_stroke:g} mm exceeds the usable stroke "
                            f"{curve.usable_stroke:.1f} mm of {tmpl.n_layers} layers",
                            f"stroke <= {math.floor(curve.usable_stroke * 10) / 10:.1f}, or layers >= {need}")


def pick(result: DesignResult, rank: int = 1) -> Design:
    if not 1 <= rank <= len(result.designs):
        raise SpecError("pick", f"= {rank} is not a rank in 1..{len(result.designs)}", "pick = 1")
    return result.designs[rank - 1]
