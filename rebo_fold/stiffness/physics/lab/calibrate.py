"""Calibration from a lab's own tests: force-stroke curves in, a sheet file out.

What is read (``read_curve``), one compression test per file:

* **plain CSV**: two numeric columns, stroke (mm) and force (N); ``#`` lines and
  one header line of names are skipped;
* **testing-machine CSV**, as Instron Bluehill exports it (and any export laid
  out the same way): a header row of quoted column names, optionally a row of
  units in brackets, then numbers.  The stroke column is the first named
  Extension, Displacement, Position, Stroke or Deflection, the force column the
  first named Load or Force; units (mm, cm, m, in; N, kN, mN, lbf, kgf) come
  from the units row or the names ("Load (kN)").  Compression may be negative.

Each curve is cleaned as a test engineer would: the loading part only (up to
the largest stroke), from first contact (the force first above
``CONTACT_SHARE`` of its maximum, where stroke and force are zeroed), averaged
into at most ``RECORD_POINTS`` stroke bins.  Its K is ``protocol.hookean_fit``,
the rule the virtual test uses.

Each file's specimen is a single spring (``jobs.lab`` reads it from the spec
TOML beside the file).  The model side is the virtual test of that spec on the
base sheet (``protocol.virtual_test``).

What is fitted (``calibrate``), at most two constants:

* ``modulus``: a factor ``s`` on the sheet's E (every elastic force of the model
  scales with E, so the virtual test's K does: K = s K_b);
* ``ends``: a compliance ``c`` (mm/N) in series with each spring, what the lab's
  ends and mounting add: 1/K = 1/(s K_b) + c.
* ``yield``: the rotation past which the creases yield (``Sheet.crease_yield_deg``,
  the worked-crease law ``fe.creases.YieldingCrease``), by a search over a grid (``YIELDS``,
  ``--yields``): at each yield the tests' virtual tests are run on their loading
  (``cycle``: 2 for records taken after one cycle to solid, as the paper's
  repeating curves were) and the other constants fitted; the yield with the
  smallest residual wins, and its standard error is a profile over its grid
  neighbours.  The yield shows in how K changes with the cone angle, so it
  needs specimens of two or more cone angles.

Each candidate (s, c) is judged like the tests: the body's virtual-test
record scaled by s in force, c F added to its stroke, stopped at 40 N and
fitted by the same Hookean rule (``predicted``); least squares on the relative
residuals of K, started from the linear answer on 1/K (``fit_constants``).
It is identifiable only when the specimens' K_b differ enough
(``MIN_SPREAD``): springs of several layer counts (c is the intercept of 1/K
against the number of layers).  Otherwise it is refused with what to add.
Intervals are the fit's standard errors (from its residuals, n - p degrees of
freedom), so they need more tests than constants.  Carried to each test's K
(the constants' covariance through the fit's Jacobian, and with the yield
fitted the profile's move of that K), their largest at each cone angle is
written into the sheet (``calibration_relative_sigma``): the calibration term
of the virtual test's K on it, the number the fit matched
(``uncertainty.calibration_share``).  The softening past yield is the base
sheet's and is not fitted: a handful of K cannot identify a fourth constant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ....errors import SpecError
from ....tomlfile import toml_string
from .records import FITS, MIN_SPREAD, YIELDS, LabTest


@dataclass(frozen=True)
class LabCalibration:
    """The fitted constants, their standard errors and the residual of every test."""

    sheet: Any                    # the calibrated Sheet
    base: Any                     # the sheet the virtual tests ran on
    fitted: tuple[str, ...]
    modulus_factor: float
    modulus_factor_se: float | None
    end_compliance: float         # mm/N
    end_compliance_se: float | None
    rows: tuple[dict[str, Any], ...]
    rms_relative: float
    notes: tuple[str, ...] = ()
    level: int = 1
    cycle: int = 1                # the loading the tests recorded
    yield_deg_se: float | None = None
    yield_profile: tuple[dict[str, Any], ...] = ()       # with "yield" fitted: each grid point's fit

    def to_dict(self) -> dict[str, Any]:
        return {"fitted": list(self.fitted), "modulus_factor": self.modulus_factor,
                "modulus_factor_se": self.modulus_factor_se, "E_MPa": self.sheet.E_MPa,
                "E_MPa_se": None if self.modulus_factor_se is None else self.modulus_factor_se * self.base.E_MPa,
                "end_compliance_mm_per_N": self.end_compliance, "end_compliance_se_mm_per_N": self.end_compliance_se,
                "crease_yield_deg": self.sheet.crease_yield_deg, "crease_yield_deg_se": self.yield_deg_se,
                "yield_profile": list(self.yield_profile), "cycle": self.cycle,
                "base_sheet": self.base.name, "path_level": self.level, "tests": list(self.rows),
                "rms_relative_residual": self.rms_relative, "notes": list(self.notes),
                "sheet": self.sheet.to_dict()}


OTHER_LAYER_COUNTS = ("specimens of other layer counts, e.g. 2, 4 and 8 layers (the ends are the intercept of 1/K "
                      "against the number of layers), or --fit modulus")


def check_fit(fit: tuple[str, ...]) -> tuple[str, ...]:
    """The constants asked for: the modulus, with the ends, the crease yield or both."""
    if not fit or any(f not in FITS for f in fit) or len(set(fit)) != len(fit) or "modulus" not in fit:
        raise SpecError("fit", f"= {','.join(fit)!r} must be modulus, optionally with ends and yield",
                        "fit = modulus,ends")
    return tuple(fit)


def check_yields(yields: Any) -> tuple[float, ...]:
    """The yield grid: two or more distinct rotations in (0, 90) deg, sorted."""
    try:
        grid = tuple(sorted({float(y) for y in yields}))
    except (TypeError, ValueError):
        grid = ()
    if len(grid) < 2 or not all(0.0 < y < 90.0 and math.isfinite(y) for y in grid):
        shown = ",".join(map(str, yields)) if isinstance(yields, (list, tuple)) else str(yields)
        raise SpecError("yields", f"= {shown} must be two or more distinct rotations in (0, 90) deg",
                        "yields = 10,20,30,40")
    return grid


def enough_tests(n: int, fit: tuple[str, ...], cone_angles: Any = (), conditions: int | None = None) -> None:
    """Refuse, before anything is solved, too few tests for the constants, fewer distinct specimens
    (``conditions``: cone angle, layers, rest length) than constants, or one cone angle for the yield."""
    p = len(fit)
    if n < p + 1:
        raise SpecError("data", f"{n} test(s) for {p} constant(s) ({', '.join(fit)}): the fit needs at least "
                        f"{p + 1} for an interval", f"{p + 1 - n} more specimen(s)")
    if conditions is not None and conditions < p:
        raise SpecError("data", f"{conditions} distinct specimen(s) (cone angle, layers) for {p} constants "
                        f"({', '.join(fit)}): repeats of one specimen do not identify another constant",
                        f"{p - conditions} more specimen(s) of another cone angle or layer count")
    if "yield" in fit and len(set(cone_angles)) < 2:
        raise SpecError("data", "every specimen has one cone angle: the crease yield shows in how K changes with "
                        "the cone angle, so the tests cannot tell it from the modulus",
                        "specimens of a second cone angle (e.g. 30 and 45 deg), or --fit without yield")


def identifiable(k_body: np.ndarray, fit: tuple[str, ...]) -> None:
    """Refuse data whose model K cannot identify the modulus and ends asked for (``enough_tests`` checks
    the counts and, for the yield, the cone angles), saying what to add."""
    enough_tests(len(k_body), fit)
    if "ends" in fit:
        spread = float(k_body.max() / k_body.min())
        if spread < MIN_SPREAD:
            raise SpecError("data", f"cannot tell the sheet's modulus from the ends: the specimens' model K lie "
                            f"within {spread:.2f}x of each other (need {MIN_SPREAD:g}x)", OTHER_LAYER_COUNTS)


def fit_constants(k_meas: np.ndarray, k_body: np.ndarray, fit: tuple[str, ...]):
    """(s, se_s, c mm/N, se_c, predicted K) by weighted linear least squares on 1/K (see module doc)."""
    y = 1.0 / k_meas                                   # m/N
    w = k_meas                                         # relative residuals: K * d(1/K) = -dK/K
    if "ends" in fit:
        A = np.column_stack([1.0 / k_body, np.ones_like(k_body)])
    else:
        A = (1.0 / k_body)[:, None]
    Aw, yw = A * w[:, None], y * w
    x, *_ = np.linalg.lstsq(Aw, yw, rcond=None)
    resid = yw - Aw @ x
    dof = len(y) - len(x)
    sigma2 = float(resid @ resid) / dof if dof > 0 else float("nan")
    cov = sigma2 * np.linalg.inv(Aw.T @ Aw)
    a = float(x[0])
    c_m = float(x[1]) if "ends" in fit else 0.0
    se_a = math.sqrt(cov[0, 0]) if dof > 0 else None
    se_c = math.sqrt(cov[1, 1]) * 1000.0 if "ends" in fit and dof > 0 else None
    s = 1.0 / a
    se_s = None if se_a is None else se_a / a ** 2
    k_pred = 1.0 / (a / k_body + c_m)
    return s, se_s, c_m * 1000.0, se_c, k_pred


def as_tested(strokes: np.ndarray, forces: np.ndarray, s: float, c: float) -> tuple[np.ndarray, np.ndarray]:
    """The body's record on a sheet ``s`` times as stiff with ends of ``c`` mm/N: forces scaled, the ends'
    stroke c F added, stopped at 40 N as the test is."""
    from .protocol import stop_at

    f = s * np.asarray(forces)
    return stop_at(np.asarray(strokes) + c * f, f)


def predicted(record: tuple[np.ndarray, np.ndarray], travel: float, s: float, c: float) -> float:
    """K (N/m) the test would measure of ``record`` as tested (``as_tested``), fitted by the same rule."""
    from .protocol import hookean_fit

    return hookean_fit(*as_tested(*record, s, c), travel).slope


def synthetic_record(spec, factor: float, ends: float, *, noise: float = 0.003, slack: float = 0.3, seed: int = 0,
                     level: int = 1, base: Any = None, cycle: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """What a test machine would record of ``spec`` on a sheet ``factor`` times as stiff as ``base`` with ends
    of ``ends`` mm/N (its loading ``cycle``): the virtual test's record scaled and lengthened so, ``slack`` mm
    of travel before contact and Gaussian force noise of ``noise`` of the force where the virtual test's
    Hookean stretch ends (the record goes on to solid, at many times that force; for round-trip checks and
    examples).  Resampling the record at a steady 0.02 mm moved its K by 1-2 % against the virtual tests'
    own records, more than the yield's signal: the round trip then picked a 10 deg yield for 20."""
    from ..model import PhysicsModel
    from ..sheets.presets import resolve_sheet
    from .protocol import virtual_test

    vt = virtual_test(spec, PhysicsModel(sheet=resolve_sheet(base)), level=level, force_limit=math.inf, cycle=cycle)
    x, f = as_tested(vt.strokes, vt.forces, factor, ends)
    x = np.concatenate([np.linspace(0.0, slack, 10), slack + x[1:]])
    f = np.concatenate([np.zeros(10), f[1:]])
    hookean = factor * float(np.interp(vt.fit.end_stroke, vt.strokes, vt.forces))
    f = f + np.random.default_rng(seed).normal(0.0, noise * hookean, len(f)) * (f > 0)
    return x, f


