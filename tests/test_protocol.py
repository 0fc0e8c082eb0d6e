"""The paper's test done virtually: the Hookean fit, the chain of units under displacement control, the mount
in series, and `rebo stiffness --protocol paper` end to end."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.stiffness.physics.lab.protocol import (
    DEVIATION,
    R2_MIN,
    UnitCurve,
    chain,
    hookean_fit,
    record,
    snap_indices,
    strengths,
    with_mount,
)

runner = CliRunner()


def bistable(s: np.ndarray, k: float = 10.0, a: float = 3.0) -> np.ndarray:
    """A unit that rises (k N/mm at rest), peaks at s = a/3, falls to zero at s = a and rises again."""
    return k * s * (1 - s / a) ** 2


# --------------------------------------------------------------------------- the fit

def test_a_straight_record_is_hookean_all_the_way_and_its_slope_is_exact():
    s = np.linspace(0, 6, 31)
    fit = hookean_fit(s, 2.5 * s, travel=8.0)
    assert fit.slope == pytest.approx(2500.0, rel=1e-12) and fit.r_squared == pytest.approx(1.0)
    assert fit.end_stroke == 6.0 and fit.fraction == pytest.approx(0.75) and fit.points == 31


def test_the_hookean_region_ends_where_the_curve_leaves_the_line():
    s = np.linspace(0, 10, 201)
    knee = 4.0
    f = np.where(s < knee, 3.0 * s, 3.0 * s - 0.8 * (s - knee) ** 2)       # straight, then softening
    fit = hookean_fit(s, f, travel=10.0)
    assert knee <= fit.end_stroke < 6.0                                  # ends after the knee, not far past it
    assert fit.slope == pytest.approx(3000.0, rel=0.03) and fit.r_squared >= R2_MIN
    # the rule, checked on its own terms at the end found: every point within DEVIATION of the top force
    x, y = s[: fit.points], f[: fit.points]
    line = fit.slope / 1000 * x + fit.intercept
    assert np.abs(y - line).max() <= DEVIATION * y.max()
    # one more point would break it
    x2, y2 = s[: fit.points + 1], f[: fit.points + 1]
    m, c = np.polyfit(x2, y2, 1)
    r2 = 1 - np.sum((y2 - (m * x2 + c)) ** 2) / np.sum((y2 - y2.mean()) ** 2)
    assert r2 < R2_MIN or np.abs(y2 - (m * x2 + c)).max() > DEVIATION * y2.max()


def test_a_snap_ends_the_hookean_stretch_and_too_short_a_record_is_refused():
    s = np.array([0, 1, 2, 3, 3, 4, 5.0])
    f = np.array([0, 1, 2, 3, 1, 2, 3.0])
    assert hookean_fit(s, f, 10.0).end_stroke == 3.0
    with pytest.raises(SpecError, match="curve"):
        hookean_fit([0, 1, 2], [0, 1, 2], 10.0)
    with pytest.raises(SpecError, match="curve"):
        hookean_fit([0, 1, 2, 3], [0, 1, np.nan, 3], 10.0)


# --------------------------------------------------------------------------- the chain

@pytest.mark.parametrize("units", [1, 3, 8])
def test_linear_units_in_series_add_their_compliances_exactly(units):
    s = np.linspace(0, 5, 11)
    c = chain(s, 4.0 * s, units, spread=0.1, force_limit=1e9)
    k = 4.0 * strengths(units, 0.1)                       # N/mm of each unit
    assert c.collapsed == 0 and c.snaps == 0
    np.testing.assert_allclose(c.strokes, c.forces * np.sum(1 / k), rtol=1e-12)
    assert hookean_fit(c.strokes, c.forces, 100).slope == pytest.approx(1000 / np.sum(1 / k), rel=1e-12)


def test_the_mount_in_series_gives_the_series_sum_exactly():
    s = np.linspace(0, 5, 11)
    body = 3000.0                                      # N/m
    strokes = with_mount(s, body / 1000 * s, 2000.0)
    fit = hookean_fit(strokes, body / 1000 * s, 100.0)
    assert 1 / fit.slope == pytest.approx(1 / body + 1 / 2000.0, rel=1e-12)


def test_bistable_units_give_way_one_by_one_weakest_first():
    s = np.linspace(0, 4.5, 901)
    units = 4
    c = chain(s, bistable(s), units, spread=0.08, force_limit=1e9)
    assert np.all(np.diff(c.strokes) >= 0)              # a record never goes back in stroke
    assert c.collapsed == units and c.stopped.startswith("every unit gave way")
    drops = snap_indices(c.strokes, c.forces)
    assert len(drops) == c.snaps == units
    # before each snap the force peaks at the next unit's strength: the weakest unit first, then in order
    peak = bistable(np.array([1.0]))[0]                  # at a/3
    bounds = np.concatenate([[0], drops + 1])
    tops = [c.forces[a:b].max() for a, b in zip(bounds[:-1], bounds[1:])]
    np.testing.assert_allclose(tops, strengths(units, 0.08) * peak, rtol=1e-3)
    # up to the first peak every unit is on its branch I: the chain's stroke is the sum of theirs
    rise = slice(0, int(np.argmax(c.forces[: drops[0] + 1])) + 1)
    u = UnitCurve.of(s, bistable(s))
    np.testing.assert_allclose(c.strokes[rise], sum(u.rising(c.forces[rise] / w) for w in strengths(units, 0.08)),
                               atol=1e-9)


def test_record_drops_at_one_stroke_across_a_snap_back():
    t = np.linspace(0, 1, 101)
    s = np.concatenate([t, 1 - 0.5 * t, 0.5 + 2 * t])   # out to 1, back to 0.5, out to 2.5
    f = np.concatenate([t, 1 - 0.5 * t, 0.5 - 0.25 * t])
    rs, rf = record(s, f)
    assert np.all(np.diff(rs) >= 0)
    i = int(np.flatnonzero(np.diff(rs) == 0)[0])
    assert rs[i] == pytest.approx(1.0) and rf[i] == pytest.approx(1.0)
    assert rf[i + 1] == pytest.approx(0.5 - 0.25 * 0.25)   # where the last branch passes 1.0 (t = 0.25)


def test_the_chain_refuses_nonsense():
    s = np.linspace(0, 1, 5)
    with pytest.raises(SpecError, match="units"):
        chain(s, s, 0)
    with pytest.raises(SpecError, match="spread"):
        chain(s, s, 2, spread=1.5)


# --------------------------------------------------------------------------- end to end

@pytest.fixture(scope="module")
def paper_test(tmp_path_factory):
    out = tmp_path_factory.mktemp("protocol")
    res = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "45",
                              "--protocol", "paper", "--json", "--csv", str(out / "t.csv"), "--plot",
                              str(out / "t.png")])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout), out


def test_the_cli_runs_the_test_and_reports_its_fit(paper_test):
    report, out = paper_test
    t = report["protocol"]
    k = report["prediction"]["stiffness_N_per_m"]
    assert t["tangent_at_rest_N_per_m"] == pytest.approx(k, rel=1e-9)
    s, f = np.array(t["curve"]["stroke_mm"]), np.array(t["curve"]["force_N"])
    # the record starts on the model's K (the small-stroke limit) ...
    assert f[1] / s[1] * 1000 == pytest.approx(k, rel=5e-3)
    # ... and the fitted slope is what the stated rule finds on the record
    fit = hookean_fit(s, f, t["travel_mm"])
    assert t["stiffness_N_per_m"] == pytest.approx(fit.slope) and t["r_squared"] >= R2_MIN
    assert 0.6 * k < t["stiffness_N_per_m"] <= 1.001 * k
    assert 0 < t["hookean_fraction_of_travel"] < 1 and f.max() <= 40.0 + 1e-9
    assert t["chain"]["parts"]["single"]["units"] == 2 and t["stopped"]
    # the fitted K carries its interval: the model's terms, the calibration of a loading
    iv = t["interval"]
    assert iv["stiffness_N_per_m"] == t["stiffness_N_per_m"] and iv["low_N_per_m"] < iv["stiffness_N_per_m"]
    assert iv["relative_calibration"] == report["physics"]["interval"]["relative_calibration"]    # v1: the same
    assert iv["relative_discretisation"] == pytest.approx(report["physics"]["interval"]["relative_discretisation"])
    assert "not estimated" in iv["note"]
    rows = [line for line in (out / "t.csv").read_text().splitlines() if not line.startswith("#")]
    table = list(csv.DictReader(io.StringIO("\n".join(rows))))
    np.testing.assert_allclose([float(r["force_N"]) for r in table], f, atol=1e-6)
    assert "# fit: K = " in (out / "t.csv").read_text()
    assert (out / "t.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args, name", [
    (["--protocol", "paper"], "protocol"),                                      # the law has no mechanics
    (["--model", "physics", "--protocol", "paper", "--path", "2"], "path"),
    (["--model", "physics", "--protocol", "paper", "--unit-layers", "3"], "unit_layers"),
    (["--model", "physics", "--unit-layers", "2"], "unit_layers"),
    (["--model", "physics", "--protocol", "tensile"], "protocol"),
    (["--model", "physics", "--mount", "2000"], "mount"),                         # a mount is of the virtual test
    (["--model", "physics", "--protocol", "paper", "--mount", "-5"], "mount"),
])
def test_bad_protocol_input_is_one_line_and_exit_2(args, name):
    res = runner.invoke(app, ["stiffness", "--layers", "2", *args])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and ("--" + name.replace("_", "-")) in lines[0], res.stderr


def test_a_mount_from_the_cli_is_the_same_record_with_its_compliance_in_series(paper_test):
    report, _ = paper_test
    res = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "45",
                              "--protocol", "paper", "--mount", "2000", "--json"])
    assert res.exit_code == 0, res.output
    body, mounted = report["protocol"], json.loads(res.stdout)["protocol"]
    f = np.array(body["curve"]["force_N"])
    np.testing.assert_allclose(mounted["curve"]["force_N"], f, rtol=1e-12)
    np.testing.assert_allclose(mounted["curve"]["stroke_mm"], np.array(body["curve"]["stroke_mm"]) + f / 2.0,
                               rtol=1e-12, atol=1e-12)                          # F / (2000 N/m) in mm
    k = body["tangent_at_rest_N_per_m"]
    assert mounted["tangent_at_rest_N_per_m"] == pytest.approx(1 / (1 / k + 1 / 2000), rel=1e-12)
    assert mounted["mount_stiffness_N_per_m"] == 2000 and body["mount_stiffness_N_per_m"] is None
    text = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "45",
                               "--protocol", "paper", "--mount", "2000"])
    assert "2000 N/m in series (--mount: not mechanics" in text.stdout


def test_the_api_reports_the_same_virtual_test(paper_test):
    from fastapi.testclient import TestClient

    from rebo_fold.server import create_app

    report, _ = paper_test
    with TestClient(create_app(), base_url="http://127.0.0.1") as client:
        reply = client.post("/api/stiffness", json={"n_layers": 2, "cone_angle_deg": 45, "model": "physics",
                                                    "protocol": "paper"})
        assert reply.status_code == 200, reply.text
        t = reply.json()["report"]["protocol"]
        assert t["stiffness_N_per_m"] == pytest.approx(report["protocol"]["stiffness_N_per_m"], rel=1e-12)
        assert t["curve"] == report["protocol"]["curve"] and t["interval"] == report["protocol"]["interval"]
        bad = client.post("/api/stiffness", json={"n_layers": 2, "model": "physics", "path_level": 2})
        assert bad.status_code in (400, 422) and "path_level" in bad.text


def test_the_api_takes_a_mount_a_cycle_and_a_sheet_table_as_the_cli_does(paper_test, tmp_path):
    from fastapi.testclient import TestClient

    from rebo_fold.server import create_app

    report, _ = paper_test
    body = {"n_layers": 2, "cone_angle_deg": 45, "model": "physics"}
    sheet = {"E_MPa": 3500.0, "nu": 0.3, "thickness": 0.25, "crease_width": 0.5, "name": "lab card"}
    (tmp_path / "card.toml").write_text("[sheet]\n" + "".join(
        f"{k} = {v!r}\n" if isinstance(v, float) else f'{k} = "{v}"\n' for k, v in sheet.items()))
    with TestClient(create_app(), base_url="http://127.0.0.1") as client:
        reply = client.post("/api/stiffness", json={**body, "protocol": "paper", "mount_N_per_m": 2000})
        assert reply.status_code == 200, reply.text
        t, plain = reply.json()["report"]["protocol"], report["protocol"]
        f = np.array(plain["curve"]["force_N"])
        np.testing.assert_allclose(t["curve"]["stroke_mm"], np.array(plain["curve"]["stroke_mm"]) + f / 2.0,
                                   rtol=1e-12, atol=1e-12)
        card = client.post("/api/stiffness", json={**body, "sheet": sheet})
        assert card.status_code == 200, card.text
        # the table of a sheet `rebo calibrate` wrote: its own fit's term in the interval, named as such
        lab = {**sheet, "calibration_cone_angles_deg": [30.0, 45.0], "calibration_relative_sigma": [0.05, 0.021],
               "calibration_loading": 1}
        own = client.post("/api/stiffness", json={**body, "sheet": lab})
        assert own.status_code == 200, own.text
        physics = own.json()["report"]["physics"]
        assert physics["interval"]["relative_calibration"] is None     # the tangent: the lab's fit matched records
        assert "the sheet's own calibration (rebo calibrate, loading 1)" in physics["calibration"]["applies"]
        refused = {name: client.post("/api/stiffness", json={**body, **extra}) for name, extra in (
            ("sheet", {"model": "paper", "sheet": sheet}), ("cycle", {"cycle": 2}),
            ("sheet.E", {"sheet": {**sheet, "E": "stiff"}}), ("sheet.thickness", {"sheet": {"E_MPa": 3500.0}}),
            ("sheet.E_GPa", {"sheet": {**sheet, "E_GPa": "x"}}),
            ("sheet", {"sheet": str(tmp_path / "card.toml")}),            # a path: the server reads no files
            ("calibration", {"sheet": sheet, "calibration": {"points": [[25.0, 358.0], [45.0, 679.0]]}}),
            ("sheet.calibration_relative_sigma", {"sheet": {**lab, "calibration_relative_sigma": [0.05]}}),
            ("sheet.calibration_loading", {"sheet": {**lab, "calibration_loading": 1.5}}))}
    res = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "2", "--cone-angle", "45",
                              "--sheet", str(tmp_path / "card.toml"), "--json"])
    assert res.exit_code == 0, res.output
    k_cli = json.loads(res.stdout)["prediction"]["stiffness_N_per_m"]
    assert card.json()["report"]["prediction"]["stiffness_N_per_m"] == pytest.approx(k_cli, rel=1e-12)
    assert k_cli != pytest.approx(report["prediction"]["stiffness_N_per_m"], rel=0.01)    # the sheet counts
    for name, reply in refused.items():
        assert reply.status_code == 422 and reply.json()["parameter"].startswith(name.split(".")[0]), reply.text


def test_the_chain_of_one_layer_units_against_a_full_three_layer_path():
    """The chain's approximation, measured: three one-layer units in series against the three-layer shell
    (45 deg, level 1).  Their fitted K relative to their own tangent at rest (what the scale keeps) agree
    within 3 %; the chain's Hookean region ends later (about 25 % here), which the docs state."""
    import math

    from rebo_fold.stiffness.physics.lab.protocol import FIRST_STEP
    from rebo_fold.stiffness.physics.layer.path import path_solve
    from rebo_fold.stiffness.physics.sheets import calibration

    sheet = calibration.load_fit().sheet
    three = calibration.specimen(45.0).replace(n_layers=3)
    one = path_solve(three.replace(n_layers=1), 1, sheet, 3.0, contact=True, strict=False, steps=15,
                     first_step=8.8 * FIRST_STEP)
    c = chain(one.strokes, one.forces, 3, spread=0.0, force_limit=math.inf)
    full = path_solve(three, 1, sheet, 6.0, contact=True, strict=False, steps=15, first_step=26.4 * FIRST_STEP)
    fit_c, fit_f = hookean_fit(c.strokes, c.forces, 26.4), hookean_fit(full.strokes, full.forces, 26.4)
    assert fit_c.slope / (one.initial_stiffness / 3) == pytest.approx(fit_f.slope / full.initial_stiffness, rel=0.03)
    assert fit_c.end_stroke == pytest.approx(fit_f.end_stroke, rel=0.35)
