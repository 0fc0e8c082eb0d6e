"""Arc-length continuation follows a snap-back that displacement control cannot: a von Mises two-bar truss
pushed through a soft spring, against its closed form; and the corotational shell through the snap-through
and the snap-back of the hinged cylindrical roof, against the published reference path (Sze, Liu & Lo 2004)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebo_fold.fe.continuation import arc_length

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
    from rebo_fold.stiffness.physics.layer.path import path_solve
    from rebo_fold.stiffness.physics.sheets.calibration import load_fit, specimen

    spec, sheet = specimen(45.0, n_layers=1), load_fit().sheet
    arc = path_solve(spec, 1, sheet, 2.0, contact=True, arc=True, steps=8)
    plain = path_solve(spec, 1, sheet, 2.0, contact=True, steps=40)      # fine: it is interpolated
    assert arc.stopped == "" and arc.reached >= 2.0 and arc.mesh["method"] == "arc-length"
    assert arc.initial_stiffness == pytest.approx(plain.initial_stiffness, rel=1e-12)
    inside = arc.strokes <= plain.reached
    np.testing.assert_allclose(arc.forces[inside], np.interp(arc.strokes[inside], plain.strokes, plain.forces),
                               rtol=2e-3, atol=1e-3)


@pytest.fixture(scope="module")
def roofs():
    """The two roofs on an 8 x 8 quarter (128 triangles) until C is 30 mm down (about 25 s together)."""
    from rebo_fold.fe.roof import roof_path

    return {12.7: roof_path(12.7, n=8, steps=20), 6.35: roof_path(6.35, n=8, steps=30)}


@pytest.mark.parametrize("thickness", [12.7, 6.35])
def test_the_shell_path_follows_the_hinged_roof_of_sze_2004(roofs, thickness):
    """Every point of the published path (Tables 9a, 9d, up to the 30 mm traced) lies within 2 % of its ranges
    of P and W_C from the traced path: through the 12.7 mm roof's snap-through and the 6.35 mm roof's
    snap-back, where C's deflection itself turns back (which displacement control of C cannot follow)."""
    from rebo_fold.fe.roof import P_MAX, SZE_2004, distance_to_path

    path, ref = roofs[thickness], SZE_2004[thickness]
    assert path.stopped == "" and path.deflection[-1] >= 30.0
    assert distance_to_path(path, ref[ref[:, 1] <= 30.0]).max() < 0.02
    # the first limit load and the lowest load past it, each within 2 % of the published ones
    top, ref_top = int(np.argmax(np.diff(path.load) < 0)), int(np.argmax(np.diff(ref[:, 0]) < 0))
    assert path.load[top] == pytest.approx(ref[ref_top, 0] * P_MAX, rel=0.02)
    assert path.load[top:].min() == pytest.approx(ref[ref_top:, 0].min() * P_MAX, rel=0.02)
    turned = np.diff(path.deflection) < 0
    if thickness == 6.35:      # C turns back up from 17.0 mm to 14.45 mm (the tables), then goes on down
        top = path.deflection[: int(np.argmax(turned)) + 1].max()
        assert top == pytest.approx(17.008, rel=0.01)
        assert path.deflection[int(np.argmax(turned)):].min() == pytest.approx(14.451, rel=0.02)
    else:                      # a snap-through only: C goes down all the way
        assert not turned.any()
