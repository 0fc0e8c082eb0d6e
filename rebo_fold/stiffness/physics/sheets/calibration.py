"""Calibration of the crease model against the paper's law, stored as a versioned file.

Data: the paper's fitted law K = 16.0571 beta - 43.7143 N/m at the specimens it
was fitted on (beta 20..45 deg in 5 deg steps: a = 20, b = 6, dz = 10, n = 6,
8 layers, 0.2 mm; the 15 deg specimen has no exact frustum).  Fitted: two crease
constants, the crease width ``w_c`` and the crease factor ``f`` (k = f D / w_c),
by least squares on log(w_c), log(f); the sheet's modulus stays at the
datasheet-nominal value (``E_NOMINAL_MPA``), so every constant keeps a physical
meaning.  Nothing else is fitted: the shape of K(beta), the reported singles,
the juggler pair and every other geometry are predictions, and their residuals
are stored with the fit.

``calibration_v1.json`` is written by ``examples/fit_physics_calibration.py``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ....pattern.spec import ReboSpec
from .sheet import Sheet

VERSION = 1
FILE = f"calibration_v{VERSION}.json"
LAW = (16.0571, -43.7143)
BETAS = (20.0, 25.0, 30.0, 35.0, 40.0, 45.0)
SPECIMEN = dict(n_sides=6, n_layers=8, layer_height=10.0, base_side=20.0, tuck=6.0, thickness=0.2)
SINGLES = ((25.0, 320.0), (35.0, 540.0), (45.0, 725.0))     # the paper's reported single layers (N/m)
PAIR = (dict(cone_angle=45.0, base_side=20.0, tuck=5.0), dict(cone_angle=25.0, base_side=19.0, tuck=0.0), 1035.0)
E_NOMINAL_MPA = 3000.0        # polyester-based synthetic paper: datasheets 2-5 GPa
NU = 0.3
NAME = "synthetic-paper-8mil"


def law(beta: npt.ArrayLike) -> np.ndarray:
    return LAW[0] * np.asarray(beta, dtype=float) + LAW[1]


def specimen(beta: float, **changes: Any) -> ReboSpec:
    return ReboSpec(cone_angle=beta, **{**SPECIMEN, **changes})


def sheet_with(crease_width: float, crease_factor: float) -> Sheet:
    return Sheet(E_MPa=E_NOMINAL_MPA, nu=NU, thickness=SPECIMEN["thickness"], crease_width=crease_width,
                 crease_factor=crease_factor, density=1350.0, name=NAME,
                 source=f"E nominal {E_NOMINAL_MPA:g} MPa; crease constants fitted to the paper's law (v{VERSION})")


@dataclass(frozen=True)
class PhysicsFit:
    version: int
    sheet: Sheet
    level: str
    points: tuple[tuple[float, float, float], ...]       # (beta, K law, K model) N/m
    singles: tuple[tuple[float, float, float], ...]      # (beta, K reported, K model)
    pair: tuple[float, float]                            # (K reported, K model) of the juggler pair
    rms: float                                           # N/m over the law points
    evaluations: int

    @property
    def constants(self) -> dict[str, float]:
        return {"crease_width_mm": self.sheet.crease_width, "crease_factor": self.sheet.crease_factor}

    def to_dict(self) -> dict[str, Any]:
        def rel(model: float, data: float) -> float:
            return (model - data) / data
        return {
            "version": self.version, "name": self.sheet.name,
            "fitted": self.constants,
            "fixed": {"E_MPa": self.sheet.E_MPa, "nu": self.sheet.nu, "thickness_mm": self.sheet.thickness,
                      "density_kg_m3": self.sheet.density},
            "model": {"level": self.level, "rig": "bottom ring held, top ring on a rigid plate, twist held, "
                      "ends clamped", "seam": True},
            "data": "paper law K = 16.0571 beta - 43.7143 N/m at beta 20..45 deg "
                    "(specimens a20 b6 dz10 n6 8 layers 0.2 mm)",
            "law_points": [{"beta_deg": b, "law_N_per_m": k, "model_N_per_m": m, "residual": rel(m, k)}
                           for b, k, m in self.points],
            "rms_N_per_m": self.rms,
            "predictions": {
                "singles": [{"beta_deg": b, "reported_N_per_m": k, "model_N_per_m": m, "residual": rel(m, k)}
                            for b, k, m in self.singles],
                "juggler_pair": {"reported_N_per_m": self.pair[0], "model_N_per_m": self.pair[1],
                                 "residual": rel(self.pair[1], self.pair[0])},
                "ratio_K45_over_K25": {"law": float(law(45.0) / law(25.0)),
                                       "model": self.points[-1][2] / self.points[1][2]},
            },
            "evaluations": self.evaluations,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> PhysicsFit:
        sheet = sheet_with(d["fitted"]["crease_width_mm"], d["fitted"]["crease_factor"])
        return cls(version=int(d["version"]), sheet=sheet, level=d["model"]["level"],
                   points=tuple((p["beta_deg"], p["law_N_per_m"], p["model_N_per_m"]) for p in d["law_points"]),
                   singles=tuple((p["beta_deg"], p["reported_N_per_m"], p["model_N_per_m"])
                                 for p in d["predictions"]["singles"]),
                   pair=(d["predictions"]["juggler_pair"]["reported_N_per_m"],
                         d["predictions"]["juggler_pair"]["model_N_per_m"]),
                   rms=float(d["rms_N_per_m"]), evaluations=int(d["evaluations"]))


UNCERTAINTY_FILE = f"calibration_v{VERSION}_uncertainty.json"
@lru_cache(maxsize=1)
def load_uncertainty() -> dict[str, Any] | None:
    """The packaged calibration's uncertainty (``calibration_v1_uncertainty.json``), None if not packaged."""
    path = resources.files(__package__).joinpath(UNCERTAINTY_FILE)
    return json.loads(path.read_text()) if path.is_file() else None


