"""The interval every physics K carries: its three terms, how they combine, and where each comes from."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.model import layer_stiffness
from rebo_fold.stiffness.physics.sheet import sheet_preset
from rebo_fold.stiffness.physics.uncertainty import (
    MODEL_SCATTER,
    KInterval,
    calibration_share,
    combined,
    discretisation_share,
    interval,
)

SPEC = ReboSpec(cone_angle=35.0, tuck=6.0, n_layers=2)


def test_terms_add_in_quadrature_and_a_pair_adds_spreads():
    a = KInterval(stiffness=1000.0, discretisation=0.03, calibration=0.04, model=0.12)
    assert a.total == pytest.approx(0.13) and (a.low, a.high) == pytest.approx((870.0, 1130.0))
    assert a.contains(1100.0) and not a.contains(1200.0)
    b = KInterval(stiffness=500.0, discretisation=0.06, calibration=None, model=0.12)
    pair = combined([a, b])
    assert pair.stiffness == 1500.0 and pair.discretisation == pytest.approx((30 + 30) / 1500)
    assert pair.calibration is None and pair.model == MODEL_SCATTER


def test_discretisation_is_the_richardson_correction():
    fast = layer_stiffness(SPEC)                              # levels 2 and 3
    assert discretisation_share(fast) == pytest.approx(abs(fast.stiffness - fast.levels[-1].stiffness)
                                                       / fast.stiffness)
    two = layer_stiffness(SPEC, level=2)                      # one level: level 1 is solved for it
    one = layer_stiffness(SPEC, level=1)
    share = discretisation_share(two)
    assert share is not None and 0 < share < abs(two.stiffness / one.stiffness - 1) * 2
    assert discretisation_share(one) is None                 # nothing coarser to compare with


def test_calibration_comes_with_the_crease_constants_it_was_fitted_for():
    from rebo_fold.stiffness.physics.calibration import load_uncertainty

    at = load_uncertainty()["relative_sigma_at_law_points"]
    paper = sheet_preset("synthetic-paper-8mil")
    assert calibration_share(paper, 45.0) == at["45"] and calibration_share(paper, 10.0) == at["20"]
    assert calibration_share(paper, 22.5) == pytest.approx((at["20"] + at["25"]) / 2)
    assert calibration_share(sheet_preset("pet-film"), 30.0) == at["30"]     # the same crease description
    other = sheet_preset("pet-film").replace(crease_factor=0.2)
    assert calibration_share(other, 30.0) is None
    assert interval(layer_stiffness(SPEC, other)).calibration is None


def test_the_cli_and_json_carry_the_interval():
    runner = CliRunner()
    res = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "35", "--tuck",
                              "6", "--json"])
    assert res.exit_code == 0, res.output
    iv = json.loads(res.stdout)["physics"]["interval"]
    k = json.loads(res.stdout)["prediction"]["stiffness_N_per_m"]
    assert iv["low_N_per_m"] < k < iv["high_N_per_m"] and iv["relative_model"] == MODEL_SCATTER
    assert iv["relative_total"] ** 2 == pytest.approx(sum((iv[f"relative_{t}"] or 0.0) ** 2 for t in
                                                          ("discretisation", "calibration", "model")))
    text = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "35", "--tuck",
                               "6"]).stdout
    assert "interval " in text and "1 sigma: discretisation" in text