def calibrate(tests: list[LabTest], base: Any = None, *, fit: tuple[str, ...] = ("modulus", "ends"), level: int = 1,
              name: str = "lab-calibrated", progress=None, cycle: int = 1,
              yields: tuple[float, ...] = YIELDS) -> LabCalibration:
    """Fit the constants of ``fit`` to the tests (see module doc) and return the calibrated sheet; ``cycle``
    is the loading the tests recorded (1: the first, of creases as folded)."""
    from ..sheets.presets import resolve_sheet

    fit = check_fit(fit)
    base = resolve_sheet(base).replace(end_compliance=0.0)
    if "ends" in fit and len({(t.spec.cone_angle, t.spec.n_layers, t.spec.geometry.rest_length) for t in tests}) == 1:
        raise SpecError("data", "every specimen has one cone angle and one layer count: the tests cannot tell the "
                        "sheet's modulus from the ends", OTHER_LAYER_COUNTS)
    km = np.array([t.stiffness for t in tests])
    angles = [t.spec.cone_angle for t in tests]
    enough_tests(len(tests), fit, angles,
                 len({(t.spec.cone_angle, t.spec.n_layers, t.spec.geometry.rest_length) for t in tests}))
    if "yield" in fit and base.crease_softening >= 1.0:
        raise SpecError("fit", "yield: the base sheet's creases keep their whole stiffness past yield "
                        "(crease_softening = 1), so the yield changes nothing to fit", "crease_softening = 0.1")
    grid = check_yields(yields) if "yield" in fit else (None,)
    elastic = tuple(f for f in fit if f != "yield")          # fitted at each yield of the grid
    profile: list[_GridFit] = []
    failed: list[str] = []                                   # grid yields whose virtual tests could not be solved
    for y in grid:
        sheet = base if y is None else base.replace(crease_yield_deg=y)
        if progress and y is not None:
            progress(f"crease yield {y:g} deg")
        try:
            records, travels = _virtual_tests(tests, sheet, level, cycle, progress)
        except SpecError as exc:                       # a solve that failed, or a unit path that stopped early
            if y is None or exc.parameter not in ("solve", "protocol"):
                raise
            failed.append(f"{y:g} deg ({exc.message})")
            continue
        kb = np.array([predicted(r, tr, 1.0, 0.0) for r, tr in zip(records, travels)])
        identifiable(kb, elastic)
        profile.append(_fit_elastic(y, sheet, kb, records, travels, km, elastic, searched=len(fit) - len(elastic)))
    if failed and len(profile) < 2:
        raise SpecError("yields", f"the virtual tests could be solved at {len(profile)} of the {len(grid)} crease "
                        f"yields searched, too few for a profile: {'; '.join(failed)}",
                        "other --yields, or a finer --path-level")
    best = min(profile, key=lambda g: g.ssr)
    y, sheet, kb, k_pred = best.yield_deg, best.sheet, best.k_body, best.k_pred
    s, se_s, c, se_c, fitted, notes = best.s, best.se_s, best.c, best.se_c, best.fitted, list(best.notes)
    if failed:
        notes.append(f"left out of the yield search, where a virtual test failed: {'; '.join(failed)}")
    yield_se: float | None = None
    yield_rows: list[dict[str, Any]] = []
    k_sigma = best.k_sigma
    if y is not None:
        fitted = (*fitted, "yield")
        prof = _yield_profile(profile, len(fit))
        yield_se, yield_rows = prof.yield_se, prof.rows
        k_sigma = None if k_sigma is None else np.hypot(k_sigma, prof.k_moves)
        se_s = None if se_s is None else s * math.hypot(se_s / s, prof.log_modulus)    # the yield's trade-off too
        se_c = None if se_c is None else math.hypot(se_c, prof.ends)
        if prof.edge:
            solved = ", ".join(f"{g.yield_deg:g}" for g in profile)
            notes.append(f"the best crease yield, {y:g} deg, is at the edge of the grid solved ({solved} deg"
                         + (", the rest failed" if failed else "") + "): the best fit may lie beyond it (--yields)")
        if prof.unpinned:
            notes.append(f"the crease yield is not pinned by these tests: at {prof.unpinned} deg the residual is "
                         "within its noise of the best, so no standard error is given (add cone angles, or "
                         "tests that work the creases differently)")
    if not 1e-3 < s < 1e3:
        raise SpecError("data", f"the fitted modulus factor {s:.3g} is not physical for this sheet",
                        "tests of this sheet, or a base --sheet closer to it")
    sigmas = [None] * len(tests) if k_sigma is None else [float(g) for g in k_sigma]
    rows = tuple({"file": str(t.path), "cone_angle_deg": t.spec.cone_angle, "n_layers": t.spec.n_layers,
                  "measured_N_per_m": float(m), "hookean_fraction": t.hookean_fraction,
                  "model_body_N_per_m": float(b), "calibrated_N_per_m": float(p), "residual": float(p / m - 1.0),
                  "calibrated_relative_sigma": g}
                 for t, m, b, p, g in zip(tests, km, kb, k_pred, sigmas))
    at_angles: dict[float, float] = {}          # the largest at each cone angle tested: what an interval takes
    for t, g in zip(tests, sigmas):
        if g is not None:
            at_angles[t.spec.cone_angle] = max(g, at_angles.get(t.spec.cone_angle, 0.0))
    if not all(math.isfinite(g) and g < 10.0 for g in at_angles.values()):
        notes.append("the fit's spread of K is not finite or over 1000 % at some cone angle: the sheet carries no "
                     "calibration term (add tests)")
        at_angles = {}
    rms = float(np.sqrt(np.mean((k_pred / km - 1.0) ** 2)))
    source = (f"rebo calibrate: {len(tests)} tests, E = {s:.4g} x {base.E_MPa:g} MPa of '{base.name}'"
              + (f", ends {c:.4g} mm/N" if "ends" in fitted else "")
              + (f", creases yield past {y:g} deg (loading {cycle})" if y is not None else "")
              + f"; rms residual {rms:.1%}")
    calibrated = sheet.replace(E_MPa=base.E_MPa * s, end_compliance=c, name=name, source=source,
                               calibration_sigma=tuple(at_angles.items()),
                               calibration_loading=cycle if at_angles else 0)
    return LabCalibration(sheet=calibrated, base=base, fitted=fitted, modulus_factor=s, modulus_factor_se=se_s,
                          end_compliance=c, end_compliance_se=se_c, rows=rows, rms_relative=rms,
                          notes=tuple(notes), level=level, cycle=cycle, yield_deg_se=yield_se,
                          yield_profile=tuple(yield_rows))


