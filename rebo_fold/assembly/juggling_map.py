"""The juggling return map ``apex_k → apex_{k+1}`` and what follows from it.

* :func:`fixed_point` — the steady apex, by root finding on ``P(h) − h``
  (secant, which converges in a few steps because ``P`` is nearly affine,
  with a bracketed Brent fallback), and its stability from the slope
  ``P'(h*)`` (stable when ``|P'| < 1``).
* :func:`basin` — sweep starting apexes, bounce until converged; a start
  belongs to the basin when it reaches the fixed point without a capture
  and without leaving the spring's Hookean range.
* :func:`apex_vs_precompression` — steady apex per ball over ``p_com``.
* :func:`calibrate` — fit ``B_s`` (optionally also the ball's restitution)
  to measured ``(p_com, steady apex)`` pairs by least squares.

For ``B_s = 0`` and the paper's separation rule the map is affine,
``P(h) = e²·(h + p) + ½K_es·p²/(m·g) − p``, so ``h* = (e²p + ½K_es p²/(mg) − p)/(1 − e²)``
(see :func:`lossless_spring_fixed_point`); the tests use it as ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from .juggling import Ball, Bounce, JugglingModel, bounce, simulate


def return_map(model: JugglingModel, apex_mm: float) -> float:
    """``P(h)``: the apex (mm) after one bounce from apex ``h`` (nan if the ball is captured)."""
    return bounce(model, apex_mm).next_apex


def return_map_curve(model: JugglingModel, apexes) -> np.ndarray:
    return np.array([return_map(model, float(h)) for h in np.asarray(apexes, dtype=float)])


@dataclass(frozen=True)
class FixedPoint:
    apex: float            # mm above the paddle's rest position
    slope: float           # P'(h*)
    bounce: Bounce         # the steady bounce (hit duration, velocities, energy, power)

    @property
    def stable(self) -> bool:
        return abs(self.slope) < 1.0

    def as_dict(self) -> dict:
        b = self.bounce
        return {"apex_mm": self.apex, "slope": self.slope, "stable": self.stable,
                "contact_velocity_mm_per_s": b.contact_velocity, "exit_velocity_mm_per_s": b.exit_velocity,
                "hit_duration_s": b.hit_duration, "max_compression_mm": b.max_compression,
                "flight_time_s": b.flight_time, "energy_injected_J": b.energy_injected,
                "impact_loss_J": b.impact_loss, "damping_loss_J": b.damping_loss, "mean_power_W": b.mean_power,
                "beyond_hookean": b.beyond_hookean}


def lossless_spring_fixed_point(model: JugglingModel) -> float:
    """Closed-form ``h*`` (mm) for ``B_s = 0`` and separation at rest length."""
    # slope of the affine map: speed kept at touchdown, then shared with the paddle
    e2 = (model.ball.restitution * model.ball.mass / model.hit_mass) ** 2
    p, m, g = model.precompression * 1e-3, model.hit_mass, model.gravity
    if e2 >= 1:
        return math.inf
    return 1e3 * (e2 * p + 0.5 * model.stiffness * p * p / (m * g) - p) / (1 - e2)


def _excess(model: JugglingModel, h: float) -> float:
    return return_map(model, h) - h


def fixed_point(model: JugglingModel, guess: float = 100.0, xtol: float = 1e-9) -> FixedPoint:
    """The steady apex (mm), its slope and the steady bounce; SpecError if there is none."""
    from scipy.optimize import brentq, root_scalar

    apex = None
    try:
        sol = root_scalar(lambda h: _excess(model, h), x0=guess, x1=guess * 1.05 + 1.0, method="secant",
                          xtol=xtol, maxiter=30)
        if sol.converged and math.isfinite(sol.root) and sol.root >= 0:
            apex = sol.root
    except (SpecError, ValueError, ZeroDivisionError):
        apex = None
    if apex is None:
        apex = brentq(lambda h: _excess(model, h), *_bracket(model), xtol=xtol)
    step = min(max(1e-3 * apex, 1e-2), 0.5 * (apex + model.precompression))   # stay above the paddle
    slope = (return_map(model, apex + step) - return_map(model, apex - step)) / (2 * step)
    return FixedPoint(apex=float(apex), slope=float(slope), bounce=bounce(model, apex))


def _bracket(model: JugglingModel) -> tuple[float, float]:
    """Apexes ``a < b`` with ``P(a) > a`` and ``P(b) < b`` (mm)."""
    heights = [0.0] + [10.0 * 2 ** k for k in range(15)]        # up to ~164 m
    previous = None
    saw_gain = False
    for h in heights:
        g = _excess(model, h)
        if math.isnan(g):
            previous = None
            continue
        if g > 0:
            saw_gain = True
            previous = h
        elif previous is not None:
            return previous, h
    if saw_gain:
        raise SpecError("damping", f"= {model.damping:g} N·s/m: no steady apex, the ball gains energy every "
                        f"bounce up to {heights[-1] / 1e3:g} m", "damping > 0 or a ball with restitution < 1")
    raise SpecError("precompression", f"= {model.precompression:g} mm is too small to juggle the "
                    f"{model.ball.name} ball: it loses height every bounce or stays on the paddle",
                    f"precompression = {model.robot.stroke:g}")


@dataclass(frozen=True)
class Basin:
    starts: np.ndarray          # mm
    final: np.ndarray           # apex after the sweep's bounces (nan if failed)
    converged: np.ndarray       # bool
    fixed_point: FixedPoint
    bounces: int
    runs: tuple = ()

    @property
    def interval(self) -> tuple[float, float] | None:
        """The contiguous range of swept starts around ``h*`` that converge (mm)."""
        ok = self.converged
        if not ok.any():
            return None
        centre = int(np.argmin(np.abs(self.starts - self.fixed_point.apex)))
        if not ok[centre]:
            return None
        lo = hi = centre
        while lo > 0 and ok[lo - 1]:
            lo -= 1
        while hi < len(ok) - 1 and ok[hi + 1]:
            hi += 1
        return float(self.starts[lo]), float(self.starts[hi])

    def as_dict(self) -> dict:
        iv = self.interval
        return {"swept_mm": [float(self.starts[0]), float(self.starts[-1])], "n_starts": len(self.starts),
                "bounces": self.bounces, "converged_fraction": float(self.converged.mean()),
                "interval_mm": list(iv) if iv else None,
                # True where the basin reaches the end of the sweep (the true edge lies beyond it)
                "interval_reaches_sweep_end": [bool(iv and iv[0] == self.starts[0]),
                                               bool(iv and iv[1] == self.starts[-1])]}


MIN_SLOPE = 1e-6     # a return map flatter than this converges in a bounce or two anyway


def bounces_to_converge(slope: float, tol: float = 1e-3, cap: int = 400) -> int:
    """Bounces for an error to shrink by ``tol`` at the given slope (plus margin)."""
    s = min(max(abs(slope), MIN_SLOPE), 0.999)
    return int(min(cap, math.ceil(math.log(tol) / math.log(s)) + 5))


def basin(model: JugglingModel, starts=None, bounces: int | None = None, tol: float = 0.01,
          fp: FixedPoint | None = None) -> Basin:
    """Which starting apexes (mm) reach the steady apex within ``tol`` (relative)?"""
    fp = fp or fixed_point(model)
    if starts is None:
        starts = np.linspace(-0.9 * model.precompression, max(6 * fp.apex, 300.0), 31)
    starts = np.asarray(starts, dtype=float)
    n = bounces or bounces_to_converge(fp.slope, tol / 10)
    finals, conv, runs = [], [], []
    for h0 in starts:
        run = simulate(model, float(h0), n)
        runs.append(run)
        last = run.apexes[-1]
        ok = all(b.ok for b in run.bounces) and len(run.bounces) == n
        ok = ok and abs(last - fp.apex) <= tol * max(fp.apex, 1.0)
        finals.append(last)
        conv.append(ok)
    return Basin(starts, np.array(finals), np.array(conv), fp, n, tuple(runs))


def steady_states(balls, precompressions, base: JugglingModel | None = None) -> dict[str, list]:
    """Per ball, the :class:`FixedPoint` at each ``p_com`` (mm), or None where it cannot be juggled."""
    base = base or JugglingModel()
    out = {}
    for b in balls:
        row: list[FixedPoint | None] = []
        guess = 100.0
        for p in precompressions:
            try:
                fp = fixed_point(base.replace(ball=b, precompression=float(p)), guess=guess)
                row.append(fp)
                guess = max(fp.apex, 1.0)
            except SpecError:
                row.append(None)
        out[b.name] = row
    return out


def apex_vs_precompression(balls, precompressions, base: JugglingModel | None = None) -> dict[str, np.ndarray]:
    """Steady apex (mm, nan where the ball cannot be juggled) per ball over ``p_com`` (mm)."""
    return {name: np.array([fp.apex if fp else math.nan for fp in row])
            for name, row in steady_states(balls, precompressions, base).items()}


@dataclass(frozen=True)
class Calibration:
    damping: float                 # N·s/m
    restitution: float
    rms_residual: float            # mm
    predicted: np.ndarray          # mm
    measured: np.ndarray           # mm
    precompression: np.ndarray     # mm
    fitted: tuple

    def as_dict(self) -> dict:
        return {"damping_N_s_per_m": self.damping, "restitution": self.restitution, "fitted": list(self.fitted),
                "rms_residual_mm": self.rms_residual,
                "points": [{"precompression_mm": float(p), "measured_apex_mm": float(m), "model_apex_mm": float(q)}
                           for p, m, q in zip(self.precompression, self.measured, self.predicted)]}


def calibrate(pairs, ball: Ball, base: JugglingModel | None = None, fit_restitution: bool = False) -> Calibration:
    """Fit ``B_s`` (and optionally the ball's restitution) to measured steady apexes.

    ``pairs``: rows ``(precompression_mm, steady_apex_mm)`` for one ball.
    B_s and restitution both remove energy in proportion to the impact
    energy, so fitting both needs data over a wide range of ``p_com`` and is
    ill-conditioned otherwise; the default fits B_s only.
    """
    from scipy.optimize import least_squares

    data = np.asarray(pairs, dtype=float)
    if data.ndim != 2 or data.shape[1] != 2 or len(data) < (2 if fit_restitution else 1):
        raise SpecError("calibration", f"needs rows of (precompression_mm, apex_mm), got shape {data.shape}",
                        "a CSV with header precompression_mm,apex_mm and at least 2 rows")
    base = (base or JugglingModel()).replace(ball=ball)
    p, h = data[:, 0], data[:, 1]
    for pk in p:
        base.replace(precompression=float(pk))      # validates each p_com
    if np.any(h < 0):
        raise SpecError("calibration", "measured apex heights must be ≥ 0 mm", "apex above the paddle")

    def model_for(x):
        b = ball if not fit_restitution else Ball(ball.name, ball.mass, float(min(x[1], 1.0)), ball.description)
        return base.replace(ball=b, damping=float(x[0]))

    def predict(x):
        m = model_for(x)
        out = []
        for pk, hk in zip(p, h):
            try:
                out.append(fixed_point(m.replace(precompression=float(pk)), guess=max(hk, 1.0)).apex)
            except SpecError:
                out.append(-1e3)       # no juggling: a large residual steers the fit away
        return np.array(out)

    x0 = [base.damping] + ([ball.restitution] if fit_restitution else [])
    lower = [0.0] + ([0.01] if fit_restitution else [])
    upper = [np.inf] + ([1.0] if fit_restitution else [])
    res = least_squares(lambda x: predict(x) - h, x0, bounds=(lower, upper), x_scale="jac", diff_step=1e-6,
                        xtol=1e-12, ftol=1e-12, gtol=1e-12)
    final = model_for(res.x)
    pred = predict(res.x)
    return Calibration(damping=float(res.x[0]), restitution=final.ball.restitution,
                       rms_residual=float(np.sqrt(np.mean((pred - h) ** 2))), predicted=pred, measured=h,
                       precompression=p, fitted=("damping", "restitution") if fit_restitution else ("damping",))


def read_calibration_csv(text: str) -> np.ndarray:
    """Rows ``(precompression_mm, apex_mm)`` from a CSV with that header."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    header = [c.strip() for c in lines[0].split(",")] if lines else []
    if "precompression_mm" not in header or "apex_mm" not in header:
        raise SpecError("calibration", f"CSV header must name precompression_mm and apex_mm (got {','.join(header)})",
                        "a header line precompression_mm,apex_mm")
    ip, ia = header.index("precompression_mm"), header.index("apex_mm")
    try:
        rows = [[float(v) for v in ln.split(",")] for ln in lines[1:]]
        return np.array([[r[ip], r[ia]] for r in rows], dtype=float)
    except (ValueError, IndexError) as exc:
        raise SpecError("calibration", f"CSV has a bad row ({exc})", "two numbers per row") from None
