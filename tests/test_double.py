"""Concentric double layers: the juggler pair nests under reading B, not under A."""

from __future__ import annotations

import math

import pytest

from rebo_fold.errors import SpecError
from rebo_fold.pattern.double import DoubleSpec, clearance, clearance_profile, nesting_fixes
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec


def test_juggler_nests_with_the_expected_clearance():
    d = preset("juggler")
    # the layer boundaries bind: apothem difference of 20 and 19 mm hexagons, (20 - 19) cos 30 deg
    assert d.clearance == pytest.approx(math.cos(math.pi / 6), abs=1e-9)
    prof = clearance_profile(d.outer, d.inner)
    assert prof["waist"] > prof["boundary"] > d.required_clearance == pytest.approx(0.4)


def test_reading_a_cannot_nest():
    # reading A: larger side = a - b, so outer 20 - 5 = 15 mm around inner 19 - 0 = 19 mm
    outer = ReboSpec(cone_angle=45, base_side=15, tuck=0)
    inner = ReboSpec(cone_angle=25, base_side=19, tuck=0)
    assert clearance(outer, inner) < 0
    with pytest.raises(SpecError) as err:
        DoubleSpec(outer, inner)
    assert "does not nest" in str(err.value) and "outer base_side >=" in str(err.value)


def test_nesting_fixes_are_the_smallest_changes():
    outer = ReboSpec(cone_angle=45, base_side=19.5, tuck=5)
    inner = ReboSpec(cone_angle=25, base_side=19, tuck=2)
    fixes = {(f.layer, f.parameter): f.value for f in nesting_fixes(outer, inner)}
    assert set(fixes) == {("outer", "base_side"), ("inner", "base_side"), ("inner", "tuck")}
    DoubleSpec(outer.replace(base_side=fixes["outer", "base_side"]), inner)
    DoubleSpec(outer, inner.replace(base_side=fixes["inner", "base_side"]))
    DoubleSpec(outer, inner.replace(tuck=fixes["inner", "tuck"]))
    with pytest.raises(SpecError):
        DoubleSpec(outer.replace(base_side=fixes["outer", "base_side"] - 0.05), inner)
    with pytest.raises(SpecError):
        DoubleSpec(outer, inner.replace(base_side=fixes["inner", "base_side"] + 0.05))


def test_layers_must_share_height_count_and_sides():
    with pytest.raises(SpecError) as err:
        DoubleSpec(ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0, n_layers=6))
    assert err.value.parameter == "inner.n_layers"


def test_inner_fins_count_against_the_clearance():
    outer = ReboSpec()
    no_fin = clearance(outer, ReboSpec(cone_angle=25, base_side=19, tuck=0))
    fin = clearance(outer, ReboSpec(cone_angle=25, base_side=19, tuck=1))
    assert fin < no_fin
