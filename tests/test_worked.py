"""Worked creases (``stiffness.physics.layer.worked``): the yield law, its memory, and cycles of a real layer."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.fe.corotational import SpringSet
from rebo_fold.fe.creases import ArcCrease, YieldingCrease
from rebo_fold.fe.cycles import cycles
from rebo_fold.stiffness.physics.lab import protocol
from rebo_fold.stiffness.physics.layer.path import path_solver
from rebo_fold.stiffness.physics.sheets.calibration import specimen
from rebo_fold.stiffness.physics.sheets.presets import load_sheet, sheet_preset

runner = CliRunner()
LINEAR = ArcCrease(E_MPa=3000.0, nu=0.3, thickness=0.2, width=0.4, fold_modulus=1.0)   # resultants k d, k phi


def _law(yield_rotation, softening):
    return YieldingCrease(LINEAR, yield_rotation, softening)


def test_the_virgin_curve_is_bilinear_and_a_worked_crease_keeps_the_secant():
    law = _law(math.radians(10.0), 0.1)
    y = law.yield_rotation
    a = np.array([0.5 * y, y, 2 * y, 4 * y])
    assert law.envelope(a) == pytest.approx([0.5 * y, y, 1.1 * y, 1.3 * y])
    assert law.secant(np.array([y, 2 * y])) == pytest.approx([1.0, 0.55])


def _one_spring(law):
    """One crease pair along x, fold about x: stiffness 2 N mm/rad in the fold, 1 elsewhere."""
    frame = np.eye(3)[None]
    return SpringSet(np.array([0]), np.array([1]), frame, np.ones((1, 3)), np.array([[2.0, 1.0, 1.0]]), law)


def _fold(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[[1.0, 0, 0], [0, c, -s], [0, s, c]]])


def _moment(springs, angle):
    x = np.zeros((1, 3))
    return springs.forces(x, x, np.eye(3)[None], _fold(angle))[1][0, 9]       # m_b about the fold axis


def test_a_spring_loads_on_the_virgin_curve_and_reloads_on_the_secant_it_remembers():
    y = math.radians(5.0)
    springs = _one_spring(_law(y, 0.2))
    elastic = _one_spring(LINEAR)
    assert _moment(springs, 0.5 * y) == pytest.approx(_moment(elastic, 0.5 * y))       # below yield: elastic
    assert _moment(springs, 3 * y) == pytest.approx(2.0 * (y + 0.2 * 2 * y), rel=1e-9)
    x = np.zeros((1, 3))
    springs.commit(x, x, np.eye(3)[None], _fold(3 * y))
    assert springs.history[0] == pytest.approx(3 * y)
    secant = (y + 0.2 * 2 * y) / (3 * y)
    assert _moment(springs, y) == pytest.approx(secant * _moment(elastic, y), rel=1e-9)   # reloading: softer
    springs.reset()
    assert _moment(springs, y) == pytest.approx(_moment(elastic, y))                      # as folded again


@pytest.mark.parametrize("count", [0, 1.5, True])
def test_a_bad_cycle_count_is_a_spec_error_before_any_solve(count):
    class NoSolver:                      # any use of the solver would fail loudly
        pass

    with pytest.raises(SpecError) as err:
        cycles(NoSolver(), 1.0, count=count)
    assert err.value.parameter == "count" and err.value.feasible == "count = 2"
    assert str(err.value).startswith(f"count: = {count!r} cycles must be a whole number >= 1")
    assert type(err.value) is SpecError                  # not a SolveError's "a finer mesh level" hint


def test_an_elastic_sheet_repeats_its_first_cycle():
    unit = protocol.unit_spec(specimen(45.0), 1)
    legs = cycles(path_solver(unit, 1, sheet_preset("synthetic-paper-8mil"), contact=True), 1.0, count=2, steps=4)
    assert [leg.name for leg in legs] == ["load 1", "unload 1", "load 2", "unload 2"]
    np.testing.assert_allclose(legs[2].forces, legs[0].forces, rtol=1e-6, atol=1e-6)
    assert legs[1].forces[-1] == pytest.approx(0.0, abs=1e-6)


def test_a_worked_layer_is_softer_on_its_second_cycle_and_unloads_to_zero():
    """The paper's cyclic test: the first compression much stiffer, then the curve repeats."""
    sheet = sheet_preset("synthetic-paper-8mil").replace(crease_yield_deg=10.0, crease_softening=0.1)
    unit = protocol.unit_spec(specimen(45.0), 1)
    legs = cycles(path_solver(unit, 1, sheet, contact=True), 1.5, count=3, steps=6, first_step=0.01)
    load1, unload1, load2, _, load3, _ = legs
    assert load2.strokes[-1] == pytest.approx(1.5) and unload1.strokes[-1] == pytest.approx(0.0, abs=1e-12)
    assert unload1.forces[-1] == pytest.approx(0.0, abs=1e-6)            # damage, no set: back to zero at rest
    k1 = (load1.forces[1] - load1.forces[0]) / (load1.strokes[1] - load1.strokes[0])
    k2 = (load2.forces[1] - load2.forces[0]) / (load2.strokes[1] - load2.strokes[0])
    assert k2 < 0.8 * k1                                                 # the first loading was stiffer
    assert load2.forces[-1] == pytest.approx(load1.forces[-1], rel=1e-3)  # back on the virgin curve at its end
    np.testing.assert_allclose(np.interp(load3.strokes, load2.strokes, load2.forces), load3.forces,
                               rtol=0.02, atol=0.02)                    # later cycles repeat