def save_fit(fit_: PhysicsFit, path: str | Path) -> None:
    Path(path).write_text(json.dumps(fit_.to_dict(), indent=2) + "\n")


@lru_cache(maxsize=1)
def load_fit() -> PhysicsFit:
    """The packaged fit (``calibration_v1.json``)."""
    text = resources.files(__package__).joinpath(FILE).read_text()
    return PhysicsFit.from_dict(json.loads(text))


# --------------------------------------------------------------------------- v2: worked creases


def profile_sigma(delta: float, dssr: float, s2: float) -> float | None:
    """One sigma of a quantity that moves by ``delta`` from the best fit of a grid search to a neighbour
    whose best fit is worse by ``dssr`` (``s2``: the best fit's residual variance): on a locally quadratic
    profile dchi^2 = dssr / s2 and the sigma is |delta| / sqrt(dchi^2).  None when the neighbour lies
    within one sigma (dchi^2 < 1): the grid is too coarse to say more than that it is at least |delta|."""
    if s2 <= 0:
        return None
    dchi2 = dssr / s2
    return abs(delta) / math.sqrt(dchi2) if dchi2 >= 1.0 else None

WORKED_UNCERTAINTY_FILE = "calibration_v2_worked_uncertainty.json"


def worked_uncertainty(summary: dict[str, Any]) -> dict[str, Any]:
    """The relative 1 sigma of K at each law point that calibration v2's fit carries (``summary``: what
    ``examples/fit_worked_calibration.py`` writes).  Two constants were fitted to six points, so the
    residual variance has n - 2 degrees of freedom.  The modulus factor f: K is proportional to it, and the
    residual r_i = f k_i / L_i - 1 has d r_i / d log f = 1 + r_i, so var(log f) = s^2 / sum (1 + r_i)^2.
    The yield rotation was searched on a grid, so its term is a profile: a neighbouring yield whose best
    fit is worse by dchi^2 = (SSR_y - SSR_best) / s^2 moves K at point i by d_i (f refitted there); on a
    locally quadratic profile its 1 sigma is |d_i| / sqrt(dchi^2), the larger of the two neighbours' (a
    neighbour within 1 sigma counts its whole move: a lower bound, the grid is too coarse to say more).
    The two terms add in quadrature (conservative: the profile already refits f)."""
    fits = sorted(summary["fits"], key=lambda r: r["yield_deg"])
    best = min(fits, key=lambda r: r["rms_residual"])
    res = np.asarray(best["residuals"], dtype=float)
    n = len(res)
    s2 = float(res @ res) / (n - 2)
    factor = math.sqrt(s2 / float(np.sum((1.0 + res) ** 2)))
    at = fits.index(best)
    neighbours = [fits[j] for j in (at - 1, at + 1) if 0 <= j < len(fits)]
    k_best = np.asarray(best["K_fitted_N_per_m"], dtype=float)
    yield_term = np.zeros(n)
    for other in neighbours:
        r = np.asarray(other["residuals"], dtype=float)
        dssr = float(r @ r) - float(res @ res)
        moved = np.asarray(other["K_fitted_N_per_m"], dtype=float) / k_best - 1.0
        yield_term = np.maximum(yield_term, [profile_sigma(d, dssr, s2) or abs(d) for d in moved])
    rel = np.sqrt(factor ** 2 + yield_term ** 2)
    chosen = summary["chosen"]
    return {"version": summary["version"],
            "applies_to": {"E_MPa": chosen["E_MPa"], "crease_yield_deg": chosen["yield_deg"],
                           "crease_softening": summary["softening"]},
            "residual_sigma": math.sqrt(s2), "relative_sigma_modulus_factor": factor,
            "relative_sigma_yield_at_law_points": {f"{b:g}": float(y) for b, y in zip(summary["betas_deg"],
                                                                                      yield_term)},
            "relative_sigma_at_law_points": {f"{b:g}": float(r) for b, r in zip(summary["betas_deg"], rel)},
            "relative_sigma": float(rel.max()),
            "yields_searched_deg": [r["yield_deg"] for r in fits],
            "yield_at_search_edge": len(neighbours) < 2,
            "method": "modulus factor: var(log f) = s^2 / sum (1 + r_i)^2, s^2 from the residuals with n - 2 "
                      "degrees of freedom; yield: profile over the searched yields, |d K_i| / sqrt(dchi^2) of the "
                      "worse neighbour fits; in quadrature",
            "script": summary["script"]}


