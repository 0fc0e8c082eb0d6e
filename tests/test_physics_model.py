"""The physics model as a StiffnessModel: calibration, predictions where the law refuses, design,
force-stroke, the compressed state, and the convergence study."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.fold3d import fold
from rebo_fold.pattern.double import DoubleSpec, clearance, required_clearance
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import PAPER_LAW, design, force_stroke, predict
from rebo_fold.stiffness.physics.layer.solve import layer_stiffness
from rebo_fold.stiffness.physics.layer.stroke import compressed_state, physics_force_stroke
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets import calibration

MODEL = PhysicsModel()
CONVERGENCE_TOL = 0.03


def test_the_calibration_file_is_versioned_two_constants_and_reproducible():
    fit = calibration.load_fit()
    d = fit.to_dict()
    assert d["version"] == calibration.VERSION == 1
    assert set(d["fitted"]) == {"crease_width_mm", "crease_factor"}          # at most two constants
    assert len(d["law_points"]) == len(calibration.BETAS)
    # the stored model value is what the model computes now (same sheet, same discretisation)
    b, law_k, model_k = fit.points[3]
    assert layer_stiffness(calibration.specimen(b), fit.sheet, level=fit.level).stiffness == pytest.approx(
        model_k, rel=1e-6)
    assert law_k == pytest.approx(float(calibration.law(b)))
    # residuals are reported, not hidden: the rms is what the points say
    res = np.array([m - k for _, k, m in fit.points])
    assert fit.rms == pytest.approx(float(np.sqrt(np.mean(res ** 2))), rel=1e-9)


def test_the_model_answers_where_the_law_refuses_8_sides_30mm_03mm():
    spec = ReboSpec(n_sides=8, base_side=30.0, tuck=9.0, thickness=0.3, cone_angle=35.0)
    with pytest.raises(SpecError):
        predict(spec, PAPER_LAW)
    p = predict(spec, MODEL)
    assert math.isfinite(p.stiffness) and p.stiffness > 0
    assert any("thickness" in f for f in p.flags)                      # another thickness than the sheet's
    assert any(n.startswith("discretisation: richardson") for n in p.notes)
    assert any(n.startswith("rig:") and "twist held" in n for n in p.notes)
    assert p.model.startswith("physics shell model")


def nesting_35_in_45() -> DoubleSpec:
    outer = ReboSpec(cone_angle=45.0, base_side=20.0, tuck=5.0)
    def nests(a: float) -> bool:
        inner = ReboSpec(cone_angle=35.0, base_side=a, tuck=0.0)
        return clearance(outer, inner) >= required_clearance(outer, inner) + 0.2     # the designer's fit allowance

    a = 16.0
    while nests(round(a + 0.1, 1)):
        a = round(a + 0.1, 1)
    return DoubleSpec(outer=outer, inner=ReboSpec(cone_angle=35.0, base_side=a, tuck=0.0))


def test_a_nesting_35_plus_45_pair_is_predicted_as_the_sum_of_its_layers():
    pair = nesting_35_in_45()
    fold(pair)                                                         # it nests in 3D too
    with pytest.raises(SpecError):
        predict(pair, PAPER_LAW)                                       # the inner size is outside the law's band
    p = predict(pair, MODEL)
    layers = dict(p.layers)
    assert layers["outer"] == pytest.approx(MODEL.solve(pair.outer).stiffness)
    assert p.stiffness == pytest.approx(layers["outer"] + layers["inner"], rel=1e-12)


def test_design_3000_returns_buildable_springs_confirmed_by_the_full_model():
    result = design(3000.0, model=MODEL)
    assert result.designs and "surrogate" in result.model
    for d in result.designs:
        assert abs(d.error) <= result.tolerance
        assert "confirmed by the shell model" in d.origin
        assert d.stiffness == pytest.approx(MODEL.__class__(sheet=_sheet_of(d)).solve(d.spec).stiffness, rel=1e-9)
        fold(d.spec)                                                    # it folds
        assert 4 <= d.spec.n_sides <= 12


def _sheet_of(d):
    from rebo_fold.stiffness.physics.sheets.presets import PRESETS, resolve_sheet

    name = d.flags[0].split()[1]
    assert name in PRESETS
    return resolve_sheet(name)


def test_force_stroke_keeps_the_curve_interface_and_says_where_each_part_comes_from():
    spec = ReboSpec(cone_angle=35.0, tuck=6.0)
    c = force_stroke(spec, MODEL)
    pc = physics_force_stroke(spec, MODEL)
    assert c.stiffness == pytest.approx(pc.stiffness) == pytest.approx(predict(spec, MODEL).stiffness)
    for attr in ("rest_length", "stack_height", "usable_stroke", "solid_stroke"):
        assert getattr(pc, attr) == pytest.approx(getattr(c, attr))
    assert float(pc.force(10.0)) == pytest.approx(pc.stiffness * 0.01)
    d = pc.to_dict()
    assert d["model"].startswith("physics") and d["discretisation"][0]["method"].startswith("richardson")
    assert any("not a contact solve" in s for s in d["sources"])


def test_compressed_state_moves_the_top_ring_and_refuses_large_strokes():
    spec = ReboSpec(cone_angle=35.0, n_layers=2)
    st = compressed_state(spec, 0.2, MODEL, level=2)
    xyz0 = fold(spec).coords3d
    xyz = st.coords["single"]
    assert xyz.shape == xyz0.shape
    rows = fold(spec).pattern.vertices_rows
    assert np.allclose(xyz[rows == 0], xyz0[rows == 0])
    assert np.allclose(xyz[rows == 4][:, 2], xyz0[rows == 4][:, 2] - 0.2)      # compressed: the plate moves down
    with pytest.raises(SpecError, match=r"stroke.*small-rotation"):
        compressed_state(spec, 15.0, MODEL, level=2)


@pytest.mark.parametrize("spec", [
    ReboSpec(cone_angle=45.0, base_side=20.0, tuck=6.0),                   # the slowest-converging specimen
    ReboSpec(cone_angle=25.0, base_side=19.0, tuck=0.0),                   # the juggler's inner layer
], ids=["specimen-45deg", "juggler-inner"])
def test_convergence_two_finest_levels_and_the_fast_estimate(spec):
    k6 = layer_stiffness(spec, level=6).stiffness
    k8 = layer_stiffness(spec, level=8).stiffness
    assert abs(k6 / k8 - 1) < CONVERGENCE_TOL
    fast = layer_stiffness(spec).stiffness                               # richardson(2, 3)
    assert abs(fast / k8 - 1) < CONVERGENCE_TOL
    assert k8 < k6                                                       # monotone from above