def test_a_sheet_file_carries_the_crease_law_and_refuses_a_bad_one(tmp_path):
    good = tmp_path / "worked.toml"
    good.write_text("E_MPa = 3000\nnu = 0.3\nthickness = 0.2\ncrease_width = 0.4\ncrease_yield_deg = 8\n"
                    "crease_softening = 0.2\n")
    sheet = load_sheet(good)
    law = sheet.crease_law()
    assert isinstance(law, YieldingCrease) and law.keeps_history
    assert (law.yield_rotation, law.softening) == (pytest.approx(math.radians(8.0)), 0.2)
    assert law.elastic == ArcCrease(3000.0, 0.3, 0.2, 0.4, sheet.crease_factor * sheet.plate_modulus)
    assert not sheet_preset("synthetic-paper-8mil").crease_law().keeps_history          # elastic creases
    bad = tmp_path / "bad.toml"
    bad.write_text("E_MPa = 3000\nnu = 0.3\nthickness = 0.2\ncrease_width = 0.4\ncrease_softening = 1.5\n")
    with pytest.raises(SpecError, match=r"sheet\.crease_softening.*outside \[0, 1\]"):
        load_sheet(bad)


def _worked_sheet_file(tmp_path, **extra):
    sh = sheet_preset("synthetic-paper-8mil")
    f = tmp_path / "worked.toml"
    f.write_text(f"[sheet]\nE_MPa = {sh.E_MPa!r}\nnu = {sh.nu!r}\nthickness = {sh.thickness!r}\n"
                 f"crease_width = {sh.crease_width!r}\ncrease_factor = {sh.crease_factor!r}\n"
                 "crease_yield_deg = 10\ncrease_softening = 0.1\n"
                 + "".join(f"{k} = {v!r}\n" for k, v in extra.items()))
    return f


ARGS = ["stiffness", "--model", "physics", "--layers", "1", "--cone-angle", "45", "--protocol", "paper"]


