"""The interval every physics K carries: its three terms, how they combine, and where each comes from."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.design.uncertainty import (
    MODEL_SCATTER,
    KInterval,
    calibration_share,
    combined,
    discretisation_share,
    interval,
)
from rebo_fold.stiffness.physics.layer.solve import layer_stiffness
from rebo_fold.stiffness.physics.sheets.presets import sheet_preset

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
    from rebo_fold.stiffness.physics.sheets.calibration import load_uncertainty

    at = load_uncertainty()["relative_sigma_at_law_points"]
    paper = sheet_preset("synthetic-paper-8mil")
    assert calibration_share(paper, 45.0) == at["45"] and calibration_share(paper, 10.0) == at["20"]
    assert calibration_share(paper, 22.5) == pytest.approx((at["20"] + at["25"]) / 2)
    assert calibration_share(sheet_preset("pet-film"), 30.0) == at["30"]     # the same crease description
    other = sheet_preset("pet-film").replace(crease_factor=0.2)
    assert calibration_share(other, 30.0) is None
    assert interval(layer_stiffness(SPEC, other)).calibration is None


def _summary(yields_rms: dict[float, list[float]]) -> dict:
    """A v2-like fit summary: per yield, its relative residuals at two law points ... six."""
    law = np.array([280.0, 360.0, 440.0, 520.0, 600.0, 680.0])
    fits = [{"yield_deg": y, "residuals": r, "rms_residual": float(np.sqrt(np.mean(np.square(r)))),
             "K_fitted_N_per_m": (law * (1 + np.array(r))).tolist()} for y, r in yields_rms.items()]
    best = min(fits, key=lambda f: f["rms_residual"])
    return {"version": "test", "softening": 0.1, "fits": fits, "betas_deg": [20, 25, 30, 35, 40, 45],
            "chosen": {"yield_deg": best["yield_deg"], "E_MPa": 5000.0}, "script": "test"}


def test_calibration_v2s_term_is_its_factor_and_a_profile_over_the_yields():
    from rebo_fold.stiffness.physics.sheets.calibration import worked_uncertainty

    best = [0.05, -0.05, 0.05, -0.05, 0.05, -0.05]
    u = worked_uncertainty(_summary({10.0: [0.2] * 6, 20.0: best, 30.0: [0.05, -0.05, 0.05, -0.05, 0.05, 0.25]}))
    s2 = 6 * 0.05 ** 2 / 4                                    # two constants fitted to six points
    factor = np.sqrt(s2 / np.sum((1 + np.array(best)) ** 2))
    assert u["relative_sigma_modulus_factor"] == pytest.approx(factor, rel=1e-12)
    # at 45 deg only the 30 deg fit moved K: by 0.30/0.95, and it is sqrt(dchi^2) sigma away
    dchi2 = (5 * 0.05 ** 2 + 0.25 ** 2 - 6 * 0.05 ** 2) / s2
    moved_45 = (1.25 / 0.95 - 1) / np.sqrt(dchi2)
    moved_20 = (1.2 / 1.05 - 1) / np.sqrt((6 * 0.2 ** 2 - 6 * 0.05 ** 2) / s2)    # the 10 deg fit, below
    assert u["relative_sigma_yield_at_law_points"]["45"] == pytest.approx(moved_45, rel=1e-12)
    assert u["relative_sigma_yield_at_law_points"]["20"] == pytest.approx(moved_20, rel=1e-12)
    assert u["relative_sigma_at_law_points"]["45"] == pytest.approx(np.hypot(factor, moved_45), rel=1e-12)
    assert not u["yield_at_search_edge"]
    edge = worked_uncertainty(_summary({20.0: best, 30.0: [0.3] * 6}))
    assert edge["yield_at_search_edge"] and edge["yields_searched_deg"] == [20.0, 30.0]


def test_calibration_v2s_sheet_gets_v2s_term_and_a_changed_one_none():
    from pathlib import Path

    from rebo_fold.stiffness.physics.sheets.calibration import load_worked_uncertainty, worked_uncertainty
    from rebo_fold.stiffness.physics.sheets.presets import load_sheet

    root = Path(__file__).resolve().parent.parent
    packaged = load_worked_uncertainty()
    assert packaged == json.loads(json.dumps(worked_uncertainty(json.loads(
        (root / "docs" / "data" / "calibration_v2_worked.json").read_text()))))      # made from the data file
    v2 = load_sheet(root / "examples" / "sheets" / "synthetic-paper-worked-v2.toml")
    at = packaged["relative_sigma_at_law_points"]
    assert calibration_share(v2, 45.0, loading=2) == at["45"] == calibration_share(v2, 45.0, loading=3)
    assert calibration_share(v2, 32.5, loading=2) == pytest.approx((at["30"] + at["35"]) / 2)
    # v2 was fitted to second loadings: its tangent and first loading (4-5x the law) are not covered
    assert calibration_share(v2, 45.0) is None and calibration_share(v2, 45.0, loading=1) is None
    paper = sheet_preset("synthetic-paper-8mil")
    v1 = calibration_share(paper, 45.0)
    assert max(at.values()) < 0.7 * v1
    for changed in (v2.replace(crease_yield_deg=v2.crease_yield_deg + 5.0), v2.replace(E_MPa=v2.E_MPa * 1.01),
                    v2.replace(crease_softening=0.2), v2.replace(nu=0.4), v2.replace(crease_relaxation=0.5),
                    v2.replace(end_compliance=0.1)):
        assert calibration_share(changed, 45.0, loading=2) is None
    # v1's crease description: its term for the tangent whatever the yield (elastic at rest, the same K) and
    # for records of elastic creases; none for records of creases that yield with constants nobody fitted
    yielding = paper.replace(crease_yield_deg=30.0)
    assert calibration_share(yielding, 45.0) == v1 == calibration_share(paper, 45.0, loading=1)
    assert calibration_share(yielding, 45.0, loading=2) is None
    assert calibration_share(paper.replace(E_MPa=3900.0, end_compliance=0.4), 45.0) == v1     # a lab's sheet


def test_a_lab_sheet_carries_its_own_fits_term_for_the_numbers_its_tests_cover():
    paper = sheet_preset("synthetic-paper-8mil")
    lab = paper.replace(E_MPa=3900.0, end_compliance=0.4, calibration_sigma=((45.0, 0.02), (30.0, 0.05)),
                        calibration_loading=1)
    assert lab.calibration_sigma == ((30.0, 0.05), (45.0, 0.02)) and lab.key() == paper.replace(E_MPa=3900.0).key()
    # it replaces v1's (11-37 %, v1's own miss of the law) for the records it was fitted to: elastic creases, so
    # a record of any loading; not the tangent at rest, about 16 % above the records
    for loading in (1, 2):
        assert calibration_share(lab, 45.0, loading) == 0.02 and calibration_share(lab, 60.0, loading) == 0.02
        assert calibration_share(lab, 37.5, loading) == pytest.approx(0.035)
        assert calibration_share(lab, 20.0, loading) == 0.05          # the end value beyond the angles tested
    assert calibration_share(lab, 45.0) is None
    # creases that yield: the loading its tests recorded (a later one stands for all later ones), nothing else
    first = lab.replace(crease_yield_deg=20.0)
    assert calibration_share(first, 45.0, 1) == 0.02
    assert [calibration_share(first, 45.0, n) for n in (None, 2)] == [None, None]
    later = first.replace(calibration_loading=2)
    assert calibration_share(later, 45.0, 2) == 0.02 == calibration_share(later, 45.0, 3)
    assert [calibration_share(later, 45.0, n) for n in (None, 1)] == [None, None]
    for key, bad in (("cone_angles_deg", {"calibration_sigma": ((95.0, 0.02),), "calibration_loading": 1}),
                     ("relative_sigma", {"calibration_sigma": ((45.0, -0.1),), "calibration_loading": 1}),
                     ("loading", {"calibration_sigma": ((45.0, 0.02),), "calibration_loading": 0}),
                     ("loading", {"calibration_loading": 2})):
        with pytest.raises(SpecError, match=rf"^sheet\.calibration_{key}: .*; try calibration_{key} = "):
            paper.replace(**bad)
    # the sheet at another thickness: the lab measured none of it
    from rebo_fold.stiffness.physics.layer.solve import sheet_for

    thicker = sheet_for(ReboSpec(cone_angle=35.0, tuck=6.0, thickness=0.3), lab)
    assert thicker.calibration_sigma == () and calibration_share(thicker, 45.0, 1) != 0.02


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
