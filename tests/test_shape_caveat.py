"""Every physics K says what it is not yet: the model's Hookean share against the measured one, and how many
constants its calibration fitted (the CLI's table and JSON, the API, the design table, a sweep's rows)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets.calibration import load_fit, load_shape, provenance
from rebo_fold.stiffness.physics.sheets.presets import load_sheet, sheet_preset

ROOT = Path(__file__).resolve().parent.parent
V2 = ROOT / "examples" / "sheets" / "synthetic-paper-worked-v2.toml"
ONE_LAYER = ["--model", "physics", "--level", "1", "--layers", "1"]


def test_the_packaged_shares_are_the_virtual_tests_the_docs_report():
    """The numbers a caveat quotes are the last runs' of the examples that regenerate docs/data (not typed in)."""
    shape = load_shape()
    v1 = json.loads((ROOT / "docs" / "data" / "virtual_paper_test.json").read_text())
    assert shape["v1"]["betas_deg"] == [s["beta_deg"] for s in v1["specimens"]]
    assert shape["v1"]["hookean_share"] == [s["hookean_fraction"] for s in v1["specimens"]]
    v2 = json.loads((ROOT / "docs" / "data" / "calibration_v2_worked.json").read_text())
    chosen = next(f for f in v2["fits"] if f["yield_deg"] == v2["chosen"]["yield_deg"])
    assert shape["v2-worked"]["hookean_share"] == chosen["hookean_share"]
    assert shape["measured"]["hookean_share_at_least"] == pytest.approx(2 / 3)


@pytest.mark.parametrize("sheet,kind,count,measured", [
    (lambda: load_fit().sheet, "v1", 2, (0.06, 0.08)),
    (lambda: load_sheet(V2), "v2-worked", 4, (0.08, 0.14)),
    (lambda: sheet_preset("pet-film"), "v1-creases", 2, None),
    (lambda: load_fit().sheet.replace(crease_factor=0.1), "user", 0, None),
    (lambda: load_fit().sheet.replace(crease_yield_deg=10.0), "v1", 2, None),     # v1's share is of elastic creases
])
def test_each_calibration_says_what_it_fitted_and_the_shape_it_gives(sheet, kind, count, measured):
    p = provenance(sheet())
    assert (p["kind"], p["constants_fitted"], len(p["fitted"])) == (kind, count, count)
    assert "over 2/3" in p["caveat"] and "slope at rest" in p["caveat"]
    if measured is None:
        assert p["hookean_share_model"] is None and "not measured for these constants" in p["caveat"]
    else:
        lo, hi = p["hookean_share_model"]
        assert measured[0] <= lo <= hi <= measured[1]
        assert f"{100 * lo:.0f}-{100 * hi:.0f} %" in p["caveat"]
    if kind == "v2-worked":
        assert p["fitted"]["crease_yield_deg"] == 30.0 and p["fitted"]["E_MPa"] == pytest.approx(12008.6)


def test_a_lab_sheet_counts_the_constants_rebo_calibrate_fitted():
    lab = load_fit().sheet.replace(E_MPa=3500.0, end_compliance=0.01, calibration_sigma=((35.0, 0.05),),
                                   calibration_loading=1)
    p = provenance(lab)
    assert p["kind"] == "lab" and p["constants_fitted"] == 4                   # v1's two, E and the ends
    assert set(p["fitted"]) == {"crease_width_mm", "crease_factor", "E_MPa", "end_compliance_mm_per_N"}
    own = provenance(lab.replace(crease_width=1.0, crease_factor=0.5))              # its own creases: not v1's
    assert own["constants_fitted"] == 2 and set(own["fitted"]) == {"E_MPa", "end_compliance_mm_per_N"}
    assert own["name"] == PhysicsModel(sheet=lab).calibration_text() == (
        "the sheet's own calibration (rebo calibrate, loading 1)")


def test_the_cli_table_and_json_carry_the_caveat():
    runner = CliRunner()
    table = runner.invoke(app, ["stiffness", *ONE_LAYER])
    assert table.exit_code == 0, table.output
    caveat = PhysicsModel().caveat()
    rows = {line.split("  ", 1)[0]: line.split("  ", 1)[1].strip()
            for line in table.output.splitlines() if "  " in line}
    assert rows["caveat"] == caveat["text"]
    assert rows["calibration"] == "calibration v1 (2 constants fitted)"
    report = json.loads(runner.invoke(app, ["stiffness", *ONE_LAYER, "--json"]).stdout)
    assert report["physics"]["caveat"] == caveat
    assert report["physics"]["calibration"]["constants_fitted"] == 2
    assert report["physics"]["calibration"]["fitted"] == {"crease_width_mm": 0.625,
                                                          "crease_factor": pytest.approx(0.04)}
    law = json.loads(runner.invoke(app, ["stiffness", "--json"]).stdout)      # the law's K has no such caveat
    assert "physics" not in law


def test_the_api_and_a_sweep_row_carry_it_too():
    from rebo_fold.server import create_app

    with TestClient(create_app(), base_url="http://127.0.0.1") as api:
        body = {"model": "physics", "n_layers": 1}
        reply = api.post("/api/stiffness", json=body)
        assert reply.status_code == 200, reply.text
        assert reply.json()["report"]["physics"]["caveat"]["text"] == PhysicsModel().caveat()["text"]
    from rebo_fold.pattern.spec import ReboSpec
    from rebo_fold.sweeps.task import Study

    study = Study(base=ReboSpec(), model=PhysicsModel(level=1), solve=None, read_design=None)
    assert study.validation.endswith(PhysicsModel().caveat()["text"])
    assert study.validation.startswith("verified against OpenSees")