def test_the_virtual_test_records_the_second_cycle_of_worked_creases(tmp_path):
    f = _worked_sheet_file(tmp_path)
    first = runner.invoke(app, [*ARGS, "--sheet", str(f), "--json"])
    second = runner.invoke(app, [*ARGS, "--sheet", str(f), "--cycle", "2", "--json"])
    assert first.exit_code == 0 and second.exit_code == 0, first.output + second.output
    t1, t2 = json.loads(first.stdout)["protocol"], json.loads(second.stdout)["protocol"]
    assert (t1["cycle"], t2["cycle"]) == (1, 2)
    # one cycle to solid has worked the creases: the second loading starts softer, on its own tangent
    assert t2["tangent_at_rest_N_per_m"] < 0.8 * t1["tangent_at_rest_N_per_m"]
    s, fo = np.array(t2["curve"]["stroke_mm"]), np.array(t2["curve"]["force_N"])
    assert fo[1] / s[1] * 1000 == pytest.approx(t2["tangent_at_rest_N_per_m"], rel=0.02)
    assert t2["stiffness_N_per_m"] < t1["stiffness_N_per_m"]
    text = runner.invoke(app, [*ARGS, "--sheet", str(f), "--cycle", "2"])
    assert "loading 2, after 1 cycle(s) to solid" in text.stdout, text.stdout


def test_a_bad_cycle_is_one_line(tmp_path):
    for bad, says in ((["--cycle", "11"], "cycle"), (["--cycle", "0"], "cycle")):
        res = runner.invoke(app, [*ARGS, *bad])
        assert res.exit_code == 2 and says in res.output and len(res.output.strip().splitlines()) == 1, res.output
    res = runner.invoke(app, ["stiffness", "--model", "physics", "--layers", "1", "--cycle", "2"])
    assert res.exit_code == 2 and "cycle" in res.output and "protocol" in res.output, res.output
    relaxed = _worked_sheet_file(tmp_path, crease_relaxation=0.3)
    res = runner.invoke(app, [*ARGS, "--sheet", str(relaxed), "--cycle", "2"])
    assert res.exit_code == 2 and "crease_relaxation" in res.output, res.output


def test_calibration_v2_reproduces_its_45_degree_law_point():
    """The packaged v2 sheet file is what its data file says was fitted, and gives its K again (1 %)."""
    from pathlib import Path

    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import law

    root = Path(__file__).resolve().parent.parent
    data = json.loads((root / "docs" / "data" / "calibration_v2_worked.json").read_text())
    chosen = data["chosen"]
    fit = next(f for f in data["fits"] if f["yield_deg"] == chosen["yield_deg"])
    sheet = load_sheet(root / "examples" / "sheets" / "synthetic-paper-worked-v2.toml")
    assert sheet.crease_yield_deg == chosen["yield_deg"] and sheet.E_MPa == pytest.approx(chosen["E_MPa"], rel=1e-5)
    test = protocol.virtual_test(specimen(45.0), PhysicsModel(sheet=sheet), cycle=2)
    assert test.fit.slope == pytest.approx(fit["K_fitted_N_per_m"][-1], rel=0.01)
    assert abs(test.fit.slope / float(law(45.0)) - 1.0) < 0.10
    # its interval carries v2's own calibration term (the loading's), not v1's 11 %
    from rebo_fold.stiffness.physics.sheets.calibration import load_worked_uncertainty

    assert test.interval.calibration == pytest.approx(load_worked_uncertainty()["relative_sigma_at_law_points"]["45"],
                                                      rel=1e-12)
    assert test.interval.contains(float(law(45.0)))


def test_the_folded_state_tangent_is_of_creases_not_yet_worked():
    """The virtual test scales by the stress-free folded state's tangent: a path that worked its creases must
    not leak that into it (relaxed creases that also yield)."""
    relaxed = sheet_preset("synthetic-paper-8mil").replace(crease_relaxation=0.3)
    unit = protocol.unit_spec(specimen(45.0), 1)
    elastic = path_solver(unit, 1, relaxed, contact=True).solve(1.0, steps=4)
    worked = path_solver(unit, 1, relaxed.replace(crease_yield_deg=2.0), contact=True).solve(1.0, steps=4)
    assert worked.designed_stiffness == pytest.approx(elastic.designed_stiffness, rel=1e-9)
    assert worked.forces[-1] < elastic.forces[-1]              # the path itself did yield
