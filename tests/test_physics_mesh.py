"""Physics model, mesh and global system: conformity, seam, symmetry, rigid modes, series rule."""

from __future__ import annotations

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.fe.linear import linear_stiffness
from rebo_fold.pattern.layout import CLASSES
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.layer.assemble import Rig, System
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.sheets.sheet import Sheet

SHEET = Sheet(E_MPa=3000.0, nu=0.3, thickness=0.2, crease_width=1.0, crease_factor=0.1)


@pytest.mark.parametrize("tuck", [6.0, 0.0])
def test_mesh_pairs_every_crease_of_the_pattern_and_nothing_else(tuck):
    m = build_mesh(ReboSpec(cone_angle=30, tuck=tuck, n_layers=2), 3)
    assert np.abs(m.xyz[m.pair_a] - m.xyz[m.pair_b]).max() < 1e-9          # pairs are coincident
    assert not np.any(m.pair_a == m.pair_b)
    pat = m.folded.pattern
    lengths = pat.edge_lengths(m.folded.coords3d)
    for ci in set(pat.edges_class.tolist()) - {CLASSES.index("outline")}:
        assert m.pair_length[m.pair_class == ci].sum() == pytest.approx(lengths[pat.edges_class == ci].sum(),
                                                                        rel=1e-12), CLASSES[ci]
    p = m.xyz[m.tri]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    assert area.min() > 1e-6                                                # no degenerate triangle
    # the mesh covers the sheet: total element area = flat sheet area (the tab counted once)
    assert area.sum() == pytest.approx(m.folded.sheet_area, rel=1e-9)
    # every pattern vertex has a node at its folded position
    assert np.abs(m.xyz[m.vertex_node] - m.folded.coords3d).max() < 1e-9


def test_glue_tab_shares_the_nodes_of_the_panel_it_is_glued_under():
    m = build_mesh(ReboSpec(cone_angle=35, n_layers=1), 3)
    tab_nodes = np.unique(m.tri[m.tri_kind == 2])
    assert set(m.node_face[tab_nodes].tolist()) <= {0, 2 * 6 + 1}       # panel 0 of both half-layers


def test_level_is_validated():
    with pytest.raises(SpecError, match="level"):
        build_mesh(ReboSpec(), 0)
    with pytest.raises(SpecError, match="level"):
        build_mesh(ReboSpec(), 2.5)


def test_free_structure_has_exactly_six_zero_energy_modes_and_a_symmetric_matrix():
    m = build_mesh(ReboSpec(cone_angle=45, n_layers=1, tuck=4), 1)
    K = System(m, SHEET).full_stiffness().toarray()
    assert np.abs(K - K.T).max() <= 1e-10 * np.abs(K).max()
    ev = np.linalg.eigvalsh(K)
    scale = ev[-1]
    assert np.sum(np.abs(ev) < 1e-10 * scale) == 6          # rigid body modes only: no spurious mechanism
    assert ev[6] > 1e-9 * scale


def test_energy_equals_half_K_delta_squared():
    s = System(build_mesh(ReboSpec(cone_angle=35, n_layers=2), 2), SHEET)
    lin = linear_stiffness(s)
    e = s.energy_split(lin.u_red)
    assert 2 * (e["stretching"] + e["bending"] + e["creases"]) * 1000 == pytest.approx(lin.stiffness, rel=1e-9)


def _sector_reactions(spec, seam):
    m = build_mesh(spec, 2, seam=seam)
    s = System(m, SHEET)
    lin = linear_stiffness(s)
    K = s.full_stiffness()
    f = (K @ (s.T @ lin.u_red)).reshape(-1, 6)
    top = m.ring(2 * spec.n_layers)
    _, number = m.folded.face_kinds()          # panel k and the fin at corner k make sector k
    return np.bincount(number[m.node_face[top]], weights=f[top, 2], minlength=spec.n_sides)


def test_n_fold_symmetry_without_the_seam_and_a_small_seam_effect():
    spec = ReboSpec(cone_angle=35, n_layers=2)
    r = _sector_reactions(spec, seam=False)
    assert np.ptp(r) <= 1e-8 * np.abs(r).mean()             # every side carries the same load
    with_seam = _sector_reactions(spec, seam=True)
    assert np.ptp(with_seam) > 1e-4 * np.abs(with_seam).mean()   # the glued seam breaks it ...
    assert with_seam.sum() == pytest.approx(r.sum(), rel=0.15)  # ... but changes K by a little


def test_twice_the_layers_is_half_the_stiffness_within_the_end_effect():
    # layers act in series: the compliance 1/K grows by the same amount per added layer, and
    # the clamped end layers are stiffer than the middle ones by a fixed amount (an end effect
    # worth about one layer's compliance), so K(n) / K(2n) tends to 2 from above.
    k = {n: linear_stiffness(System(build_mesh(ReboSpec(cone_angle=35, n_layers=n), 2), SHEET)).stiffness
         for n in (4, 8, 16)}
    per_layer_4_8 = (1 / k[8] - 1 / k[4]) / 4
    per_layer_8_16 = (1 / k[16] - 1 / k[8]) / 8
    assert per_layer_8_16 == pytest.approx(per_layer_4_8, rel=0.01)          # series: affine in n
    assert k[8] / k[16] == pytest.approx(2.0, rel=0.12)                         # stated end-effect tolerance
    assert 2.0 < k[8] / k[16] < k[4] / k[8]                                      # and it fades with n


def test_twist_free_and_pinned_ends_are_softer_and_stated():
    spec = ReboSpec(cone_angle=35, n_layers=2)
    m = build_mesh(spec, 2)
    held = linear_stiffness(System(m, SHEET)).stiffness
    free = linear_stiffness(System(m, SHEET, Rig(twist="free")))
    pinned = linear_stiffness(System(m, SHEET, Rig(ends="pinned"))).stiffness
    assert free.stiffness <= held * (1 + 1e-9) and pinned < held
    # the pattern is chiral, but its twist-stroke coupling is negligible: freeing the twist changes K < 0.1 %
    assert free.stiffness == pytest.approx(held, rel=1e-3) and abs(free.twist_per_mm) < 1e-4
    assert "twist free" in Rig(twist="free").describe()
    with pytest.raises(SpecError, match="twist"):
        Rig(twist="loose")
