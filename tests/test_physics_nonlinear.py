"""The geometrically nonlinear path: corotational forces, the path through the stroke, the limit point,
ply contact and the solid rise, and where the solve stops.  Coarse meshes (level 1, one layer)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold import jobs
from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.fe import corotational as co
from rebo_fold.fe import elements as el
from rebo_fold.fe.creases import ArcCrease
from rebo_fold.fe.linear import SolveError, linear_stiffness
from rebo_fold.stiffness.physics.layer.assemble import System
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.layer.path import layer_path_solver, path_solve
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets import calibration

SHEET = calibration.load_fit().sheet
LAYER45 = calibration.specimen(45.0).replace(n_layers=1)


def _fd_gradient(energy, x, R, h=1e-6):
    g = np.zeros((x.shape[0], 6 * x.shape[1]))
    for node in range(x.shape[1]):
        for c in range(6):
            if c < 3:
                xp, xm = x.copy(), x.copy()
                xp[:, node, c] += h
                xm[:, node, c] -= h
                g[:, 6 * node + c] = (energy(xp, R) - energy(xm, R)) / (2 * h)
            else:
                w = np.zeros(3)
                w[c - 3] = h
                Rp, Rm = R.copy(), R.copy()
                Rp[:, node] = co.exp_map(w) @ R[:, node]
                Rm[:, node] = co.exp_map(-w) @ R[:, node]
                g[:, 6 * node + c] = (energy(x, Rp) - energy(x, Rm)) / (2 * h)
    return g


def test_corotational_element_force_is_the_energy_gradient_and_rigid_motion_is_free():
    rng = np.random.default_rng(1)
    E = 6
    X = rng.normal(size=(E, 3, 3)) * 3
    _, xy, area = el.frames(X)
    Km, Kb = el.local_stiffness(xy, area, np.full(E, 3000.0), np.full(E, 0.3), np.full(E, 0.2))
    es = co.ElementSet(X.reshape(-1, 3), np.arange(3 * E).reshape(E, 3), el.expand(Km, Kb))
    Q = co.exp_map(rng.normal(size=(E, 3)))                                    # large rigid rotations ...
    x = np.einsum("eij,ekj->eki", Q, X) + rng.normal(size=(E, 3, 3)) * 0.05 + 5.0    # ... plus a strain
    R = np.einsum("eij,ekjl->ekil", Q, co.exp_map(rng.normal(size=(E, 3, 3)) * 0.05))
    _, f = es.forces(x, R)
    g = _fd_gradient(lambda a, b: es.forces(a, b)[0], x, R)
    assert np.abs(f - g).max() <= 1e-7 * np.abs(g).max()
    rigid = es.forces(np.einsum("eij,ekj->eki", Q, X) + 5.0, np.repeat(Q[:, None], 3, axis=1))
    assert np.abs(rigid[0]).max() < 1e-20 and np.abs(rigid[1]).max() < 1e-9
    # at rest the tangent is the linear element matrix
    rest = co.fd_tangent(es.component_forces, X.copy(), np.broadcast_to(np.eye(3), (E, 3, 3, 3)).copy())
    K = el.to_global(el.expand(Km, Kb), el.frames(X)[0])
    assert np.abs(rest - K).max() <= 1e-7 * np.abs(K).max()


def test_crease_springs_are_objective_and_conservative():
    rng = np.random.default_rng(2)
    P = 5
    F = np.stack([np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(P)])
    linear = ArcCrease(E_MPa=3000.0, nu=0.3, thickness=0.2, width=0.4, fold_modulus=1.0)   # k d, k phi
    ss = co.SpringSet(np.arange(P), np.arange(P) + P, F, rng.uniform(1, 5, (P, 3)), rng.uniform(1, 5, (P, 3)),
                      linear)

    def energy(x, R):
        return ss.forces(x[:, 0], x[:, 1], R[:, 0], R[:, 1])[0]

    x = rng.normal(size=(P, 2, 3))
    R = co.exp_map(rng.normal(size=(P, 2, 3)))
    f = ss.forces(x[:, 0], x[:, 1], R[:, 0], R[:, 1])[1]
    assert np.abs(f - _fd_gradient(energy, x, R)).max() <= 1e-7 * np.abs(f).max()
    Q = co.exp_map(rng.normal(size=3))                               # a rigid rotation changes nothing
    xq, Rq = x @ Q.T + 1.0, np.einsum("ij,pnjk->pnik", Q, R)
    assert energy(xq, Rq) == pytest.approx(energy(x, R), rel=1e-12)


def test_the_path_starts_on_the_linear_k_and_finds_the_limit_point():
    system = System(build_mesh(LAYER45, 1), SHEET)
    curve = layer_path_solver(system).solve(5.0, steps=10)
    assert curve.initial_stiffness == pytest.approx(linear_stiffness(system).stiffness, rel=1e-6)
    assert curve.points[0].force == pytest.approx(curve.initial_stiffness * 1e-3 * curve.points[0].stroke, rel=0.2)
    stroke, force = curve.limit_point
    assert 2.0 < stroke < 4.5 and force == pytest.approx(max(curve.forces), rel=0.05)   # a force maximum
    assert all(p.tangent < 0 for p in curve.points if p.stroke > stroke + 0.6)           # and softening past it
    assert curve.secant(1.0) < curve.initial_stiffness                                     # softening from rest
    with pytest.raises(SpecError):
        curve.secant(6.0)


def test_ply_contact_makes_the_solid_rise():
    curve = path_solve(LAYER45, 1, SHEET, 9.2, steps=16, contact=True)
    first = next(p for p in curve.points if p.contacts)
    solid = LAYER45.geometry.rest_length - 2 * 3 * LAYER45.thickness                    # the stack model's
    assert solid - 1.0 < first.stroke < solid                                           # plies meet near solid
    last = curve.points[-1]
    before = [p for p in curve.points if p.stroke < first.stroke]
    assert before[-1].tangent < 0 < last.tangent                                          # softening, then ...
    assert last.tangent > 2 * curve.initial_stiffness and last.force > first.force      # ... the sharp rise
    without = path_solve(LAYER45, 1, SHEET, 9.2, steps=16, contact=False)
    assert without.points[-1].force < last.force


def test_a_snap_lands_on_the_stable_equilibrium_at_its_stroke():
    """The snap's solver, started from the tangent's prediction 0.5 mm ahead of a converged stroke before
    the limit point, lands on the one stable equilibrium there: displacement control's, to its tolerance."""
    from rebo_fold.fe.path import RTOL
    from rebo_fold.stiffness.physics.layer.path import path_solver

    solver = path_solver(LAYER45, 1, SHEET, contact=True)
    plain = solver.solve(2.5, steps=10)
    x, R, _, K, lu, k0 = solver._at_rest(2.5)
    scale = abs(k0) * 2.5
    for s in np.arange(1, 9) * 0.25:
        ok, state = solver._newton(x, R, K, lu, 0.25, scale)
        assert ok
        x, R, _, K, lu, _ = solver._accept(state, s)
    ok, state = solver._jump(x, R, K, lu, 0.5, scale)
    assert ok
    _, _, f, K1, _ = state
    assert plain.points[-1].stroke == pytest.approx(2.5)
    assert float(solver.stroke_dir @ f) == pytest.approx(plain.points[-1].force, rel=1e-5)
    assert solver._factor(K1)[2] == 0 and np.abs(f[solver.free]).max() <= RTOL * scale


