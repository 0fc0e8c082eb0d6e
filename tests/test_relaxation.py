"""The rest state as folded: creases whose natural angle relaxed toward flat make a self-stressed rest state
of another length; the path and the virtual test start from it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.stiffness.physics.layer.path import path_solver
from rebo_fold.stiffness.physics.sheets.calibration import specimen
from rebo_fold.stiffness.physics.sheets.presets import load_sheet, resolve_sheet
from rebo_fold.stiffness.physics.sheets.sheet import Sheet

runner = CliRunner()
PAPER = resolve_sheet(None)


def unit(beta: float):
    return specimen(beta, n_layers=1)


@pytest.fixture(scope="module")
def rests():
    """Rest states of one-layer specimens at level 1: (beta, r) -> (solver, rest)."""
    out = {}
    for beta, r in ((25, 0.1), (25, 0.2), (45, 0.2)):
        solver = path_solver(unit(beta), 1, PAPER.replace(crease_relaxation=r), contact=False)
        out[beta, r] = solver, solver.rest_state()
    return out


def test_the_relaxed_rest_state_is_an_equilibrium_with_the_plate_free(rests):
    solver, rest = rests[25, 0.2]
    f, _ = solver.internal(rest.x, rest.R)
    scale = float(np.abs(solver.springs.kr).max())           # N mm: the creases' moment scale
    assert np.abs(f[solver.free]).max() < 1e-7 * scale and abs(solver.stroke_dir @ f) < 1e-7 * scale
    # self-stressed: the relaxed creases still push (their rest rotation is not reached) ...
    theta = np.abs(solver.springs.rest[:, 0]).max()
    assert theta == pytest.approx(0.2 * solver.system.rho[solver.system.rho < np.pi - 0.05].max())
    energy, _ = solver.springs.forces(rest.x[solver.springs.pa], rest.x[solver.springs.pb],
                                      rest.R[solver.springs.pa], rest.R[solver.springs.pb])
    assert energy.sum() > 0
    # ... and the top ring moved as one level plate
    top = solver.system.mesh.ring(2)
    dz = rest.x[top, 2] - solver.system.mesh.xyz[top, 2]
    assert np.ptp(dz) < 1e-9 and dz[0] == pytest.approx(rest.change, abs=1e-9)


def test_relaxed_creases_lengthen_a_shallow_spring_more_than_a_steep_one(rests):
    """Measured at level 1: +0.18 mm at 25 deg and +0.04 mm at 45 deg for r = 0.2, about linear in r; so the
    rest length falls as the cone angle rises, as the paper reports of its hand-folded springs."""
    c25, c45 = rests[25, 0.2][1].change, rests[45, 0.2][1].change
    assert c25 > 0 and c45 > 0 and c25 > 2.5 * c45
    assert rests[25, 0.2][1].change / rests[25, 0.1][1].change == pytest.approx(2.0, rel=0.1)


def test_the_path_starts_from_the_relaxed_state_and_is_stiffer_there(rests):
    solver, rest = rests[25, 0.2]
    path = solver.solve(0.5, steps=5, first_step=0.005)
    assert path.rest_change == rest.change and path.designed_stiffness is not None
    # the record starts on the prestressed tangent (its first secant), which is above the stress-free one
    assert path.forces[1] / path.strokes[1] * 1000 == pytest.approx(path.initial_stiffness, rel=0.02)
    assert path.initial_stiffness > 1.02 * path.designed_stiffness
    assert path.to_dict()["rest_length_change_mm"] == rest.change


def test_creases_as_folded_have_no_rest_state_to_solve():
    solver = path_solver(unit(45), 1, PAPER, contact=False)
    assert solver.rest_state() is None
    path = solver.solve(0.2, steps=2)
    assert path.rest_change == 0.0 and path.designed_stiffness is None


def test_the_sheet_carries_the_relaxation_and_refuses_a_bad_one(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text("[sheet]\nE_MPa = 3000\nnu = 0.3\nthickness = 0.2\ncrease_width = 0.6\ncrease_relaxation = 0.3\n")
    assert load_sheet(f).crease_relaxation == 0.3
    with pytest.raises(SpecError, match=r"sheet\.crease_relaxation.*\[0, 0\.9\]"):
        Sheet(E_MPa=3000, nu=0.3, thickness=0.2, crease_width=0.6, crease_relaxation=1.0)


def test_the_virtual_test_starts_from_the_relaxed_rest_length(tmp_path):
    f = tmp_path / "relaxed.toml"
    sh = PAPER
    f.write_text(f"[sheet]\nE_MPa = {sh.E_MPa!r}\nnu = {sh.nu!r}\nthickness = {sh.thickness!r}\n"
                 f"crease_width = {sh.crease_width!r}\ncrease_factor = {sh.crease_factor!r}\n"
                 "crease_relaxation = 0.4\n")
    args = ["stiffness", "--model", "physics", "--layers", "1", "--cone-angle", "45", "--protocol", "paper"]
    res = runner.invoke(app, [*args, "--sheet", str(f), "--json"])
    assert res.exit_code == 0, res.output
    t = json.loads(res.stdout)["protocol"]
    part = t["chain"]["parts"]["single"]
    assert part["crease_relaxation"] == 0.4
    assert part["rest_length_mm"] > part["designed_rest_length_mm"] + 0.05
    # the travel runs from the longer rest state to solid; the record starts on the prestressed tangent
    plain = runner.invoke(app, [*args, "--json"])
    p = json.loads(plain.stdout)["protocol"]
    assert t["travel_mm"] - p["travel_mm"] == pytest.approx(part["rest_length_mm"] - 10.0, rel=1e-9)
    assert t["tangent_at_rest_N_per_m"] > p["tangent_at_rest_N_per_m"]
    s, fo = np.array(t["curve"]["stroke_mm"]), np.array(t["curve"]["force_N"])
    assert fo[1] / s[1] * 1000 == pytest.approx(t["tangent_at_rest_N_per_m"], rel=0.01)
    text = runner.invoke(app, [*args, "--sheet", str(f)])
    assert "rest length" in text.stdout and "designed 10.00 mm" in text.stdout, text.stdout