@lru_cache(maxsize=1)
def load_worked_uncertainty() -> dict[str, Any] | None:
    """Calibration v2's uncertainty (``calibration_v2_worked_uncertainty.json``), None if not packaged."""
    path = resources.files(__package__).joinpath(WORKED_UNCERTAINTY_FILE)
    return json.loads(path.read_text()) if path.is_file() else None


def has_v1_creases(sheet: Sheet) -> bool:
    """The crease description calibration v1 fitted: its crease factor, its crease width per thickness."""
    paper = load_fit().sheet
    return (abs(sheet.crease_factor - paper.crease_factor) < 1e-12
            and abs(sheet.crease_width / sheet.thickness - paper.crease_width / paper.thickness) < 1e-9)


def is_worked_v2(sheet: Sheet) -> bool:
    """True for calibration v2's worked sheet: the packaged sheet with v2's yield, softening and fitted
    modulus (the sheet file rounds E to 6 digits), and nothing else changed that enters K."""
    v2 = load_worked_uncertainty()
    paper = load_fit().sheet
    if not v2 or sheet.crease_yield_deg <= 0 or not has_v1_creases(sheet):
        return False
    fitted = v2["applies_to"]
    return (sheet.crease_yield_deg == fitted["crease_yield_deg"]
            and sheet.crease_softening == fitted["crease_softening"]
            and abs(sheet.E_MPa / fitted["E_MPa"] - 1.0) < 1e-5
            and sheet.nu == paper.nu and sheet.crease_relaxation == paper.crease_relaxation
            and sheet.end_compliance == paper.end_compliance)


SHAPE_FILE = "calibration_shape.json"


@lru_cache(maxsize=1)
def load_shape() -> dict[str, Any]:
    """The model's Hookean share in the virtual paper test, per calibration, and the measured one
    (``calibration_shape.json``, written with the records it comes from: ``shape_json``)."""
    return json.loads(resources.files(__package__).joinpath(SHAPE_FILE).read_text())