def _virtual_tests(tests: list[LabTest], sheet: Any, level: int, cycle: int, progress) -> tuple[list, list]:
    """Each test's virtual-test record on ``sheet`` (its loading ``cycle``) and its travel."""
    from ..model import PhysicsModel
    from .protocol import travel, virtual_test

    model = PhysicsModel(sheet=sheet)
    records, travels = [], []
    for t in tests:
        if progress:
            progress(f"virtual test of {t.path.name}")
        vt = virtual_test(t.spec, model, level=level, force_limit=math.inf,
                          cycle=cycle if sheet.crease_yield_deg > 0 else 1)
        records.append((vt.strokes, vt.forces))
        travels.append(travel(t.spec))
    return records, travels


@dataclass(frozen=True)
class _GridFit:
    """The modulus (and ends) fitted at one crease yield of the grid (None: the base sheet's, not searched)."""

    yield_deg: float | None
    sheet: Any
    k_body: np.ndarray            # N/m, the virtual tests' K on the sheet as it is
    k_pred: np.ndarray            # N/m, as tested with the fitted constants
    k_meas: np.ndarray
    s: float
    se_s: float | None
    c: float                      # mm/N
    se_c: float | None
    fitted: tuple[str, ...]
    notes: tuple[str, ...] = ()
    k_sigma: np.ndarray | None = None    # each test's calibrated K: relative 1 sigma from the constants' covariance

    @property
    def ssr(self) -> float:
        return float(np.sum((self.k_pred / self.k_meas - 1.0) ** 2))