def test_a_layer_that_snaps_back_is_recorded_through_its_snaps_to_solid():
    """The 25 deg specimen's layer (level 1): displacement control alone stops where its path turns back in
    stroke (7.74 mm, its plies sliding into contact); with the snaps it reaches solid, each snap at one step
    of stroke onto a stable branch (no negative pivot), a jump of its shape that raises the force by no more
    than 0.1 % past the branch it left, and the one at 7.74 mm a drop of over 1 N."""
    from rebo_fold.fe import path as nonlinear
    from rebo_fold.stiffness.physics.layer.path import path_solver

    layer = calibration.specimen(25.0).replace(n_layers=1)
    curve = path_solver(layer, 1, SHEET, contact=True).solve(8.8, strict=False, steps=40, first_step=8.8e-3,
                                                             jumps=True)
    assert curve.stopped == "" and curve.reached == pytest.approx(8.8)
    strokes = [p.stroke for p in curve.points]
    drops = {}
    for at in curve.jumps:
        i = strokes.index(at)
        before, after = curve.points[i - 1], curve.points[i]
        rise = max(before.tangent, 0.0) * 1e-3 * (after.stroke - before.stroke)     # what the branch would add
        assert after.stroke - before.stroke <= 8.8 / 40 / 2 ** nonlinear.MAX_CUTS + 1e-9       # the smallest cut
        assert after.negative_pivots == 0
        assert after.force < before.force + rise + 1e-3 * before.force
        drops[round(at, 2)] = before.force - after.force
    assert drops[7.74] > 1.0               # the first big snap: from 23.8 to 19.6 N at 7.74 mm
    assert curve.to_dict()["snaps_at_stroke_mm"] == list(curve.jumps)


