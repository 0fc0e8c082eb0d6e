"""Forward/inverse kinematics of the juggler (the paper's published map)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from rebo_fold.assembly import kinematics as kin
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.errors import SpecError

PARAMS = [JugglerParams(), JugglerParams(d=50.0, l_max=100.0, l_min=70.0, pulley_radius=6.0),
          JugglerParams(d=20.0, l_max=88.0, l_min=80.0)]


def _random_lengths(params, n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(params.l_min, params.l_max, size=(n, 3))


@pytest.mark.parametrize("params", PARAMS)
def test_round_trip_lengths_and_points(params):
    lengths = _random_lengths(params, 2000)
    points = kin.lengths_to_position(params, lengths)
    assert np.max(np.abs(kin.position_to_lengths(params, points) - lengths)) < 1e-9
    again = kin.lengths_to_position(params, kin.position_to_lengths(params, points))
    assert np.max(np.linalg.norm(again - points, axis=-1)) < 1e-9


@pytest.mark.parametrize("params", PARAMS)
def test_round_trip_motor_angles(params):
    points = kin.lengths_to_position(params, _random_lengths(params, 500, seed=1))
    angles = kin.inverse(params, points)
    lo, hi = params.motor_angle_range
    assert np.all(angles >= lo - 1e-9) and np.all(angles <= hi + 1e-9)
    assert np.max(np.linalg.norm(kin.forward(params, angles) - points, axis=-1)) < 1e-9


def test_motor_map_is_the_papers():
    p = JugglerParams(pulley_radius=10.0)
    # l_i = l_0 + r_p·θ with l_0 = l_max: zero angle at rest, −22/10 rad at l_min
    assert kin.lengths_to_motor_angles(p, [88.0, 77.0, 66.0]) == pytest.approx(
        [0.0, np.degrees(-1.1), np.degrees(-2.2)])
    assert kin.motor_angles_to_lengths(p, [0.0, -90.0, 0.0]) == pytest.approx([88.0, 88.0 - 10 * np.pi / 2, 88.0])


def test_forward_matches_published_formula_at_one_point():
    p = JugglerParams(d=35.0)
    l1, l2, l3 = 70.0, 80.0, 85.0
    r = (l1 + l2 + l3) / 3
    ct = (-2 * l1 + l2 + l3) / (6 * 35.0)
    cp = (-l2 + l3) / (2 * np.sqrt(3) * 35.0)
    expected = [r * ct, r * cp, r * np.sqrt(1 - ct ** 2 - cp ** 2)]
    assert kin.lengths_to_position(p, [l1, l2, l3]) == pytest.approx(expected, abs=1e-12)
    r_out, u, v = kin.tilt_cosines(p, [l1, l2, l3])
    assert (r_out, u, v) == pytest.approx((r, ct, cp))


def test_equal_lengths_sit_on_the_axis_and_legs_are_where_documented():
    p = JugglerParams()
    assert kin.lengths_to_position(p, [77.0, 77.0, 77.0]) == pytest.approx([0.0, 0.0, 77.0], abs=1e-12)
    # Lengthening leg i moves p_c away from that leg (leg 1 at 0°, leg 2 at 120°, leg 3 at 240°).
    for leg, angle in enumerate((0.0, 120.0, 240.0)):
        l = np.full(3, 77.0)
        l[leg] = 85.0
        x, y, _ = kin.lengths_to_position(p, l)
        direction = np.array([np.cos(np.radians(angle)), np.sin(np.radians(angle))])
        assert np.dot([x, y], direction) < -1.0
        assert abs(direction[0] * y - direction[1] * x) < 1e-9


def test_cyclic_leg_permutation_rotates_by_120_degrees():
    p = JugglerParams()
    l = _random_lengths(p, 300, seed=2)
    base = kin.lengths_to_position(p, l)
    shifted = kin.lengths_to_position(p, l[:, [2, 0, 1]])
    assert np.max(np.abs(shifted - kin.rotate_z(base, 120.0))) < 1e-12
    mirrored = kin.lengths_to_position(p, l[:, [0, 2, 1]])
    assert np.max(np.abs(mirrored - base * [1, -1, 1])) < 1e-12


def test_vectorised_shapes():
    p = JugglerParams()
    l = _random_lengths(p, 60).reshape(4, 5, 3, 3)[..., 0, :]
    pts = kin.lengths_to_position(p, l)
    assert pts.shape == (4, 5, 3)
    assert kin.position_to_lengths(p, pts).shape == (4, 5, 3)
    assert kin.jacobian(p, l).shape == (4, 5, 3, 3)


def test_jacobian_matches_finite_differences_and_closed_form_determinant():
    p = JugglerParams()
    l = _random_lengths(p, 20, seed=3)
    jac = kin.jacobian(p, l)
    h = 1e-6
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        fd = (kin.lengths_to_position(p, l + e, check=False) - kin.lengths_to_position(p, l - e, check=False)) / (2 * h)
        assert np.max(np.abs(fd - jac[..., k])) < 1e-7
    assert np.allclose(np.linalg.det(jac), kin.jacobian_determinant(p, l), rtol=1e-12)
    assert np.all(kin.jacobian_determinant(p, l) > 0)


def test_unreachable_target_names_limit_and_a_reachable_point():
    p = JugglerParams()
    with pytest.raises(SpecError) as err:
        kin.position_to_lengths(p, [30.0, 0.0, 77.0])
    assert err.value.parameter == "target"
    assert "l_min = 66" in str(err.value)
    near = [float(v) for v in re.findall(r"-?\d+\.?\d*", err.value.feasible)[:3]]
    assert kin.reachable(p, near)
    with pytest.raises(SpecError, match="l_max = 88"):
        kin.inverse(p, [0.0, 0.0, 95.0])
    with pytest.raises(SpecError, match=r"z = .* must be > 0"):
        kin.position_to_lengths(p, [1.0, 1.0, -3.0])


def test_forward_refuses_lengths_outside_limits_unless_asked():
    p = JugglerParams()
    with pytest.raises(SpecError, match="l2 = 60 mm is below l_min = 66"):
        kin.lengths_to_position(p, [70.0, 60.0, 70.0])
    assert kin.lengths_to_position(p, [70.0, 60.0, 70.0], check=False)[2] > 0
    with pytest.raises(SpecError, match="arccos domain"):
        kin.lengths_to_position(p, [10.0, 200.0, 200.0], check=False)


def test_reachable_mask():
    p = JugglerParams()
    mask = kin.reachable(p, [[0, 0, 77], [0, 0, 90], [30, 0, 77], [0, 0, -5]])
    assert mask.tolist() == [True, False, False, False]


def test_params_validation_and_torque_limit():
    with pytest.raises(SpecError) as err:
        JugglerParams(l_min=90.0)
    assert err.value.parameter == "l_min"
    with pytest.raises(SpecError) as err:
        JugglerParams(d=5.0)
    d_ok = float(re.findall(r"\d+\.?\d*", err.value.feasible)[0])
    assert JugglerParams(d=d_ok).max_tilt_cos2() < 1
    with pytest.raises(SpecError):
        JugglerParams(pulley_radius=0.0)
    p = JugglerParams.from_torque_limit(0.2277, pulley_radius=10.0, spring_stiffness=1035.0)
    assert p.l_min == pytest.approx(66.0, abs=1e-9)
    assert JugglerParams().torque_limit == pytest.approx(0.2277)
    assert JugglerParams.from_torque_limit(0.1).l_min > 66.0       # weaker motor, shorter stroke
    with pytest.raises(SpecError):
        JugglerParams.from_torque_limit(5.0)
    with pytest.raises(Exception):
        JugglerParams().d = 3.0     # frozen


def test_torque_limit_with_short_springs():
    # l_max below the default l_min must not trip the default while l_min is being derived
    p = JugglerParams.from_torque_limit(0.05, l_max=60.0, d=40.0)
    assert p.l_min == pytest.approx(60.0 - 0.05 / 0.01 / 1035.0 * 1e3)
    assert p.torque_limit == pytest.approx(0.05)