def _fit_elastic(y: float | None, sheet: Any, kb: np.ndarray, records: list, travels: list, km: np.ndarray,
                 fit: tuple[str, ...], searched: int = 0) -> _GridFit:
    """The modulus and the ends fitted to the records; ends that come out at their bound of 0 are dropped
    and the modulus fitted alone.  ``searched``: constants fitted outside (the yield), which the residuals'
    degrees of freedom lose too."""
    from scipy.optimize import least_squares

    def solve(fit_: tuple[str, ...], notes: tuple[str, ...] = ()) -> _GridFit:
        s0, _, c0, _, _ = fit_constants(km, kb, fit_)         # the linear answer starts the exact fit
        ends = "ends" in fit_

        def residuals(p: np.ndarray) -> np.ndarray:
            s, c = math.exp(p[0]), (p[1] if ends else 0.0)
            return np.array([predicted(r, tr, s, c) for r, tr in zip(records, travels)]) / km - 1.0

        x0 = [math.log(max(s0, 1e-3))] + ([max(c0, 0.0)] if ends else [])
        lo = [-7.0] + ([0.0] if ends else [])
        hi = [7.0] + ([10.0] if ends else [])
        sol = least_squares(residuals, x0, bounds=(lo, hi), diff_step=1e-3, xtol=1e-10, ftol=1e-12)
        dof = len(km) - len(x0) - searched
        r = sol.fun
        cov = float(r @ r) / dof * np.linalg.pinv(sol.jac.T @ sol.jac) if dof > 0 else None
        s = math.exp(sol.x[0])
        # r = K/K_meas - 1, so dK/K = J dp / (1 + r): the constants' covariance carried to each test's K
        k_sigma = None if cov is None else np.sqrt(np.einsum("ij,jk,ik->i", sol.jac, cov, sol.jac)) / (1.0 + r)
        return _GridFit(yield_deg=y, sheet=sheet, k_body=kb, k_pred=km * (1.0 + r), k_meas=km, s=s,
                        se_s=None if cov is None else s * math.sqrt(cov[0, 0]),
                        c=float(sol.x[1]) if ends else 0.0,
                        se_c=None if cov is None or not ends else math.sqrt(cov[1, 1]), fitted=fit_, notes=notes,
                        k_sigma=k_sigma)

    first = solve(fit)
    if "ends" in fit and first.c <= 1e-9:
        return solve(("modulus",), ("the ends came out at their bound of 0 mm/N: the data show no end compliance, "
                                    "so the modulus alone is fitted",))
    return first


