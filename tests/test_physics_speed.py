"""Speed without a different answer: the condensed, chained layers give the direct sparse solve's K,
energy split and twist to round-off, for every rig and any layer count."""

from __future__ import annotations

import pytest

from rebo_fold.fe.linear import linear_stiffness
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.layer.assemble import Rig, System
from rebo_fold.stiffness.physics.layer.condense import Layer, condensed_stiffness
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.layer.solve import _solve_level, layer_stiffness
from rebo_fold.stiffness.physics.sheets.sheet import Sheet

SHEET = Sheet(E_MPa=3000.0, nu=0.3, thickness=0.2, crease_width=1.0, crease_factor=0.1)
ROUND_OFF = 1e-9


@pytest.mark.parametrize("rig", [Rig(), Rig(twist="free"), Rig(ends="pinned"), Rig(ends="pinned", twist="free")],
                         ids=lambda r: f"{r.twist}-{r.ends}")
def test_condensed_layers_are_the_direct_solve(rig):
    spec = ReboSpec(cone_angle=40.0, tuck=4.0, n_layers=3)          # odd: the doubling's uneven branch
    system = System(build_mesh(spec, 2), SHEET, rig)
    direct = linear_stiffness(system)
    energy = system.energy_split(direct.u_red)
    fast = condensed_stiffness(spec, 2, SHEET, rig)
    assert fast.stiffness == pytest.approx(direct.stiffness, rel=ROUND_OFF)
    assert fast.dofs == direct.dofs and fast.nodes == system.mesh.n_nodes
    assert set(fast.energy) == set(energy)
    for key, value in energy.items():
        assert fast.energy[key] == pytest.approx(value, rel=1e-7, abs=ROUND_OFF * energy["creases"]), key
    assert fast.twist_per_mm == pytest.approx(direct.twist_per_mm, rel=1e-6, abs=1e-14)


@pytest.mark.parametrize("n_layers", [2, 4, 7])
def test_one_condensed_layer_serves_every_layer_count(n_layers):
    spec = ReboSpec(cone_angle=30.0, tuck=0.0, base_side=19.0, n_layers=n_layers)   # tuck 0: merged fin nodes
    layer = Layer(spec, 1, SHEET)
    k = condensed_stiffness(spec, 1, SHEET, layer=layer).stiffness
    assert k == pytest.approx(linear_stiffness(System(build_mesh(spec, 1), SHEET)).stiffness, rel=ROUND_OFF)


def test_the_model_uses_the_condensed_solve_and_says_so():
    spec = ReboSpec(cone_angle=35.0, tuck=6.0, n_layers=2)
    r = layer_stiffness(spec, SHEET, level=2)
    assert "one layer condensed" in r.discretisation()["solver"]
    _solve_level.cache_clear()
    assert r.stiffness == pytest.approx(linear_stiffness(System(build_mesh(spec, 2), SHEET)).stiffness,
                                        rel=ROUND_OFF)
