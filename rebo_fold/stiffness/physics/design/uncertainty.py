"""The interval every physics K carries: discretisation, calibration and model error, each a relative 1 sigma.

* **discretisation**: the size of the Richardson correction between the two
  levels a K is made from (the default ``fast`` solves levels 2 and 3); a K of
  one level L >= 2 also solves level L - 1 for it (cached).  Conservative: the
  correction is larger than the distance to the limit it corrects (8 % at 45
  deg for the 14 % correction there, docs/physics.md).
* **calibration**: the spread of K that the fitted constants' covariance
  gives at the law points, interpolated in the cone angle, for the numbers a
  calibration covers (``calibration_share``).  Calibration v1
  (``lab.law_fit.uncertainty``, packaged with the fit: 11 % at 45 deg to 37 %
  at 20 deg, since the model misses the law by that much) for sheets that
  carry its crease constants; calibration v2's worked sheet
  (``calibration.worked_uncertainty``: 3-6.5 %, its modulus factor and a
  profile over the searched yields) for its second loadings; a lab's sheet
  written by ``rebo calibrate``, its own fit's spread at the cone angles it
  tested (``Sheet.calibration_sigma``: the constants' covariance and, with
  the yield fitted, the profile over the yields), for the virtual tests'
  records it was fitted to (not the tangent at rest).
* **model**: what a fit's covariance cannot see, sized from the measured
  specimen scatter: the paper's two 35 deg single springs, 540 and 700 N/m,
  are 13 % either side of their mean (``MODEL_SCATTER``).

The terms add in quadrature; ``low`` and ``high`` are K (1 -+ total).  Units:
N/m and shares of K.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

MODEL_SCATTER = 0.13
SCATTER_SOURCE = "the paper's two 35 deg single springs (540 and 700 N/m): 13 % either side of their mean"


@dataclass(frozen=True)
class KInterval:
    stiffness: float                   # N/m
    discretisation: float | None       # relative 1 sigma, None where it could not be estimated
    calibration: float | None
    model: float

    @property
    def total(self) -> float:
        return math.sqrt(sum(t ** 2 for t in (self.discretisation, self.calibration, self.model) if t))

    @property
    def low(self) -> float:
        return self.stiffness * (1.0 - self.total)

    @property
    def high(self) -> float:
        return self.stiffness * (1.0 + self.total)

    def contains(self, k: float) -> bool:
        return self.low <= k <= self.high

    def describe(self) -> str:
        parts = [f"discretisation {_pct(self.discretisation)}", f"calibration {_pct(self.calibration)}",
                 f"model {_pct(self.model)}"]
        return (f"{self.low:.0f}-{self.high:.0f} N/m (+-{self.total:.0%}, 1 sigma: " + ", ".join(parts) + ")")

    def to_dict(self) -> dict[str, Any]:
        return {"stiffness_N_per_m": self.stiffness, "low_N_per_m": self.low, "high_N_per_m": self.high,
                "relative_total": self.total, "relative_discretisation": self.discretisation,
                "relative_calibration": self.calibration, "relative_model": self.model,
                "model_error_source": SCATTER_SOURCE, "sigma": 1}


def _pct(x: float | None) -> str:
    return "not estimated" if x is None else f"{x:.1%}"


def discretisation_share(result: Any) -> float | None:
    """The Richardson correction's size relative to K, from the levels the result was made of (or one more)."""
    from ..layer.solve import _solve_level, richardson

    levels = result.levels
    if len(levels) >= 2:
        return abs(result.body_stiffness - levels[-1].stiffness) / result.body_stiffness
    lv = levels[0]
    if lv.level < 2:
        return None
    coarse = _solve_level(result.spec, result.sheet.key(), lv.level - 1, result.rig, result.seam)
    k = richardson(coarse.stiffness, lv.stiffness, coarse.element_size, lv.element_size)
    return abs(k - lv.stiffness) / lv.stiffness


