"""Arc-length continuation: equilibrium paths past limit points and snap-backs of the control itself.

The problem: free unknowns q and a control parameter s (here the plate's
prescribed stroke), equilibrium r(q, s) = 0.  Displacement control steps s and
solves for q, so it stops where the path turns back in s (a snap-back).  Here
each step instead advances a fixed arc length dl in (q / q_scale, s) space
(Riks 1979; Crisfield 1981, with the constraint linearised at the current
iterate: the "updated normal plane" of Ramm 1981):

* predictor: the path's tangent (dq/ds = -Kff^-1 g, g = dr/ds), oriented like
  the previous step (so the path goes on through a turn instead of back);
* corrector: Newton on r = 0 and the constraint (Δq/q_scale)·δq/q_scale + Δs δs
  = dl^2 - |Δ|^2 / 2-style closure, solved by bordering (two solves with Kff);
* step control: dl grows after easy steps and halves after failed ones, and
  after a step whose corrector converged back along the path (the arc's
  sphere meets the path behind as well as ahead; where the path bends sharply,
  as when plies touch, Newton may find the point behind).

``problem`` supplies the mechanics:

* ``start()`` -> state at rest;
* ``evaluate(state)`` -> (r, Kff, g): the residual, its tangent and dr/ds;
* ``update(state, dq, ds)`` -> the new state;
* ``factor(Kff)`` -> an object with ``solve(b)``;
* ``record(state, lu)`` -> what to keep of a converged point (``ArcPoint.out``),
  given the factorisation of its tangent.

Units are the caller's.  ``tests/test_continuation.py`` follows the snap-back of
a von Mises two-bar truss behind a soft spring against its closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

MAX_ITERATIONS = 12
MAX_CUTS = 8


@dataclass(frozen=True)
class ArcPoint:
    s: float                 # the control parameter at the point
    out: Any                 # what ``problem.record`` kept of it
    iterations: int


def arc_length(problem: Any, dl: float, *, q_scale: float = 1.0, s_max: float = math.inf,
               max_steps: int = 400, rtol: float = 1e-8, force_scale: float = 1.0,
               stop=None) -> tuple[list[ArcPoint], str]:
    """Follow the path from rest in steps of arc length ``dl`` until s reaches ``s_max``, ``stop(point)`` says
    so, ``max_steps`` are taken or a step fails ``MAX_CUTS`` times; returns the points and why it ended."""
    state = problem.start()
    _, K, g = problem.evaluate(state)
    lu = problem.factor(K)
    direction = None
    points: list[ArcPoint] = []
    step = dl
    cuts = 0
    s = 0.0
    for _ in range(max_steps):
        v = -lu.solve(g)                                   # dq/ds along the path
        d = np.concatenate([v / q_scale, [1.0]])
        d /= np.linalg.norm(d)
        if direction is not None and float(d @ direction) < 0:
            d = -d                                         # keep going the way the path went
        ok, new = _correct(problem, state, d, step, q_scale, rtol, force_scale)
        if ok and direction is not None and _along(new, q_scale) @ direction < 0:
            ok = False                                     # the corrector went back along the path: a shorter arc
        if not ok:
            cuts += 1
            if cuts > MAX_CUTS:
                return points, f"no equilibrium within an arc of {step:.3g} after {MAX_CUTS} cuts (s = {s:.6g})"
            step /= 2.0
            continue
        state, ds_total, _, (_, K, g), iters = new
        lu = problem.factor(K)
        s += ds_total
        direction = _along(new, q_scale)
        point = ArcPoint(s=s, out=problem.record(state, lu), iterations=iters)
        points.append(point)
        cuts = max(cuts - 1, 0)
        if iters <= 4:
            step = min(step * 1.5, dl)
        if s >= s_max:
            return points, ""
        if stop is not None and stop(point):
            return points, "stopped by the caller"
    return points, f"{max_steps} steps taken"


def _along(new, q_scale: float) -> np.ndarray:
    """The unit direction of a converged step's increment in (q / q_scale, s)."""
    _, ds_total, dq_total, _, _ = new
    d = np.concatenate([dq_total / q_scale, [ds_total]])
    return d / np.linalg.norm(d)


def _correct(problem, state, d, step, q_scale, rtol, force_scale):
    """Predictor along ``d`` by ``step``, then bordered Newton on equilibrium and the arc constraint."""
    n = len(d) - 1
    dq_tot = d[:n] * step * q_scale
    ds_tot = float(d[n] * step)
    trial = problem.update(state, dq_tot, ds_tot)
    for it in range(1, MAX_ITERATIONS + 1):
        r, K, g = problem.evaluate(trial)
        if not np.all(np.isfinite(r)):
            return False, None
        if float(np.abs(r).max()) <= rtol * force_scale:
            return True, (trial, ds_tot, dq_tot, (r, K, g), it)
        try:
            lu = problem.factor(K)
        except (RuntimeError, np.linalg.LinAlgError):
            return False, None
        dq_r, dq_g = -lu.solve(r), -lu.solve(g)
        # constraint |(dq_tot/q_scale, ds_tot)|^2 = step^2, linearised at the iterate
        a = float(dq_tot @ dq_tot) / q_scale ** 2 + ds_tot ** 2 - step ** 2
        num = -a / 2.0 - float(dq_tot @ dq_r) / q_scale ** 2
        den = float(dq_tot @ dq_g) / q_scale ** 2 + ds_tot
        if den == 0 or not math.isfinite(num / den):
            return False, None
        ds = num / den
        dq = dq_r + ds * dq_g
        if not np.all(np.isfinite(dq)) or np.linalg.norm(dq) > 100.0 * step * q_scale:
            return False, None
        trial = problem.update(trial, dq, ds)
        dq_tot = dq_tot + dq
        ds_tot += ds
    return False, None


__all__ = ["ArcPoint", "arc_length"]
