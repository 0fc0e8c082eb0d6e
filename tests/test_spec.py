"""The spec model: defaults, reading B, validation messages and derived geometry."""

from __future__ import annotations

import math

import pytest

from rebo_fold.errors import SpecError
from rebo_fold.pattern.geometry import side_drop, theta_exact, theta_paper
from rebo_fold.pattern.spec import ReboSpec, ThetaRule


def test_defaults_are_the_juggler_outer_layer():
    s = ReboSpec()
    assert (s.n_sides, s.n_layers, s.layer_height, s.cone_angle, s.base_side, s.tuck) == (6, 8, 10, 45, 20, 5)
    assert s.theta_rule is ThetaRule.EXACT and s.thickness == 0.2


def test_from_paper_uses_reading_b():
    s = ReboSpec.from_paper(20, 6, cone_angle=30)
    assert s.base_side == 20 and s.tuck == 6


@pytest.mark.parametrize("beta,drop", [(15, 21.5), (25, 12.4), (45, 5.8)])
def test_side_drop_matches_spec_md(beta, drop):
    # side drop dz tan(pi/n) cot(beta): 21.5 mm at 15, 12.4 at 25, 5.8 at 45 deg for n = 6, dz = 10 (to 0.05 mm)
    assert side_drop(6, 10, math.radians(beta)) == pytest.approx(drop, abs=0.05)


def test_theta_rules_and_alpha():
    s = ReboSpec(cone_angle=35)
    g = s.geometry
    assert g.theta == pytest.approx(2 * math.atan(math.tan(math.pi / 6) * math.cos(math.radians(35))))
    assert g.alpha == pytest.approx((math.pi - g.theta) / 2)
    assert g.h == pytest.approx(10 / math.sin(math.radians(35)))
    p = s.replace(theta_rule="paper").geometry
    assert p.theta == pytest.approx(2 * math.pi * math.cos(math.radians(35)) / 6)
    # the exact theta is never smaller than the paper's (atan is concave)
    for beta in range(5, 90, 5):
        b = math.radians(beta)
        assert theta_exact(6, b) >= theta_paper(6, b) - 1e-12


def test_exact_small_side_is_base_minus_drop():
    s = ReboSpec(cone_angle=25, base_side=19, tuck=0)
    assert s.geometry.small_side == pytest.approx(19 - side_drop(6, 10, math.radians(25)))
    assert s.geometry.rest_length == 80


def test_infeasible_specimen_is_refused_with_a_feasible_hint():
    with pytest.raises(SpecError) as err:
        ReboSpec.from_paper(20, 6, cone_angle=15)
    msg = str(err.value)
    assert msg.startswith("cone_angle:") and "smaller polygon side" in msg and "try cone_angle >=" in msg
    hint = float(msg.split("try cone_angle >= ")[1].split(",")[0])
    ReboSpec.from_paper(20, 6, cone_angle=hint)          # the suggested value folds
    with pytest.raises(SpecError):
        ReboSpec.from_paper(20, 6, cone_angle=hint - 0.2)


@pytest.mark.parametrize("kwargs,param", [
    ({"cone_angle": 0}, "cone_angle"), ({"cone_angle": 90}, "cone_angle"), ({"cone_angle": -5}, "cone_angle"),
    ({"cone_angle": float("nan")}, "cone_angle"), ({"base_side": float("inf")}, "base_side"),
    ({"n_sides": 2}, "n_sides"), ({"n_sides": 6.5}, "n_sides"), ({"n_sides": True}, "n_sides"),
    ({"n_layers": 0}, "n_layers"), ({"layer_height": 1e6}, "layer_height"), ({"base_side": 0.01}, "base_side"),
    ({"tuck": -1}, "tuck"), ({"tuck": 25}, "tuck"), ({"thickness": 0}, "thickness"),
    ({"glue_tab": 0}, "glue_tab"), ({"glue_tab": 40}, "glue_tab"), ({"theta_rule": "round"}, "theta_rule"),
    ({"base_side": "20"}, "base_side"),
])
def test_bad_values_name_their_parameter(kwargs, param):
    with pytest.raises(SpecError) as err:
        ReboSpec(**kwargs)
    assert err.value.parameter == param
    assert "\n" not in str(err.value)


def test_buckling_warning_above_45():
    assert ReboSpec(cone_angle=45).warnings() == []
    assert "buckling" in ReboSpec(cone_angle=50).warnings()[0]


def test_from_dict_accepts_paper_aliases_and_rejects_unknown_keys():
    s = ReboSpec.from_dict({"a_o": 20, "b_o": 6, "beta": 30})
    assert (s.base_side, s.tuck, s.cone_angle) == (20, 6, 30)
    with pytest.raises(SpecError) as err:
        ReboSpec.from_dict({"cone": 30})
    assert err.value.parameter == "cone"
