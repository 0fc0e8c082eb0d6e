"""Arc-length continuation follows a snap-back that displacement control cannot: a von Mises two-bar truss
pushed through a soft spring, against its closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebo_fold.stiffness.physics.continuation import arc_length

A, H, EA = 1.0, 0.5, 1.0          # half span, rise, axial rigidity of each bar
L0 = math.hypot(A, H)


def truss_force(w: float) -> float:
    """Vertical force of the two bars with the apex pushed down by w (closed form, compression positive)."""
    length = math.hypot(A, H - w)
    return 2.0 * EA * (L0 - length) / L0 * (H - w) / length


class Dense:
    def __init__(self, K):
        self.K = np.atleast_2d(K)

    def solve(self, b):
        return np.linalg.solve(self.K, np.atleast_1d(b))


class SpringAndTruss:
    """Apex deflection w free; the spring's far end pushed down by the control s; r = P(w) - k (s - w)."""

    def __init__(self, k: float):
        self.k = k

    def start(self):
        return (0.0, 0.0)

    def evaluate(self, state):
        w, s = state
        h = 1e-7
        dp = (truss_force(w + h) - truss_force(w - h)) / (2 * h)
        r = np.array([truss_force(w) - self.k * (s - w)])
        return r, np.array([[dp + self.k]]), np.array([-self.k])

    def record(self, state, lu):
        w, s = state
        return {"w": w, "s": s, "force": self.k * (s - w)}

    def update(self, state, dq, ds):
        return (state[0] + float(dq[0]), state[1] + ds)

    def factor(self, K):
        return Dense(K)


@pytest.mark.parametrize("k", [0.05, 0.2])
def test_the_path_goes_through_the_snap_back_on_the_closed_form(k):
    points, why = arc_length(SpringAndTruss(k), dl=0.02, q_scale=1.0, max_steps=2000, rtol=1e-11,
                             stop=lambda p: p.out["w"] > 2.2 * H)
    assert why == "stopped by the caller", why
    w = np.array([p.out["w"] for p in points])
    s = np.array([p.s for p in points])
    f = np.array([p.out["force"] for p in points])
    # every point is an equilibrium of the closed form: s = w + P(w)/k
    np.testing.assert_allclose(s, w + np.array([truss_force(x) for x in w]) / k, atol=1e-7)
    np.testing.assert_allclose(f, [truss_force(x) for x in w], atol=1e-7)
    assert np.all(np.diff(w) > 0)                      # the apex goes on through, never back
    peak = max(truss_force(x) for x in np.linspace(0, H, 2001))    # the limit point, before the apex is flat
    assert f[w <= H].max() == pytest.approx(peak, rel=1e-3)
    assert f.min() < 0                                  # the bars pull back past the flat position
    if k == 0.05:                                       # a soft spring: the control itself turns back
        assert np.any(np.diff(s) < 0)


def test_the_shell_path_by_arc_length_is_the_displacement_controlled_one():
    """Before any snap the two methods must find the same equilibria (one layer, level 1, 45 deg)."""
    from rebo_fold.stiffness.physics.calibration import load_fit, specimen
    from rebo_fold.stiffness.physics.nonlinear import path_solve

    spec, sheet = specimen(45.0, n_layers=1), load_fit().sheet
    arc = path_solve(spec, 1, sheet, 2.0, contact=True, arc=True, steps=8)
    plain = path_solve(spec, 1, sheet, 2.0, contact=True, steps=40)      # fine: it is interpolated
    assert arc.stopped == "" and arc.reached >= 2.0 and arc.mesh["method"] == "arc-length"
    assert arc.initial_stiffness == pytest.approx(plain.initial_stiffness, rel=1e-12)
    inside = arc.strokes <= plain.reached
    np.testing.assert_allclose(arc.forces[inside], np.interp(arc.strokes[inside], plain.strokes, plain.forces),
                               rtol=2e-3, atol=1e-3)
