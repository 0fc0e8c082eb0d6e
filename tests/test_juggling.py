"""The hybrid flight/hit juggling model, its return map, fixed point, basin and calibration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebo_fold.assembly import juggling_map as jm
from rebo_fold.assembly.juggling import BALLS, Ball, JugglingModel, Separation, bounce, get_ball, simulate
from rebo_fold.errors import SpecError

G = 9.81
ELASTIC = Ball("elastic", 1.0, 1.0)


def _energy_balance(model, b):
    """Exit KE − (post-impact KE + spring energy − lift), J: zero without damping."""
    m = model.hit_mass
    p = model.precompression * 1e-3
    before = 0.5 * m * (b.post_impact_velocity * 1e-3) ** 2 + model.stored_energy - m * G * p
    after = 0.5 * m * (b.exit_velocity * 1e-3) ** 2
    return after - before


@pytest.mark.parametrize("apex", [0.0, 40.0, 250.0])
def test_flight_conserves_energy(apex):
    # Flight integrated by solve_ivp (events: touchdown, apex) against energy and the closed form.
    model = JugglingModel(ball=BALLS["shot-1kg"], flight="ivp")
    b = bounce(model, apex)
    p = model.precompression * 1e-3
    assert 0.5 * (b.contact_velocity * 1e-3) ** 2 == pytest.approx(G * (apex * 1e-3 + p), rel=1e-9)
    assert b.next_apex * 1e-3 == pytest.approx((b.exit_velocity * 1e-3) ** 2 / (2 * G), rel=1e-9)
    exact = bounce(model.replace(flight="exact"), apex)
    assert b.next_apex == pytest.approx(exact.next_apex, rel=1e-9)
    assert b.flight_time == pytest.approx(exact.flight_time, rel=1e-9)


@pytest.mark.parametrize("ball", [ELASTIC, BALLS["medicine-225g"]])
def test_hit_without_damping_conserves_energy(ball):
    model = JugglingModel(ball=ball, damping=0.0)
    b = bounce(model, 120.0)
    assert abs(_energy_balance(model, b)) < 1e-9 * model.stored_energy + 1e-12
    assert abs(b.damping_loss) < 1e-9
    damped = bounce(model.replace(damping=8.0), 120.0)
    assert damped.damping_loss > 1e-3 and _energy_balance(model, damped) < -1e-3


def test_lossless_ball_gains_exactly_the_net_spring_energy():
    model = JugglingModel(ball=ELASTIC, damping=0.0)
    b = bounce(model, 100.0)
    # it falls p_com below the rest position and is lifted back: the net gain is ½K_es·p²/(m·g)
    gain = (model.stored_energy / (ELASTIC.mass * G)) * 1e3       # mm
    assert b.next_apex - b.apex == pytest.approx(gain, rel=1e-9)
    assert b.impact_loss == 0.0
    with pytest.raises(SpecError) as err:                                   # grows forever: no fixed point
        jm.fixed_point(model)
    assert err.value.parameter == "damping"


def test_hit_duration_matches_the_undamped_oscillator():
    model = JugglingModel(ball=ELASTIC, damping=0.0)
    b = bounce(model, 60.0)
    m, k = model.hit_mass, model.stiffness
    w = math.sqrt(k / m)
    y_eq = -m * G / k
    y0, v0 = -model.precompression * 1e-3, b.post_impact_velocity * 1e-3
    t = np.linspace(0, 0.2, 2_000_001)
    y = y_eq + (y0 - y_eq) * np.cos(w * t) + v0 / w * np.sin(w * t)
    crossing = t[np.argmax((y[1:] >= 0) & (y[:-1] < 0)) + 1]
    assert b.hit_duration == pytest.approx(crossing, abs=2e-7)
    assert b.max_compression == pytest.approx(-1e3 * y.min(), rel=1e-6)


@pytest.mark.parametrize("restitution,paddle", [(0.8, 0.0), (0.6, 0.0), (0.8, 0.15)])
def test_fixed_point_matches_closed_form_without_damping(restitution, paddle):
    model = JugglingModel(ball=Ball("b", 0.8, restitution), damping=0.0, paddle_mass=paddle)
    fp = jm.fixed_point(model)
    assert fp.apex == pytest.approx(jm.lossless_spring_fixed_point(model), rel=1e-8)
    assert fp.slope == pytest.approx((restitution * 0.8 / (0.8 + paddle)) ** 2, abs=1e-6)
    assert fp.stable


@pytest.mark.parametrize("name", list(BALLS))
def test_each_ball_has_a_stable_fixed_point(name):
    model = JugglingModel(ball=BALLS[name])
    fp = jm.fixed_point(model)
    assert fp.stable and 0 < fp.slope < 1
    assert bounce(model, fp.apex).next_apex == pytest.approx(fp.apex, rel=1e-8)
    run = simulate(model, 3 * fp.apex + 10, 80)
    assert run.apexes[-1] == pytest.approx(fp.apex, rel=1e-4)
    assert fp.bounce.energy_injected == pytest.approx(0.5 * 3 * 1035 * 0.0125 ** 2)
    assert fp.bounce.mean_power == pytest.approx(fp.bounce.energy_injected / fp.bounce.hit_duration)


def test_light_medicine_ball_hit_lasts_about_the_papers_0_02_s():
    fp = jm.fixed_point(JugglingModel(ball=BALLS["medicine-225g"]))
    assert 0.01 < fp.bounce.hit_duration < 0.03
    heavy = jm.fixed_point(JugglingModel(ball=BALLS["shot-1.4kg"]))
    assert heavy.bounce.hit_duration > fp.bounce.hit_duration        # ~ √(m/K_es)


def test_apex_grows_with_precompression_and_shrinks_with_mass():
    pre = [6.0, 10.0, 14.0, 18.0]
    curves = jm.apex_vs_precompression(list(BALLS.values()), pre)
    for name, apex in curves.items():
        assert np.all(np.isfinite(apex)) and np.all(np.diff(apex) > 0), name
    assert np.all(curves["shot-1kg"] > curves["shot-1.4kg"])
    assert np.all(curves["medicine-225g"] > curves["medicine-450g"])
    masses = [0.3, 0.6, 1.2]
    apex = [jm.fixed_point(JugglingModel(ball=Ball("m", m, 0.7))).apex for m in masses]
    assert apex[0] > apex[1] > apex[2]


def test_basin_excludes_starts_that_overcompress_the_spring():
    model = JugglingModel(ball=BALLS["shot-1.4kg"])
    basin = jm.basin(model, starts=np.linspace(-10, 400, 12))
    lo, hi = basin.interval
    assert lo == pytest.approx(-10) and hi < 400
    first_out = basin.starts[basin.starts > hi][0]
    assert bounce(model, first_out).beyond_hookean
    inside = basin.starts[(basin.starts >= lo) & (basin.starts <= hi)]
    assert np.all(np.abs(basin.final[np.isin(basin.starts, inside)] - basin.fixed_point.apex)
                  <= 0.01 * basin.fixed_point.apex)


def test_too_little_precompression_is_captured():
    model = JugglingModel(ball=BALLS["shot-1.4kg"], precompression=1.0)
    b = bounce(model, 0.0)
    assert b.captured and math.isnan(b.next_apex)
    assert simulate(model, 0.0, 10).ended == "captured"
    with pytest.raises(SpecError) as err:
        jm.fixed_point(model)
    assert err.value.parameter == "precompression"


def test_zero_force_separation():
    base = JugglingModel(ball=BALLS["medicine-450g"], damping=0.0)
    a = bounce(base, 80.0)
    b = bounce(base.replace(separation=Separation.ZERO_FORCE), 80.0)
    assert b.next_apex == pytest.approx(a.next_apex, rel=1e-9)        # identical without damping
    damped = base.replace(damping=6.0, separation="zero-force")
    c = bounce(damped, 80.0)
    assert c.exit_height < 0                                           # leaves before rest length
    assert c.exit_height * 1e-3 == pytest.approx(-6.0 * c.exit_velocity * 1e-3 / base.stiffness, rel=1e-6)


def test_calibration_recovers_damping():
    ball = BALLS["medicine-450g"]
    truth = JugglingModel(ball=ball, damping=7.3)
    data = [(p, jm.fixed_point(truth.replace(precompression=p)).apex) for p in (6.0, 12.0, 18.0)]
    fit = jm.calibrate(data, ball, JugglingModel(damping=2.0))
    assert fit.damping == pytest.approx(7.3, rel=1e-5)
    assert fit.rms_residual < 1e-5


def test_calibration_recovers_damping_and_restitution():
    truth_ball = Ball("b", 0.45, 0.55)
    truth = JugglingModel(ball=truth_ball, damping=7.3)
    data = [(p, jm.fixed_point(truth.replace(precompression=p)).apex) for p in (5.0, 12.0, 22.0)]
    fit = jm.calibrate(data, Ball("b", 0.45, 0.4), JugglingModel(damping=3.0), fit_restitution=True)
    assert fit.damping == pytest.approx(7.3, rel=1e-3)
    assert fit.restitution == pytest.approx(0.55, rel=1e-3)


def test_validation():
    with pytest.raises(SpecError) as err:
        JugglingModel(precompression=30.0)
    assert err.value.parameter == "precompression" and "22" in str(err.value)
    with pytest.raises(SpecError):
        JugglingModel(damping=-1.0)
    with pytest.raises(SpecError) as err:
        get_ball("tennis")
    assert "shot-1kg" in err.value.feasible
    with pytest.raises(SpecError):
        Ball("b", 1.0, 1.5)
    with pytest.raises(SpecError):
        bounce(JugglingModel(), -20.0)
    with pytest.raises(SpecError):
        jm.read_calibration_csv("p,h\n1,2\n")
    assert jm.read_calibration_csv("apex_mm,precompression_mm\n40,10\n").tolist() == [[10.0, 40.0]]