def test_a_stroke_past_a_snap_is_one_error_naming_the_last_converged_stroke(monkeypatch):
    from rebo_fold.fe import path as nonlinear

    monkeypatch.setattr(nonlinear, "MAX_ITERATIONS", 1)               # Newton cannot converge in one step
    with pytest.raises(SolveError) as e:
        path_solve(LAYER45, 1, SHEET, 2.0, steps=4)
    assert e.value.step == "path following" and e.value.last_stroke == 0.0
    assert "last converged stroke 0.000 mm" in str(e.value)


def test_the_stiffness_job_and_cli_follow_the_path(tmp_path):
    spec = LAYER45
    r = jobs.stiffness(spec, model=PhysicsModel(level=1), path=5.0, path_level=1, csv=True)
    p = r.report["curve"]["path"]
    assert p["reached_stroke_mm"] == pytest.approx(5.0) and p["limit_point"] is not None
    assert any("nonlinear path" in s for s in r.report["curve"]["sources"])
    text = r.file("csv").data.decode()
    assert "# curve: nonlinear path" in text and text.count("\n") > 8
    with pytest.raises(SpecError) as e:
        jobs.stiffness(spec, path=5.0)                                   # the law has no mechanics
    assert e.value.parameter == "path"
    res = CliRunner().invoke(app, ["stiffness", "--model", "physics", "--level", "1", "--cone-angle", "45",
                                   "--tuck", "6", "--layers", "1", "--path", "5", "--path-level", "1", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["curve"]["path"]["limit_point"]["stroke_mm"] == pytest.approx(
        p["limit_point"]["stroke_mm"])
    bad = CliRunner().invoke(app, ["stiffness", "--model", "physics", "--layers", "1", "--path", "50"])
    assert bad.exit_code == 2 and bad.stderr.startswith("rebo: error: --path: ")


def test_fold_nonlinear_writes_a_stroke_the_linear_field_refuses(tmp_path):
    args = ["fold", "--cone-angle", "45", "--tuck", "6", "--layers", "1", "--stroke", "6", "--level", "1",
            "--format", "fold", "--no-preview"]
    refused = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "a")])
    assert refused.exit_code == 2 and "small-rotation range" in refused.stderr
    res = CliRunner().invoke(app, [*args, "--nonlinear", "--out", str(tmp_path / "b")])
    assert res.exit_code == 0, res.output
    assert "nonlinear path of the shell model" in res.stdout
    frame = json.loads((tmp_path / "b" / "rebo-single-stroke6mm.fold").read_text())["file_frames"][0]
    xyz = np.array(frame["vertices_coords"])
    assert np.ptp(xyz[:, 2]) == pytest.approx(10.0 - 6.0, abs=1e-6)       # the plate 6 mm down, the bottom held
    folded = jobs.fold(LAYER45, formats=["fold"], solid=False, preview=False).values.folded
    edges = folded.pattern.edges_vertices
    rest = np.linalg.norm(np.diff(folded.coords3d[edges], axis=1), axis=2)
    now = np.linalg.norm(np.diff(xyz[edges], axis=1), axis=2)
    assert np.abs(now / rest - 1).max() < 0.3         # large rotations; edges across creases open a little
