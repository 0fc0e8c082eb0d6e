"""Calibration v1's fit: the crease constants least-squares fitted to the paper's law, and their covariance."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..sheets.calibration import BETAS, PAIR, SINGLES, VERSION, PhysicsFit, law, sheet_with, specimen
from ..sheets.sheet import Sheet

LOG_STEP = 0.05                  # central differences in log(constant): +-5 %


def model_curve(sheet: Sheet, level: str = "fast", betas=BETAS) -> np.ndarray:
    from ..layer.solve import layer_stiffness

    return np.array([layer_stiffness(specimen(b), sheet, level=level).stiffness for b in betas])


def fit(level: str = "fast", grid_w=(0.5, 1.0, 2.0), grid_f=(0.03, 0.1, 0.3),
        refine: int = 24, log: Callable[[str], None] | None = None) -> PhysicsFit:
    """Least-squares fit of (crease width, crease factor) to the law (a grid, then Nelder-Mead in logs)."""
    from scipy.optimize import minimize

    target = law(np.array(BETAS))
    count = [0]

    def cost(x: np.ndarray) -> float:
        w, f = float(np.exp(x[0])), float(np.exp(x[1]))
        try:
            k = model_curve(sheet_with(w, f), level)
        except Exception:
            return 1e12
        count[0] += 1
        c = float(np.sum((k - target) ** 2))
        if log:
            log(f"w_c {w:.4g} mm, f {f:.4g}: rms {math.sqrt(c / len(k)):.1f} N/m, K = {np.round(k).tolist()}")
        return c

    starts = [(cost(np.log([w, f])), np.log([w, f])) for w in grid_w for f in grid_f]
    best = min(starts, key=lambda s: s[0])[1]
    simplex = np.array([best, best + [0.35, 0.0], best + [0.0, 0.35]])     # steps of 40 % in each constant
    res = minimize(cost, best, method="Nelder-Mead",
                   options={"maxfev": refine, "xatol": 0.02, "fatol": 1.0, "initial_simplex": simplex})
    w, f = float(np.exp(res.x[0])), float(np.exp(res.x[1]))
    sheet = sheet_with(w, f)
    k = model_curve(sheet, level)
    singles = model_curve(sheet, level, [b for b, _ in SINGLES])
    from ..layer.solve import layer_stiffness
    outer, inner, k_pair = PAIR
    pair_model = sum(layer_stiffness(specimen(p["cone_angle"], base_side=p["base_side"], tuck=p["tuck"]), sheet,
                                     level=level).stiffness for p in (outer, inner))
    return PhysicsFit(version=VERSION, sheet=sheet, level=level,
                      points=tuple((b, float(t), float(m)) for b, t, m in zip(BETAS, target, k)),
                      singles=tuple((b, kr, float(m)) for (b, kr), m in zip(SINGLES, singles)),
                      pair=(k_pair, float(pair_model)), rms=float(np.sqrt(np.mean((k - target) ** 2))),
                      evaluations=count[0])




def uncertainty(fit_: PhysicsFit, log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The covariance of the fitted constants (log crease width, log crease factor) from the fit's residuals
    and a central-difference Jacobian of the six law points, and the relative 1-sigma of K it gives at each
    law point (``uncertainty.calibration_share`` takes their largest)."""
    base = np.log([fit_.sheet.crease_width, fit_.sheet.crease_factor])
    k_model = np.array([m for _, _, m in fit_.points])
    k_law = np.array([t for _, t, _ in fit_.points])
    jac = np.empty((len(k_model), 2))
    for j in range(2):
        ks = []
        for sign in (1.0, -1.0):
            x = base.copy()
            x[j] += sign * LOG_STEP
            ks.append(model_curve(sheet_with(float(np.exp(x[0])), float(np.exp(x[1]))), fit_.level))
            if log:
                log(f"constant {j}, step {sign:+g}: K = {np.round(ks[-1], 1).tolist()}")
        jac[:, j] = (ks[0] - ks[1]) / (2 * LOG_STEP)
    residual = k_model - k_law
    sigma2 = float(residual @ residual) / (len(residual) - 2)
    cov = sigma2 * np.linalg.inv(jac.T @ jac)
    rel = np.sqrt(np.einsum("ij,jk,ik->i", jac, cov, jac)) / k_model
    return {"version": fit_.version, "constants": ["log crease_width", "log crease_factor"],
            "covariance": cov.tolist(), "jacobian_N_per_m": jac.tolist(), "residual_sigma_N_per_m": sigma2 ** 0.5,
            "relative_sigma_at_law_points": {f"{b:g}": float(r) for (b, _, _), r in zip(fit_.points, rel)},
            "relative_sigma": float(rel.max()),
            "method": "least-squares covariance sigma^2 (J^T J)^-1 from the fit's residuals (n - 2 degrees of "
                      f"freedom), J by central differences of +-{LOG_STEP:g} in log(constant) at the fit's level"}


