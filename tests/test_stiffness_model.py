"""Stiffness models: the paper's fitted law, its validity domain, combinations and calibrations."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.pattern.double import DoubleSpec
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import PAPER_LAW, fit_calibration, load_calibration, parallel, predict, robot_stiffness, series
from rebo_fold.stiffness.model import FLAGGED, IN_DOMAIN, REFUSED, spec_params

TRUTH = json.loads((Path(__file__).parent / "data" / "paper_stiffness.json").read_text())
LAW = TRUTH["fitted_law"]


def specimen(beta: float, **changes) -> ReboSpec:
    s = TRUTH["specimen"]
    return ReboSpec(cone_angle=beta, base_side=s["base_side"], tuck=s["tuck"], layer_height=s["layer_height"],
                    n_sides=s["n_sides"], n_layers=s["n_layers"], thickness=s["thickness"]).replace(**changes)


def test_law_coefficients_are_the_published_ones():
    assert (PAPER_LAW.slope, PAPER_LAW.intercept, PAPER_LAW.r_squared) == (LAW["slope"], LAW["intercept"],
                                                                          LAW["r_squared"])
    assert PAPER_LAW.domain.beta_range == tuple(LAW["beta_range_deg"])


def test_law_spans_the_published_measured_range():
    lo, hi = LAW["beta_range_deg"]
    k = PAPER_LAW.stiffness({"cone_angle": np.array([lo, hi])})
    k_lo, k_hi = LAW["measured_range_N_per_m"]
    # the fitted line runs through the scatter (R^2 0.955): its ends lie within 10 % of the measured range
    assert k[0] == pytest.approx(k_lo, rel=0.10) and k[1] == pytest.approx(k_hi, rel=0.10)
    assert k[0] < k_lo and k[1] < k_hi        # ... and a line through scattered data sits inside its extremes


@pytest.mark.parametrize("beta", [20, 25, 30, 35, 40, 45])
def test_specimens_are_in_domain_and_follow_the_law(beta):
    pred = predict(specimen(beta))
    assert pred.in_domain and pred.flags == ()
    assert pred.stiffness == pytest.approx(LAW["slope"] * beta + LAW["intercept"], rel=1e-12)
    assert pred.buckling_margin == pytest.approx(45 - beta)


@pytest.mark.parametrize("single", [s for s in TRUTH["singles"] if "note" not in s])
def test_reported_singles_lie_within_the_fit_scatter(single):
    # 320 (25 deg), 540 (35), 725 (45): within 12 % of the line (R^2 = 0.955 leaves ~10 % scatter)
    assert predict(specimen(single["cone_angle"])).stiffness == pytest.approx(single["stiffness"], rel=0.12)


def test_a_second_size_at_the_same_angle_is_not_in_domain():
    # 700 N/m at 35 deg for another size vs 540 for the specimen: size matters, so a large change is refused
    other = next(s for s in TRUTH["singles"] if "note" in s)
    assert other["stiffness"] / predict(specimen(other["cone_angle"])).stiffness > 1.3
    with pytest.raises(SpecError) as exc:
        predict(specimen(35, base_side=26))
    assert exc.value.parameter == "base_side" and "[18, 22]" in str(exc.value) and exc.value.feasible


def test_specimen_15_is_refused_as_an_exact_frustum_not_by_the_model():
    with pytest.raises(SpecError) as exc:
        specimen(15)
    assert exc.value.parameter == "cone_angle"


@pytest.mark.parametrize("beta", [46, 50, 10])
def test_cone_angles_outside_the_measured_range_are_refused(beta):
    # below 15 deg the specimen cannot fold; a flatter layer can, and the model still refuses the angle
    spec = ReboSpec(cone_angle=beta, base_side=20, tuck=6, layer_height=2) if beta < 15 else specimen(beta)
    with pytest.raises(SpecError) as exc:
        predict(spec)
    assert exc.value.parameter == "cone_angle" and "[15, 45]" in str(exc.value)
    assert exc.value.feasible == ("cone_angle = 45" if beta > 45 else "cone_angle = 15")


def test_juggler_layers_are_flagged_not_refused():
    pred = predict(preset("juggler"))
    joined = " | ".join(pred.flags)
    assert "outer: tuck = 5" in joined and "inner: base_side = 19" in joined and "inner: tuck = 0" in joined
    assert not pred.in_domain and len(pred.flags) == 3


@pytest.mark.parametrize("change,parameter", [
    ({"n_sides": 8}, "n_sides"), ({"thickness": 0.3}, "thickness"), ({"layer_height": 12.0}, "layer_height"),
    ({"tuck": 9.0}, "tuck"), ({"n_layers": 40}, "n_layers"), ({"base_side": 17.0}, "base_side"),
])
def test_far_from_the_specimen_is_refused_naming_the_parameter(change, parameter):
    with pytest.raises(SpecError) as exc:
        predict(specimen(40, **change))
    assert exc.value.parameter == parameter and exc.value.feasible


def test_eight_mil_sheet_counts_as_the_specimen_sheet():
    assert predict(specimen(30, thickness=0.2032)).in_domain


def test_layer_count_is_scaled_by_the_series_rule_and_flagged():
    k8 = predict(specimen(30)).stiffness
    pred = predict(specimen(30, n_layers=16))
    assert pred.stiffness == pytest.approx(k8 / 2) and pred.stiffness == pytest.approx(series(k8, k8))
    assert any("n_layers" in f for f in pred.flags)


@pytest.mark.parametrize("change", [{}, {"tuck": 5.0}, {"base_side": 21.5}, {"base_side": 24.0}, {"n_sides": 5},
                                    {"thickness": 0.19}, {"thickness": 0.25}, {"n_layers": 12}, {"cone_angle": 45.5}])
def test_vectorised_domain_agrees_with_the_scalar_check(change):
    spec = specimen(40).replace(**change)
    status = int(PAPER_LAW.domain.classify(spec_params(spec)))
    try:
        flags = predict(spec).flags
    except SpecError:
        assert status == REFUSED
    else:
        assert status == (FLAGGED if flags else IN_DOMAIN)


# -- combinations -------------------------------------------------------------------

def test_concentric_layers_add():
    pair = preset("juggler")
    pred = predict(pair)
    assert pred.stiffness == pytest.approx(predict(pair.outer).stiffness + predict(pair.inner).stiffness)
    assert dict(pred.layers)["outer"] == pytest.approx(predict(pair.outer).stiffness)


def test_juggler_prediction_matches_the_measured_pair():
    j = TRUTH["juggler"]
    pair = DoubleSpec(outer=ReboSpec(**j["outer"]), inner=ReboSpec(**j["inner"]))
    assert predict(pair).stiffness == pytest.approx(j["stiffness"], rel=0.01)
    # the paper's measured singles also add up to the measured pair within a few percent
    by_angle = {s["cone_angle"]: s["stiffness"] for s in TRUTH["singles"] if "note" not in s}
    assert parallel(by_angle[45], by_angle[25]) == pytest.approx(j["stiffness"], rel=0.03)


def test_series_and_parallel_rules():
    assert series(500.0, 500.0) == pytest.approx(250.0)
    assert series(300.0, 600.0) == pytest.approx(200.0)
    assert series(300.0, 600.0) < 300.0 < parallel(300.0, 600.0) == pytest.approx(900.0)
    assert robot_stiffness(TRUTH["juggler"]["stiffness"], TRUTH["juggler"]["springs_in_parallel"]) == 3105.0
    with pytest.raises(ValueError):
        series(100.0, 0.0)
    with pytest.raises(ValueError):
        robot_stiffness(100.0, 0)


# -- calibrations -------------------------------------------------------------------

def test_fit_recovers_a_known_line_and_reports_r2():
    pts = [(b, 12.0 * b + 30.0) for b in (20, 25, 30, 40)]
    cal = fit_calibration(pts, geometry={"thickness": 0.3}, material="test card")
    assert cal.slope == pytest.approx(12.0) and cal.intercept == pytest.approx(30.0)
    assert cal.r_squared == pytest.approx(1.0) and cal.domain.beta_range == (20.0, 40.0)
    assert cal.domain.material == "test card"
    # the calibrated sheet is in domain for that model, and refused by the paper's law
    spec = ReboSpec(cone_angle=30, base_side=20, tuck=6, thickness=0.3)
    assert predict(spec, cal).in_domain and predict(spec, cal).stiffness == pytest.approx(390.0)
    with pytest.raises(SpecError):
        predict(spec)
    with pytest.raises(SpecError) as exc:       # outside the measured range of the calibration
        predict(spec.replace(cone_angle=42), cal)
    assert "[20, 40]" in str(exc.value)


def test_fit_r2_matches_the_definition_for_scattered_points():
    beta = np.array([20.0, 25, 30, 35, 40, 45])
    k = 16.0571 * beta - 43.7143 + np.array([15.0, -20, 10, 25, -30, 5])
    cal = fit_calibration(zip(beta, k))
    fit = cal.slope * beta + cal.intercept
    assert cal.r_squared == pytest.approx(1 - np.sum((k - fit) ** 2) / np.sum((k - k.mean()) ** 2))
    assert 0.9 < cal.r_squared < 1.0


@pytest.mark.parametrize("points,why", [([(20, 300), (30, 400)], ">= 3"), ([(30, 300)] * 3, "one cone angle"),
                                        ([(20, 500), (30, 400), (40, 300)], "slope"),
                                        ([(20, -5), (30, 400), (40, 500)], "> 0")])
def test_bad_calibrations_are_refused(points, why):
    with pytest.raises(SpecError) as exc:
        fit_calibration(points)
    assert why in str(exc.value)


def test_calibration_files_csv_and_toml(tmp_path):
    csv = tmp_path / "sheet.csv"
    csv.write_text("# material = 10 mil polypropylene\n# thickness = 0.25\nbeta_deg,stiffness_N_per_m\n"
                   "20,300\n30,420\n40,540\n")
    toml = tmp_path / "sheet.toml"
    toml.write_text('material = "10 mil polypropylene"\n[geometry]\nthickness = 0.25\n'
                    'points = [[20, 300], [30, 420], [40, 540]]\n')
    for path in (csv, toml):
        cal = load_calibration(path)
        assert cal.slope == pytest.approx(12.0) and cal.intercept == pytest.approx(60.0)
        assert cal.domain.reference["thickness"] == 0.25 and cal.domain.material == "10 mil polypropylene"
    bad = tmp_path / "bad.csv"
    bad.write_text("beta_deg,stiffness_N_per_m\n20,300\n30,x\n40,500\n")
    with pytest.raises(SpecError):
        load_calibration(bad)
    with pytest.raises(SpecError):
        load_calibration(tmp_path / "missing.csv")


def test_thickness_band_is_narrow_and_the_flag_gives_the_cube_law_estimate():
    pred = predict(specimen(30, thickness=0.21))
    assert len(pred.flags) == 1 and "t^3: +16 %" in pred.flags[0]
    with pytest.raises(SpecError) as exc:
        predict(specimen(30, thickness=0.22))
    assert exc.value.parameter == "thickness" and "calibration" in exc.value.feasible