@dataclass(frozen=True)
class _Profile:
    """What the grid says about the yield and what its trade-off adds to the other constants."""

    yield_se: float | None        # deg, None when a neighbour lies within 1 sigma (``unpinned``)
    log_modulus: float            # the yield's share of the modulus factor's 1 sigma, in log
    ends: float                   # mm/N
    k_moves: np.ndarray           # the yield's share of each test's calibrated K's relative 1 sigma
    rows: list[dict[str, Any]]
    edge: bool                    # the best yield is the first or last of the grid
    unpinned: str = ""            # the neighbours within 1 sigma, deg


def _yield_profile(profile: list[_GridFit], constants: int) -> _Profile:
    """The profile over the yield grid (``calibration.profile_sigma``): the yield's standard error is the
    larger of the two neighbours' |dy| / sqrt(dchi^2), in quadrature with the grid's own resolution
    (step / sqrt(12): the best grid point is within half a step of the best yield); the modulus and the
    ends get the neighbours' moves over sqrt(dchi^2) (their whole move where a neighbour is within 1
    sigma: a lower bound)."""
    from ..sheets.calibration import profile_sigma

    ssr = [g.ssr for g in profile]
    ys = [float(g.yield_deg or 0.0) for g in profile]        # every grid point has one
    best = int(np.argmin(ssr))
    dof = len(profile[best].k_meas) - constants
    s2 = ssr[best] / dof if dof > 0 else 0.0
    sigma_y, log_s, ends, steps, unpinned = 0.0, 0.0, 0.0, [], []
    k_moves = np.zeros(len(profile[best].k_meas))
    for j in (best - 1, best + 1):
        if not 0 <= j < len(profile):
            continue
        dssr, g = ssr[j] - ssr[best], profile[j]
        steps.append(abs(ys[j] - ys[best]))
        one = profile_sigma(ys[j] - ys[best], dssr, s2)
        if one is None:
            unpinned.append(f"{ys[j]:g}")
        sigma_y = max(sigma_y, one or 0.0)
        moved_s, moved_c = math.log(g.s / profile[best].s), g.c - profile[best].c
        log_s = max(log_s, profile_sigma(moved_s, dssr, s2) or abs(moved_s))
        ends = max(ends, profile_sigma(moved_c, dssr, s2) or abs(moved_c))
        for i, moved_k in enumerate(g.k_pred / profile[best].k_pred - 1.0):
            k_moves[i] = max(k_moves[i], profile_sigma(moved_k, dssr, s2) or abs(moved_k))
    rows = [{"yield_deg": g.yield_deg, "modulus_factor": g.s, "rms_relative_residual": math.sqrt(q / len(g.k_meas))}
            for g, q in zip(profile, ssr)]
    se = None if unpinned or s2 <= 0 else math.hypot(sigma_y, max(steps) / math.sqrt(12.0))
    return _Profile(yield_se=se, log_modulus=log_s, ends=ends, k_moves=k_moves, rows=rows,
                    edge=best in (0, len(profile) - 1), unpinned=" and ".join(unpinned))


