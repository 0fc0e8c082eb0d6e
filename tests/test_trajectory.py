"""Circles and waypoint paths → motor commands, feasibility and tracking error."""

from __future__ import annotations

import io

import numpy as np
import pytest

from rebo_fold.assembly import kinematics as kin
from rebo_fold.assembly import trajectory as tr
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.errors import SpecError
from rebo_fold.formats.csv import trajectory_csv

P = JugglerParams()


@pytest.mark.parametrize("radius,plane,axes", [(7.0, "horizontal", (0, 1)), (6.0, "vertical", (0, 2)),
                                              (6.0, "vertical-yz", (1, 2))])
def test_paper_circles_are_feasible_and_exact(radius, plane, axes):
    path = tr.circle(P, radius, plane, period=2.0, rate=100.0)
    centre = np.array([0.0, 0.0, 77.0])
    offset = path.points - centre
    fixed = next(k for k in range(3) if k not in axes)
    assert np.allclose(offset[:, fixed], 0.0)
    assert np.allclose(np.linalg.norm(offset, axis=1), radius)
    assert np.allclose(path.points[0], path.points[-1])                  # closed
    assert np.max(np.abs(kin.forward(P, path.motor_angles) - path.points)) < 1e-9
    report = tr.feasibility(path)
    assert report.feasible and report.n_unreachable == 0 and report.min_margin > 0
    assert report.max_radius > radius
    # peak path speed of a circle is 2πr/T (sampled chord slightly shorter)
    assert report.max_speed == pytest.approx(2 * np.pi * radius / 2.0, rel=1e-3)


def test_max_radius_is_the_feasibility_edge():
    for plane in ("horizontal", "vertical"):
        r = tr.max_circle_radius(P, plane=plane)
        assert tr.feasibility(tr.circle(P, r * 0.999, plane, rate=400)).feasible
        assert not tr.feasibility(tr.circle(P, r * 1.01, plane, rate=400)).feasible


def test_infeasible_circle_names_radius_and_a_feasible_one():
    path = tr.circle(P, 15.0, "horizontal")
    report = tr.feasibility(path)
    assert not report.feasible and report.n_unreachable > 0 and report.min_margin < 0
    with pytest.raises(SpecError) as err:
        tr.require_feasible(path, report)
    assert err.value.parameter == "radius"
    suggested = float(err.value.feasible.split("≤")[1])
    tr.require_feasible(tr.circle(P, suggested, "horizontal"))         # the suggestion works
    with pytest.raises(SpecError) as err:
        tr.require_feasible(tr.circle(P, 1.0, center=(0, 0, 95)))
    assert err.value.parameter == "center"


def test_bad_circle_arguments():
    with pytest.raises(SpecError, match="plane"):
        tr.circle(P, 5.0, "diagonal")
    with pytest.raises(SpecError, match="radius"):
        tr.circle(P, -1.0)


def test_csv_has_units_and_round_trips():
    path = tr.circle(P, 7.0, rate=50.0)
    text = trajectory_csv(path)
    header = text.splitlines()[0].split(",")
    assert header == ["t_s", "x_mm", "y_mm", "z_mm", "l1_mm", "l2_mm", "l3_mm",
                      "theta1_deg", "theta2_deg", "theta3_deg"]
    table = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    assert table.shape == (len(path.t), 10)
    assert np.allclose(kin.forward(P, table[:, 7:10]), table[:, 1:4], atol=1e-5)


def test_waypoints_timing_and_sampling():
    pts = [[0, 0, 77], [5, 0, 77], [5, 5, 80]]
    path = tr.waypoints(P, pts, speed=10.0, rate=100.0)
    seg2 = np.sqrt(25 + 9)
    assert path.t[-1] == pytest.approx((5 + seg2) / 10.0)
    for w in pts:                                              # every waypoint is a sample
        assert np.min(np.linalg.norm(path.points - w, axis=1)) < 1e-12
    assert tr.feasibility(path).feasible
    timed = tr.waypoints(P, pts, times=[0.0, 1.0, 3.0], rate=10.0)
    assert np.allclose(np.interp(2.0, timed.t, timed.points[:, 2]), 78.5)
    with pytest.raises(SpecError):
        tr.waypoints(P, pts, times=[0.0, 2.0, 1.0])
    with pytest.raises(SpecError):
        tr.waypoints(P, [[0, 0, 77]])


def test_unreachable_waypoint_is_reported():
    path = tr.waypoints(P, [[0, 0, 77], [25, 0, 77]], speed=25.0)
    report = tr.feasibility(path)
    assert not report.feasible and report.first_unreachable_t > 0
    with pytest.raises(SpecError) as err:
        tr.require_feasible(path)
    assert err.value.parameter == "waypoints" and "l_min" in str(err.value)


def test_tracking_error_metrics():
    path = tr.circle(P, 7.0, cycles=2.0)
    t = np.linspace(0.1, 3.9, 300)
    ref = np.column_stack([np.interp(t, path.t, path.points[:, k]) for k in range(3)])
    exact = tr.tracking_error(path, t, ref)
    assert exact.rms < 1e-12 and exact.max < 1e-12
    shifted = tr.tracking_error(path, t, ref + [0.3, 0.0, 0.4])
    assert shifted.rms == pytest.approx(0.5) and shifted.max == pytest.approx(0.5)
    assert shifted.rms_percent_radius == pytest.approx(100 * 0.5 / 7.0)
    # a lagging robot: error ≈ r·ω·lag for small lags
    lag = 0.01
    lagged = np.column_stack([np.interp(t - lag, path.t, path.points[:, k]) for k in range(3)])
    err = tr.tracking_error(path, t, lagged)
    assert err.rms == pytest.approx(7.0 * 2 * np.pi / 2.0 * lag, rel=0.01)
    with pytest.raises(SpecError, match="outside the command"):
        tr.tracking_error(path, np.array([0.0, 10.0]), np.zeros((2, 3)) + 77)


def test_read_points_csv():
    pts, t = tr.read_points_csv("t_s,x_mm,y_mm,z_mm\n0,0,0,77\n1,1,0,77\n")
    assert pts.shape == (2, 3) and t.tolist() == [0.0, 1.0]
    pts, t = tr.read_points_csv("# comment\nx_mm,y_mm,z_mm\n0,0,77\n")
    assert t is None
    with pytest.raises(SpecError, match="z_mm"):
        tr.read_points_csv("x,y,z\n0,0,77\n")
    with pytest.raises(SpecError, match="non-numeric"):
        tr.read_points_csv("x_mm,y_mm,z_mm\n0,a,77\n")
