"""Force-stroke curve: Hookean region, lock-up and solid stack; stored energy; stress view; plot."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.formats.stiffness_plot import plot_png
from rebo_fold.formats.text import ascii_plot
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import effective_area, force_stroke, predict, stack_height, stress_strain
from rebo_fold.stiffness.curve import ForceStrokeCurve

SPEC = ReboSpec(cone_angle=35, base_side=20, tuck=6)


@pytest.fixture(scope="module")
def curve():
    return force_stroke(SPEC)


def test_stack_height_counts_double_ply_fins_and_the_glue_tab():
    # 8 layers = 16 half-layers, 3 plies each at the seam (panel, fin inner ply, tab), 0.2 mm
    assert stack_height(SPEC) == pytest.approx(16 * 3 * 0.2)
    assert stack_height(SPEC.replace(n_layers=12, thickness=0.21)) == pytest.approx(24 * 3 * 0.21)
    pair = preset("juggler")
    assert stack_height(pair) == pytest.approx(max(stack_height(pair.outer), stack_height(pair.inner)))


def test_hookean_region_is_exactly_linear_over_well_over_two_thirds(curve):
    k = predict(SPEC).stiffness
    assert curve.usable_stroke / curve.solid_stroke > 2 / 3
    x = np.linspace(0, curve.usable_stroke, 50)
    assert curve.force(x) == pytest.approx(k * x / 1000, rel=1e-12)
    assert curve.tangent_stiffness(x) == pytest.approx(np.full_like(x, k))
    assert curve.solid_stroke == pytest.approx(SPEC.geometry.rest_length - stack_height(SPEC))


def test_sharp_rise_once_the_layers_stack(curve):
    k = curve.stiffness
    x = np.linspace(0, curve.solid_stroke * 1.02, 2001)
    f = curve.force(x)
    assert np.all(np.diff(f) > 0)                                 # monotone
    assert curve.tangent_stiffness(curve.solid_stroke) >= 1000 * k
    # continuous where the regions meet
    for x0 in (curve.usable_stroke, curve.solid_stroke):
        assert curve.force(x0 + 1e-9) == pytest.approx(float(curve.force(x0 - 1e-9)), rel=1e-6)
    # a stroke slightly past the Hookean end already needs noticeably more than K x
    beyond = curve.usable_stroke + 0.5 * (curve.solid_stroke - curve.usable_stroke)
    assert curve.force(beyond) > 1.2 * k * beyond / 1000


def test_energy_is_the_integral_of_force(curve):
    x = np.linspace(0, curve.solid_stroke * 1.01, 400001)
    f = curve.force(x)
    numeric = np.concatenate([[0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x) / 1000)])
    for i in (1000, 200000, 300000, 390000, 400000):
        assert curve.energy(x[i]) == pytest.approx(numeric[i], rel=1e-4)
    assert curve.stored_energy == pytest.approx(0.5 * curve.stiffness * (curve.usable_stroke / 1000) ** 2)
    assert curve.stored_energy == pytest.approx(float(curve.energy(curve.usable_stroke)))


def test_hookean_fraction_is_validated():
    with pytest.raises(SpecError) as exc:
        force_stroke(SPEC, hookean_fraction=1.2)
    assert exc.value.parameter == "hookean_fraction"
    assert force_stroke(SPEC, hookean_fraction=0.7).usable_stroke == pytest.approx(0.7 * (80 - 9.6))


def test_a_spring_solid_at_rest_is_refused():
    with pytest.raises(SpecError):
        ForceStrokeCurve(stiffness=500, rest_length=10, stack_height=12, solid_stiffness=1e6)


def test_stress_view_uses_the_papers_effective_area_and_rest_length():
    assert effective_area(SPEC) == pytest.approx(3 * math.sqrt(3) * (20 - 6) ** 2)
    pair = preset("juggler")
    assert effective_area(pair) == pytest.approx(3 * math.sqrt(3) * (20 - 5) ** 2)   # the outer layer's a_o, b_o
    k = predict(SPEC).stiffness
    ss = stress_strain(SPEC, k)
    assert ss.rest_length_mm == 80.0
    assert ss.modulus_kPa == pytest.approx(k * 0.08 / (effective_area(SPEC) * 1e-6) / 1000)
    # Hookean: stress / strain equals the effective modulus
    x = 20.0
    assert float(ss.stress_kPa(k * x / 1000) / ss.strain(x)) == pytest.approx(ss.modulus_kPa)


def test_plot_is_a_png_and_the_text_plot_marks_the_usable_stroke(curve):
    import matplotlib.image as mpimg

    data = plot_png([("35 deg", curve), ("juggler", force_stroke(preset("juggler")))])
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    img = mpimg.imread(io.BytesIO(data), format="png")
    assert img.shape[0] > 300 and img.shape[1] > 500
    text = ascii_plot(curve)
    assert "usable stroke 56.3 mm" in text and "^" in text and "*" in text