def sheet_toml(cal: LabCalibration) -> str:
    """The calibrated sheet as the TOML file ``--sheet FILE`` takes, the fit's facts as comments."""
    sh = cal.sheet
    lines = ["# written by rebo calibrate; units: MPa, mm, kg/m^3, mm/N",
             f"# fitted: {', '.join(cal.fitted)}; rms relative residual {cal.rms_relative:.2%} over "
             f"{len(cal.rows)} tests"]
    se = cal.modulus_factor_se
    lines.append(f"# modulus factor {cal.modulus_factor:.5g}" + (f" +- {se:.2g} (1 s.e.)" if se else ""))
    if "ends" in cal.fitted:
        se_c = cal.end_compliance_se
        lines.append(f"# end compliance {cal.end_compliance:.5g} mm/N" + (f" +- {se_c:.2g}" if se_c else ""))
    if "yield" in cal.fitted:
        se_y = cal.yield_deg_se
        lines.append(f"# crease yield {sh.crease_yield_deg:g} deg" + (f" +- {se_y:.2g}" if se_y else "")
                     + f" (loading {cal.cycle}); rms over the grid: " + ", ".join(
                         f"{g['yield_deg']:g} deg {g['rms_relative_residual']:.2%}" for g in cal.yield_profile))
    for r in cal.rows:
        spread = f"; fit +-{r['calibrated_relative_sigma']:.1%}" if r["calibrated_relative_sigma"] else ""
        lines.append(f"# {Path(r['file']).name}: measured {r['measured_N_per_m']:.1f} N/m, calibrated "
                     f"{r['calibrated_N_per_m']:.1f} N/m ({r['residual']:+.1%}{spread})")
    for note in cal.notes:
        lines.append(f"# note: {note}")
    lines += ["[sheet]", f"name = {toml_string(sh.name)}", f"source = {toml_string(sh.source)}",
              f"E_MPa = {sh.E_MPa!r}", f"nu = {sh.nu!r}", f"thickness = {sh.thickness!r}",
              f"crease_width = {sh.crease_width!r}",
              f"crease_factor = {sh.crease_factor!r}", f"density = {sh.density!r}",
              f"end_compliance_mm_per_N = {sh.end_compliance!r}", f"crease_relaxation = {sh.crease_relaxation!r}",
              f"crease_yield_deg = {sh.crease_yield_deg!r}", f"crease_softening = {sh.crease_softening!r}"]
    if sh.calibration_sigma:                   # what an interval of K on this sheet takes (uncertainty.py)
        lines += [f"calibration_cone_angles_deg = {[a for a, _ in sh.calibration_sigma]!r}",
                  f"calibration_relative_sigma = {[g for _, g in sh.calibration_sigma]!r}",
                  f"calibration_loading = {sh.calibration_loading}"]
    return "\n".join(lines) + "\n"


__all__ = ["LabCalibration", "as_tested", "calibrate", "check_fit", "check_yields", "enough_tests", "fit_constants",
           "identifiable", "sheet_toml", "synthetic_record"]