def shape_json(name: str, betas: list[float], shares: list[float], record: str, script: str) -> bytes:
    """``calibration_shape.json`` with the entry ``name`` replaced (the examples that run the virtual tests
    write it, so the product says what the last run measured)."""
    data = dict(load_shape())
    data[name] = {"betas_deg": list(betas), "hookean_share": list(shares), "record": record, "script": script}
    return (json.dumps(data, indent=1) + "\n").encode()


def provenance(sheet: Sheet) -> dict[str, Any]:
    """Where the sheet's crease constants come from and what that says of a K: the calibration (``kind``, and
    ``name`` as every output names it), the constants it fitted (name -> value) and to what, and the model's
    Hookean share in the virtual paper test against the measured one (the shape caveat every physics K
    carries, ``caveat``).  The share is quoted only for the constants and crease behaviour it was measured
    with; a lab's constants (``rebo calibrate``) are read from its sheet: its modulus, and its ends and
    yield where they are set."""
    v1 = load_fit()
    shape = load_shape()
    base = dict(v1.constants) if has_v1_creases(sheet) else {}
    yields = sheet.crease_yield_deg > 0
    worked = f"; creases yield past {sheet.crease_yield_deg:g} deg" if yields else ""
    as_measured = not yields and sheet.crease_relaxation == 0 and sheet.end_compliance == 0
    if sheet.calibration_sigma:                # first, as in uncertainty.calibration_share
        kind = "lab"
        name = f"the sheet's own calibration (rebo calibrate, loading {sheet.calibration_loading}){worked}"
        fitted = {**base, "E_MPa": sheet.E_MPa}
        if sheet.end_compliance > 0:
            fitted["end_compliance_mm_per_N"] = sheet.end_compliance
        if yields:
            fitted["crease_yield_deg"] = sheet.crease_yield_deg
        to = "the lab's own tests" + (" (the crease width and factor: v1's, to the paper's law)" if base else "")
        measured = None
    elif is_worked_v2(sheet):
        kind, name = "v2-worked", f"calibration v2-worked (creases yield past {sheet.crease_yield_deg:g} deg)"
        fitted = {**base, "E_MPa": sheet.E_MPa, "crease_yield_deg": sheet.crease_yield_deg}
        to = "the paper's law at six cone angles: v1's two constants, then E and the yield (softening chosen)"
        measured = shape.get("v2-worked")
    elif sheet.key() == v1.sheet.key():
        kind, name, fitted = "v1", f"calibration v{v1.version}{worked}", base
        to, measured = "the paper's law at six cone angles (20-45 deg)", shape.get("v1") if as_measured else None
    elif base:
        kind, name, fitted = "v1-creases", f"crease constants of calibration v{v1.version}{worked}", base
        to, measured = "the paper's law, on its synthetic paper (this sheet borrows them)", None
    else:
        kind, name, fitted, to, measured = "user", f"user crease constants, uncalibrated{worked}", {}, "", None
    floor = shape["measured"]["hookean_share_at_least"]
    measured_text = f"the measured springs over {Fraction(floor).limit_denominator(10)} of theirs"
    if measured is not None:
        lo, hi = min(measured["hookean_share"]), max(measured["hookean_share"])
        share = (f"in the virtual paper test ({measured['record']}) this model's layer is Hookean over "
                 f"{100 * lo:.0f}-{100 * hi:.0f} % of its travel, {measured_text}")
    else:
        v1_shares = shape["v1"]["hookean_share"]
        share = (f"not measured for these constants; calibration v1's layer is Hookean over "
                 f"{100 * min(v1_shares):.0f}-{100 * max(v1_shares):.0f} % of its travel in the virtual paper "
                 f"test, {measured_text}")
    count = f"{len(fitted)} constant{'s' if len(fitted) > 1 else ''} fitted"
    constants = (f"{count} ({', '.join(fitted)}) to {to}" if fitted
                 else "no constant fitted: user crease constants, uncalibrated")
    caveat = (f"shape: {share}: it softens from the first millimetre, so its K is the slope at rest and its curve "
              f"is not yet the spring's (docs/physics.md); {constants}")
    return {"kind": kind, "name": name, "constants_fitted": len(fitted), "fitted": fitted, "fitted_to": to,
            "hookean_share_model": None if measured is None else [lo, hi],
            "hookean_share_measured_at_least": floor, "caveat": caveat}
