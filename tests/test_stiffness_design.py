"""Inverse design: singles and nested pairs for a target stiffness, limits and unreachable targets."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.pattern.double import DoubleSpec, clearance, required_clearance
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import PAPER_LAW, DesignLimits, TargetOutOfReach, design, predict, sweep
from rebo_fold.stiffness.design import FIT_ALLOWANCE, solve_beta

TRUTH = json.loads((Path(__file__).parent / "data" / "paper_stiffness.json").read_text())


@pytest.fixture(scope="module")
def juggler_designs():
    return design(TRUTH["juggler"]["stiffness"])


def test_juggler_target_gives_a_45_25_style_pair_among_the_top(juggler_designs):
    top = juggler_designs.designs[:5]
    assert all(d.kind == "double" for d in top)          # no single reaches 1035 N/m
    j = TRUTH["juggler"]
    style = [d for d in top if abs(d.cone_angles[0] - j["outer"]["cone_angle"]) <= 1
             and abs(d.cone_angles[1] - j["inner"]["cone_angle"]) <= 1]
    assert style, [d.cone_angles for d in top]
    # ... and it is the paper's own inner layer: tuck 0, base side 19 mm
    assert style[0].spec.inner.tuck == 0 and style[0].spec.inner.base_side == pytest.approx(19.0)


def test_every_answer_reaches_the_target_and_nests(juggler_designs):
    for d in juggler_designs.designs:
        assert abs(d.error) <= juggler_designs.tolerance
        assert d.stiffness == pytest.approx(predict(d.spec).stiffness)
        assert isinstance(d.spec, DoubleSpec)
        o, i = d.spec.outer, d.spec.inner
        assert clearance(o, i) >= required_clearance(o, i) + FIT_ALLOWANCE - 1e-9
        assert d.clearance == pytest.approx(clearance(o, i))
        assert d.buckling_margin == pytest.approx(45 - max(d.cone_angles))
        assert d.usable_stroke > 0 and d.stored_energy == pytest.approx(0.5 * d.stiffness
                                                                         * (d.usable_stroke / 1000) ** 2)


def test_ranking_is_error_in_whole_percent_then_buckling_margin(juggler_designs):
    keys = [(int(abs(d.error) * 100), -d.buckling_margin) for d in juggler_designs.designs]
    assert keys == sorted(keys)
    angles = [d.cone_angles for d in juggler_designs.designs]
    for i, a in enumerate(angles):          # near-duplicates are merged
        for b in angles[i + 1:]:
            assert max(abs(x - y) for x, y in zip(a, b)) >= 0.5


def test_a_single_layer_when_one_can():
    res = design(500.0)
    best = res.best
    assert best.kind == "single" and best.stiffness == pytest.approx(500.0, rel=1e-4)  # angle rounded to 0.01 deg
    assert best.cone_angles[0] == pytest.approx((500 + 43.7143) / 16.0571, abs=0.01)
    assert best.flags == () and best.clearance is None


def test_singles_rank_before_pairs_when_both_reach():
    # 693 N/m within 3 %: the 45 deg single (679) and the softest nesting pair (708) both reach
    kinds = [d.kind for d in design(693.0, tolerance=0.03).designs]
    assert "single" in kinds and "double" in kinds
    assert kinds == sorted(kinds, key=lambda k: k != "single")


@pytest.mark.parametrize("target", [5000.0, 100.0])
def test_unreachable_targets_are_refused_with_the_nearest_values(target):
    with pytest.raises(TargetOutOfReach) as exc:
        design(target)
    err = exc.value
    assert err.parameter == "stiffness" and "out of reach" in str(err)
    lo = min(v[0] for v in err.reachable.values() if v)
    hi = max(v[1] for v in err.reachable.values() if v)
    assert lo == pytest.approx(predict(ReboSpec(cone_angle=16.42, base_side=20, tuck=6)).stiffness, rel=0.01)
    nearest = hi if target > hi else lo
    assert f"--stiffness {nearest:.0f}"[:-1] in err.feasible      # within rounding of the nearest end
    assert err.nearest and abs(err.nearest[0].stiffness - nearest) < 2.0


def test_the_hinted_values_on_both_sides_of_a_gap_are_reachable():
    # between the stiffest single (45 deg) and the softest pair that nests lies a small gap
    with pytest.raises(TargetOutOfReach) as exc:
        design(687.0, tolerance=0.005)
    hints = [float(x) for x in re.findall(r"--stiffness (\d+)", exc.value.feasible)]
    assert len(hints) == 2 and hints[0] < 687.0 < hints[1]
    for hint in hints:
        assert abs(design(hint, tolerance=0.005).best.error) <= 0.005


def test_single_only_cannot_reach_a_pair_target():
    with pytest.raises(TargetOutOfReach):
        design(1000.0, limits=DesignLimits(kinds=("single",)))


def test_limits_restrict_the_answers():
    res = design(900.0, limits=DesignLimits(max_cone_angle=42.0))
    assert all(max(d.cone_angles) <= 42.0 + 1e-9 for d in res.designs)
    with pytest.raises(SpecError) as exc:
        design(900.0, limits=DesignLimits(max_cone_angle=50.0))
    assert exc.value.parameter == "max_cone_angle" and exc.value.feasible == "max_cone_angle = 45"
    with pytest.raises(SpecError) as exc:
        design(900.0, limits=DesignLimits(max_diameter=30.0))
    assert exc.value.parameter == "max_diameter" and "43.4" in exc.value.feasible
    with pytest.raises(SpecError) as exc:
        design(900.0, limits=DesignLimits(min_stroke=70.0))
    assert exc.value.parameter == "stroke" and "layers >= 10" in exc.value.feasible
    with pytest.raises(SpecError) as exc:
        design(900.0, limits=DesignLimits(thickness=0.3))
    assert exc.value.parameter == "thickness"


def test_more_layers_lower_the_reachable_stiffness():
    res = design(150.0, limits=DesignLimits(n_layers=16))     # out of reach with 8 layers
    assert res.best.spec.n_layers == 16 and res.best.stiffness == pytest.approx(150.0, rel=0.02)


@pytest.mark.parametrize("bad", [0.0, -5.0, float("nan"), float("inf")])
def test_bad_targets_are_refused(bad):
    with pytest.raises(SpecError) as exc:
        design(bad)
    assert exc.value.parameter == "stiffness"


def test_solve_beta_inverts_the_law_and_marks_out_of_range():
    targets = np.array([300.0, 600.0, 5000.0])
    beta = solve_beta(PAPER_LAW, targets, {}, 15.0, 45.0)
    assert beta[:2] == pytest.approx([PAPER_LAW.beta_for(t) for t in targets[:2]], abs=1e-9)
    assert np.isnan(beta[2])


def test_vectorised_sweep_agrees_with_scalar_prediction():
    rng = np.random.default_rng(1)
    n = 300
    params = {"cone_angle": rng.uniform(10, 50, n), "n_sides": np.full(n, 6), "n_layers": rng.integers(3, 20, n),
              "layer_height": rng.uniform(8.5, 11.5, n), "base_side": rng.uniform(17, 23, n),
              "tuck": rng.uniform(0, 9, n), "thickness": rng.uniform(0.17, 0.23, n)}
    out = sweep(params)
    for i in range(n):
        kw = {k: (int(v[i]) if k in ("n_sides", "n_layers") else float(v[i])) for k, v in params.items()}
        try:
            spec = ReboSpec(**kw)
        except SpecError:
            assert not out["foldable"][i] and np.isnan(out["stiffness"][i])
            continue
        assert out["foldable"][i]
        try:
            k = predict(spec).stiffness
        except SpecError:
            assert np.isnan(out["stiffness"][i])
        else:
            assert out["stiffness"][i] == pytest.approx(k)
