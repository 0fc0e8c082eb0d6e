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
    # the layer boundaries bind: apothem difference of 20 and 19 mm hexagons, (20 - 19) cos 30 deg,
    # horizontally; normal to the outer's 45 deg faces that is sin 45 deg of it
    prof = clearance_profile(d.outer, d.inner)
    assert prof["boundary"] == pytest.approx(math.cos(math.pi / 6), abs=1e-9) and prof["waist"] > prof["boundary"]
    assert d.clearance == pytest.approx(math.cos(math.pi / 6) * math.sin(math.pi / 4), abs=1e-9)
    assert d.clearance > d.required_clearance == pytest.approx(0.4)


def test_clearance_is_a_lower_bound_on_the_3d_gap():
    # brute force: distance from the inner sheet's key points to a dense sampling of the outer faces
    import numpy as np

    from rebo_fold.pattern.layout import build_pattern

    for outer, inner in [(ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0)),
                         (ReboSpec(cone_angle=30, tuck=0), ReboSpec(cone_angle=30, base_side=14.5, tuck=0))]:
        po, pi = build_pattern(outer.replace(n_layers=2)), build_pattern(inner.replace(n_layers=2))
        xo, xi = po.rest_coords(), pi.rest_coords()
        pts = []
        for f in po.faces_vertices:                  # sample every outer face finely
            p = xo[list(f)]
            u, v = np.meshgrid(np.linspace(0, 1, 25), np.linspace(0, 1, 25))
            if len(f) == 4:
                q = ((1 - u) * (1 - v))[..., None] * p[0] + (u * (1 - v))[..., None] * p[1] \
                    + (u * v)[..., None] * p[2] + ((1 - u) * v)[..., None] * p[3]
                pts.append(q.reshape(-1, 3))
        cloud = np.vstack(pts)
        near = min(np.linalg.norm(cloud - x, axis=1).min() for x in xi)
        assert near >= clearance(outer, inner) - 1e-9


def test_reading_a_cannot_nest():
    # reading A: larger side = a - b, so outer 20 - 5 = 15 mm around inner 19 - 0 = 19 mm
    outer = ReboSpec(cone_angle=45, base_side=15, tuck=0)
    inner = ReboSpec(cone_angle=25, base_side=19, tuck=0)
    assert clearance(outer, inner) < 0
    with pytest.raises(SpecError) as err:
        DoubleSpec(outer, inner)
    assert "does not nest" in str(err.value) and "outer base_side >=" in str(err.value)


def test_nesting_fixes_are_the_smallest_changes():
    outer = ReboSpec(cone_angle=45, base_side=20, tuck=5)
    inner = ReboSpec(cone_angle=25, base_side=19, tuck=1)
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