def calibration_share(sheet: Any, cone_angle: float, loading: int | None = None) -> float | None:
    """The packaged calibration's relative 1 sigma at ``cone_angle`` (deg, interpolated between the law
    points, the end values beyond them) for a tangent at rest (``loading`` None) or a virtual test's record
    of that loading; None where no calibration covers the number.  Calibration v1's crease description
    (any modulus, so a lab's sheet too): v1's for the tangent, whatever the yield (elastic at rest), and
    for the records of elastic creases (borrowed: v1 was fitted to the tangent).  Calibration v2's worked
    sheet: v2's for the records of its second and later loadings, the ones it was fitted to; None for its
    tangent and first loading, which v2 never met (4-5x the law).  A lab's calibrated sheet
    (``rebo calibrate``) carries its own fit's (``Sheet.calibration_sigma``), which replaces the packaged
    ones, for the virtual tests' records it was fitted to: for elastic creases, the record of any loading
    (the same whatever the cycle); for creases that yield, of the loading its tests recorded (the second and
    later, when that was a later one); None for the rest and for the tangent at rest (about 16 % above the
    records the fit matched)."""
    from ..sheets.calibration import has_v1_creases, is_worked_v2, load_uncertainty, load_worked_uncertainty

    if sheet.calibration_sigma:
        fitted = sheet.calibration_loading
        covered = loading is not None and (sheet.crease_yield_deg <= 0 or loading == fitted
                                           or (fitted >= 2 and loading >= 2))
        return _at({str(a): g for a, g in sheet.calibration_sigma}, cone_angle) if covered else None
    if not has_v1_creases(sheet):
        return None
    if is_worked_v2(sheet):
        v2 = load_worked_uncertainty()
        return _at(v2["relative_sigma_at_law_points"], cone_angle) if v2 and loading and loading >= 2 else None
    if loading is not None and sheet.crease_yield_deg > 0:
        return None                            # a record of creases that yield, of constants nobody fitted
    found = load_uncertainty()
    return _at(found["relative_sigma_at_law_points"], cone_angle) if found else None


def _at(table: dict[str, float], cone_angle: float) -> float:
    import numpy as np

    betas = sorted(table, key=float)
    return float(np.interp(cone_angle, [float(b) for b in betas], [table[b] for b in betas]))


def interval(result: Any) -> KInterval:
    """The interval of one layer's K (a ``PhysicsResult``)."""
    return KInterval(stiffness=result.stiffness, discretisation=discretisation_share(result),
                     calibration=calibration_share(result.sheet, result.spec.cone_angle), model=MODEL_SCATTER)


def record_interval(stiffness: float, results: list[Any], cycle: int = 1) -> KInterval:
    """The interval of a virtual test's K (N/m) recording loading ``cycle``: each layer's record is scaled to
    its converged K (``results``, ``PhysicsResult``s), so their discretisation carries over; the calibration
    is that of the loading (``calibration_share(..., loading=cycle)``).  The path level's error in the
    record's shape is not in it (``RECORD_NOTE``)."""
    layers = [KInterval(stiffness=r.stiffness, discretisation=discretisation_share(r),
                        calibration=calibration_share(r.sheet, r.spec.cone_angle, loading=cycle), model=MODEL_SCATTER)
              for r in results]
    return replace(combined(layers), stiffness=stiffness)


RECORD_NOTE = ("discretisation: that of the converged K each layer's record is scaled to; the unit path's "
               "mesh level shapes the record and its error there is not estimated")


def combined(intervals: list[KInterval]) -> KInterval:
    """Layers in parallel (a concentric pair): K adds, each term's absolute spread adds (fully correlated:
    both layers share the sheet, the mesh rule and the calibration), then back to shares of the sum."""
    k = sum(i.stiffness for i in intervals)

    def term(name: str) -> float | None:
        values = [getattr(i, name) for i in intervals]
        if any(v is None for v in values):
            return None
        return sum(v * i.stiffness for v, i in zip(values, intervals)) / k

    return KInterval(stiffness=k, discretisation=term("discretisation"), calibration=term("calibration"),
                     model=MODEL_SCATTER)


__all__ = ["MODEL_SCATTER", "RECORD_NOTE", "KInterval", "calibration_share", "combined", "discretisation_share",
           "interval", "record_interval"]
