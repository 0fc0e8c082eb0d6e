"""Calibration from a lab's own tests: the readers, the round trip (curves synthesised by the model with known
constants plus noise come back out of `rebo calibrate`), the refusals, and the kit of `--plan`."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.errors import SpecError
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.lab.calibrate import fit_constants, identifiable, synthetic_record
from rebo_fold.stiffness.physics.lab.records import read_curve
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets.presets import load_sheet

runner = CliRunner()
BASE = dict(cone_angle=45.0, tuck=6.0)
TRUE_FACTOR = 1.3            # the "lab's" sheet is 30 % stiffer than the base sheet ...
TRUE_ENDS = 0.4              # ... and its ends add 0.4 mm/N (a 2500 N/m spring in series)


def spec_toml(spec: ReboSpec) -> str:
    return "[spring]\n" + "\n".join(f"{k} = {spec.to_dict()[k]!r}" for k in ("cone_angle", "tuck", "n_layers")) + "\n"


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """Three specimens (1, 2 and 4 layers at 45 deg) with the true constants, 0.3 mm slack and 0.3 % noise: two
    plain CSVs and one testing-machine export."""
    folder = tmp_path_factory.mktemp("lab")
    for n in (1, 2, 4):
        spec = ReboSpec(n_layers=n, **BASE)
        s, f = synthetic_record(spec, TRUE_FACTOR, TRUE_ENDS, seed=n)
        (folder / f"n{n}.toml").write_text(spec_toml(spec))
        if n == 2:             # Bluehill-style: quoted names, a units row, kN, compression negative
            rows = "\n".join(f'"{i * 0.1:.2f}","{-x:.5f}","{-y / 1000:.7f}"' for i, (x, y) in enumerate(zip(s, f)))
            (folder / f"n{n}.csv").write_text('"Time","Extension","Load"\n"(s)","(mm)","(kN)"\n' + rows + "\n")
        else:
            rows = "\n".join(f"{x:.5f},{y:.5f}" for x, y in zip(s, f))
            (folder / f"n{n}.csv").write_text("# a lab's test\nstroke_mm,force_N\n" + rows + "\n")
    return folder


def test_both_formats_read_to_the_same_units(lab):
    plain, machine = read_curve(lab / "n1.csv"), read_curve(lab / "n2.csv")
    assert plain.format.startswith("plain CSV") and machine.format.startswith("testing-machine CSV")
    for c in (plain, machine):
        assert c.strokes[0] == 0.0 and c.forces[0] == 0.0 and np.all(np.diff(c.strokes) > 0)
        assert 1.0 < c.forces.max() < 41.0              # N, compression positive, kN converted
    # the slack before contact is gone: the record starts where the force does
    assert plain.strokes[1] < 0.3


def test_calibrate_recovers_the_constants_it_was_given(lab, tmp_path):
    out = tmp_path / "lab-sheet.toml"
    res = runner.invoke(app, ["calibrate", str(lab / "n1.csv"), str(lab / "n2.csv"), str(lab / "n4.csv"),
                              "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    cal = json.loads(res.stdout)["calibration"]
    assert cal["modulus_factor"] == pytest.approx(TRUE_FACTOR, rel=0.04)
    assert cal["end_compliance_mm_per_N"] == pytest.approx(TRUE_ENDS, rel=0.15)
    assert cal["rms_relative_residual"] < 0.02 and cal["modulus_factor_se"] > 0
    sheet = load_sheet(out)                            # the file --sheet takes
    assert sheet.E_MPa == pytest.approx(cal["E_MPa"]) and sheet.end_compliance == pytest.approx(
        cal["end_compliance_mm_per_N"])
    # with the calibrated sheet the model's K of a specimen is its body in series with the ends
    spec = ReboSpec(n_layers=2, **BASE)
    r = PhysicsModel(sheet=sheet).solve(spec)
    assert 1 / r.stiffness == pytest.approx(1 / r.body_stiffness + sheet.end_compliance / 1000, rel=1e-12)
    assert "ends:" in " ".join(r.flags)
    # the fit's spread, carried to each test's K, goes into the file: the calibration term of K on this sheet
    sigmas = [t["calibrated_relative_sigma"] for t in cal["tests"]]
    assert all(0 < g < 0.05 for g in sigmas)
    assert sheet.calibration_sigma == ((45.0, pytest.approx(max(sigmas), rel=1e-9)),)
    assert sheet.calibration_loading == 1 and "calibration_relative_sigma = [" in out.read_text()
    from rebo_fold.stiffness.physics.design.uncertainty import calibration_share

    assert calibration_share(sheet, 45.0, loading=1) == pytest.approx(max(sigmas), rel=1e-9)
    assert PhysicsModel(sheet=sheet).interval(spec).calibration is None      # the tangent: not what was fitted
    assert runner.invoke(app, ["calibrate", str(lab / "n1.csv"), "--out", str(out)]).exit_code == 2   # no --force


def test_a_modulus_fits_spread_is_each_k_s_spread():
    """K is proportional to the modulus factor s, so the covariance carried through the fit's Jacobian gives
    every test the relative standard error of s (to the Jacobian's finite step)."""
    from rebo_fold.stiffness.physics.lab.calibrate import _fit_elastic

    strokes = np.linspace(0.0, 5.0, 51)
    kb = np.array([200.0, 400.0, 900.0])                         # N/m: linear records, far below 40 N
    records = [(strokes, k * strokes / 1000.0) for k in kb]
    km = 1.3 * kb * np.array([1.01, 0.985, 1.004])
    g = _fit_elastic(None, None, kb, records, [5.0] * 3, km, ("modulus",))
    assert g.s == pytest.approx(1.3, rel=0.02)
    np.testing.assert_allclose(g.k_sigma, g.se_s / g.s, rtol=1e-3)      # the Jacobian's forward step


def test_one_geometry_cannot_identify_the_ends(lab, tmp_path):
    for i in range(3):
        (tmp_path / f"r{i}.csv").write_text((lab / "n1.csv").read_text())
        (tmp_path / f"r{i}.toml").write_text((lab / "n1.toml").read_text())
    res = runner.invoke(app, ["calibrate", *(str(tmp_path / f"r{i}.csv") for i in range(3))])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot tell the sheet's modulus from the ends" in lines[0] and "layers" in lines[0]


TRUE_YIELD = 20.0             # deg: the "lab's" creases yield past 20 deg (calibration v2's value)


@pytest.fixture(scope="module")
def worked_lab(tmp_path_factory):
    """Three specimens recorded on their second loading (after one cycle to solid) of a sheet whose creases
    yield past 20 deg, 30 % stiffer than the base: 45 deg at 2 and 4 layers (one unit path) and 30 deg."""
    folder = tmp_path_factory.mktemp("worked-lab")
    base = PhysicsModel().sheet.replace(crease_yield_deg=TRUE_YIELD)
    for i, (beta, n) in enumerate(((45.0, 2), (45.0, 4), (30.0, 2))):
        spec = ReboSpec(n_layers=n, cone_angle=beta, tuck=6.0)
        x, f = synthetic_record(spec, TRUE_FACTOR, 0.0, seed=10 + i, base=base, cycle=2)
        (folder / f"b{beta:g}n{n}.toml").write_text(spec_toml(spec))
        (folder / f"b{beta:g}n{n}.csv").write_text("stroke_mm,force_N\n" + "".join(f"{a:.5f},{b:.5f}\n"
                                                                                  for a, b in zip(x, f)))
    return folder


def test_calibrate_finds_the_crease_yield_from_two_cone_angles(worked_lab, tmp_path):
    files = sorted(str(p) for p in worked_lab.glob("*.csv"))
    out = tmp_path / "worked.toml"
    res = runner.invoke(app, ["calibrate", *files, "--fit", "modulus,yield", "--cycle", "2", "--yields",
                              "10,20,30", "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    cal = json.loads(res.stdout)["calibration"]
    assert cal["fitted"] == ["modulus", "yield"] and cal["cycle"] == 2
    assert cal["crease_yield_deg"] == TRUE_YIELD and cal["modulus_factor"] == pytest.approx(TRUE_FACTOR, rel=0.03)
    rms = {g["yield_deg"]: g["rms_relative_residual"] for g in cal["yield_profile"]}
    assert min(rms, key=rms.get) == TRUE_YIELD and rms[10.0] > 2 * rms[20.0] and rms[30.0] > 2 * rms[20.0]
    # the grid's own resolution (10 deg / sqrt 12) is the floor of the yield's standard error
    assert 10 / 12 ** 0.5 <= cal["crease_yield_deg_se"] < 10 and cal["rms_relative_residual"] < 0.02
    assert not any("edge of the grid" in n or "not pinned" in n for n in cal["notes"])
    sheet = load_sheet(out)                                  # the file --sheet takes, with its yield
    assert sheet.crease_yield_deg == TRUE_YIELD and sheet.E_MPa == pytest.approx(cal["E_MPa"])
    assert "# crease yield 20 deg" in out.read_text()
    # the profile over the yields adds its move of each K: the two cone angles' terms, at loading 2 only
    assert {a for a, _ in sheet.calibration_sigma} == {30.0, 45.0} and sheet.calibration_loading == 2
    rows = cal["tests"]
    assert all(t["calibrated_relative_sigma"] > 0 for t in rows)
    assert dict(sheet.calibration_sigma) == pytest.approx(
        {a: max(t["calibrated_relative_sigma"] for t in rows if t["cone_angle_deg"] == a) for a in (30.0, 45.0)},
        rel=1e-9)
    edge = runner.invoke(app, ["calibrate", *files, "--fit", "modulus,yield", "--cycle", "2", "--yields",
                               "10,20"])                      # cached paths: fast
    assert edge.exit_code == 0 and "creases yield past 20 deg" in edge.stdout
    assert "(loading 2; rms at 10 deg" in edge.stdout and "edge of the grid solved (10, 20 deg)" in edge.stderr


def test_the_yield_profile_gives_no_standard_error_where_the_grid_cannot_tell():
    from rebo_fold.stiffness.physics.lab.calibrate import _GridFit, _yield_profile

    km = np.array([100.0, 200.0, 300.0, 400.0])

    def at(y: float, miss: float, s: float = 1.0) -> _GridFit:
        k = km * (1 + np.array([miss, -miss, miss, -miss]))
        return _GridFit(yield_deg=y, sheet=None, k_body=km, k_pred=k, k_meas=km, s=s, se_s=0.01, c=0.0, se_c=None,
                        fitted=("modulus",))

    sharp = _yield_profile([at(10, 0.2, 1.5), at(20, 0.01), at(30, 0.2, 0.7)], 2)
    s2 = 4 * 0.01 ** 2 / 2
    dchi2 = 4 * (0.2 ** 2 - 0.01 ** 2) / s2
    assert sharp.yield_se == pytest.approx(np.hypot(10 / np.sqrt(dchi2), 10 / np.sqrt(12)))
    assert sharp.log_modulus == pytest.approx(np.log(1.5) / np.sqrt(dchi2)) and not sharp.edge
    flat = _yield_profile([at(10, 0.01), at(20, 0.01), at(30, 0.0101)], 2)     # the yield changes nothing
    assert flat.yield_se is None and flat.unpinned == "20" and flat.edge


@pytest.mark.parametrize("extra, words", [
    (["--fit", "modulus,yield"], "second cone angle"),                    # one cone angle: refused at once
    (["--yields", "10,20"], "--yields"),                                   # a grid without a fitted yield
    (["--fit", "modulus,yield", "--yields", "20"], "--yields"),
    (["--fit", "modulus,yield", "--yields", "10,soft"], "--yields"),
    (["--fit", "modulus,yield", "--cycle", "0"], "--cycle"),
    (["--fit", "modulus,yield", "--sheet", "SOFT"], "crease_softening = 1"),
])
def test_a_yield_the_data_cannot_carry_is_refused(lab, worked_lab, tmp_path, extra, words):
    files = [str(lab / "n1.csv"), str(lab / "n2.csv"), str(lab / "n4.csv")]
    if "SOFT" in extra:                                   # two cone angles, a sheet whose yield does nothing
        (tmp_path / "soft.toml").write_text("[sheet]\nE_MPa = 3000\nnu = 0.3\nthickness = 0.2\n"
                                            "crease_width = 0.625\ncrease_factor = 0.04\ncrease_softening = 1.0\n")
        extra = [str(tmp_path / "soft.toml") if e == "SOFT" else e for e in extra]
        files = sorted(str(p) for p in worked_lab.glob("*.csv"))
    res = runner.invoke(app, ["calibrate", *files, *extra])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], res.stderr


def test_repeats_of_two_specimens_cannot_identify_three_constants(worked_lab, tmp_path):
    for i, name in enumerate(("b45n2", "b45n2", "b30n2", "b30n2")):
        for ext in ("csv", "toml"):
            (tmp_path / f"r{i}.{ext}").write_text((worked_lab / f"{name}.{ext}").read_text())
    res = runner.invoke(app, ["calibrate", *(str(tmp_path / f"r{i}.csv") for i in range(4)), "--fit",
                              "modulus,ends,yield"])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "2 distinct specimen(s)" in lines[0] and "3 constants" in lines[0], res.stderr


def test_the_fit_and_its_refusals_on_their_own():
    kb = np.array([1000.0, 500.0, 250.0])
    km = 1 / (1 / (1.2 * kb) + 0.5e-3)
    s, _, c, _, k = fit_constants(km, kb, ("modulus", "ends"))
    assert s == pytest.approx(1.2, rel=1e-10) and c == pytest.approx(0.5, rel=1e-9)
    np.testing.assert_allclose(k, km, rtol=1e-10)
    with pytest.raises(SpecError, match="cannot tell"):
        identifiable(np.array([500.0, 510.0, 490.0]), ("modulus", "ends"))
    with pytest.raises(SpecError, match="at least 3"):
        identifiable(np.array([500.0, 250.0]), ("modulus", "ends"))


@pytest.mark.parametrize("content, words", [
    ("a,b,c\nx,y,z\n", "rows of numbers"),
    ('"Time","Strain","Stress"\n' + "".join(f"{i},{i},{i}\n" for i in range(20)), "no stroke and force"),
    ('"Time","Extension","Load"\n"(s)","(furlong)","(N)"\n' + "".join(f"{i},{i},{i}\n" for i in range(20)),
     "unit"),
])
def test_unreadable_data_is_one_line_and_exit_2(tmp_path, content, words):
    (tmp_path / "t.csv").write_text(content)
    (tmp_path / "t.toml").write_text("[spring]\ncone_angle = 45\n")
    res = runner.invoke(app, ["calibrate", str(tmp_path / "t.csv"), "--fit", "modulus"])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], res.stderr


def test_a_test_without_its_spec_is_refused(tmp_path):
    (tmp_path / "t.csv").write_text("".join(f"{i},{i}\n" for i in range(20)))
    res = runner.invoke(app, ["calibrate", str(tmp_path / "t.csv")])
    assert res.exit_code == 2 and "t.toml" in res.stderr


def test_plan_writes_a_kit_that_identifies_both_constants(tmp_path):
    out = tmp_path / "kit"
    res = runner.invoke(app, ["calibrate", "--plan", "--out", str(out)])
    assert res.exit_code == 0, res.output
    manifest = json.loads((out / "manifest.json").read_text())
    paths = {f["path"] for f in manifest["files"]}
    assert "calibration-plan.md" in paths and any(p.endswith(".svg") for p in paths)
    specs = sorted((out / "specimens").glob("*.toml"))
    assert len(specs) == 6
    from rebo_fold.jobs.inputs import load_spec_file

    loaded = [load_spec_file(p) for p in specs]
    assert {s.n_layers for s in loaded} == {2, 4, 8} and {s.cone_angle for s in loaded} == {25.0, 45.0}
    plan = (out / "calibration-plan.md").read_text()
    assert "40 N" in plan and "rebo calibrate specimens/*.csv" in plan


def test_a_yield_whose_virtual_tests_fail_is_left_out_of_the_search_and_said(monkeypatch, tmp_path):
    """The grid goes on past a yield whose virtual test cannot be solved (the note says which and where it
    stopped); with fewer than two yields solved there is no profile, and one line says so."""
    from rebo_fold.fe.linear import SolveError
    from rebo_fold.stiffness.physics.lab import calibrate as lab_module

    strokes = np.linspace(0.0, 5.0, 51)

    def k_body(spec, y: float) -> float:       # N/m: a made-up law in which the yield changes the beta trend
        return 100.0 * spec.cone_angle ** (2.0 - abs(y - 20.0) / 20.0) / 30.0

    def virtual(tests, sheet, level, cycle, progress):
        y = sheet.crease_yield_deg
        if y in broken:
            raise SolveError("unit path", "no equilibrium", 1.25)
        return [(strokes, k_body(t.spec, y) * strokes / 1000.0) for t in tests], [5.0] * len(tests)

    monkeypatch.setattr(lab_module, "_virtual_tests", virtual)
    tests = [lab_module.LabTest(path=tmp_path / f"t{b}.csv", spec=ReboSpec(cone_angle=b, tuck=6.0), curve=None,
                                stiffness=1.2 * k_body(ReboSpec(cone_angle=b, tuck=6.0), 20.0) * (1 + e),
                                hookean_fraction=0.8)
             for b, e in ((25.0, 0.004), (35.0, -0.006), (45.0, 0.003))]
    broken = {40.0}
    cal = lab_module.calibrate(tests, fit=("modulus", "yield"), yields=(10.0, 20.0, 30.0, 40.0))
    assert cal.sheet.crease_yield_deg == 20.0 and cal.modulus_factor == pytest.approx(1.2, rel=0.01)
    assert [g["yield_deg"] for g in cal.yield_profile] == [10.0, 20.0, 30.0]
    assert any("left out of the yield search" in n and "40 deg (unit path: no equilibrium (last converged "
               "stroke 1.250 mm))" in n for n in cal.notes), cal.notes
    broken = {10.0, 30.0, 40.0}
    with pytest.raises(SpecError, match=r"yields: the virtual tests could be solved at 1 of the 4 crease yields"):
        lab_module.calibrate(tests, fit=("modulus", "yield"), yields=(10.0, 20.0, 30.0, 40.0))


def _record() -> tuple[np.ndarray, np.ndarray]:
    s = np.linspace(0.0, 5.0, 60)
    return s, np.maximum(s - 0.3, 0.0) * 7.0


def _machine(names: str = '"Time","Extension","Load"', sep: str = ",", comma: bool = False, preamble: str = "") -> str:
    s, f = _record()
    rows = [sep.join(f"{v:.4f}" for v in (0.1 * i, a, b)) for i, (a, b) in enumerate(zip(s, f))]
    if comma:
        rows = [r.replace(".", ",") for r in rows]
    return preamble + names + "\n" + sep.join(['"(s)"', '"(mm)"', '"(N)"']) + "\n" + "\n".join(rows) + "\n"


# what testing software writes: a preamble of its own lines, semicolons with decimal commas, UTF-16 either way
LAB_EXPORTS = {
    "instron-preamble": lambda: _machine(preamble="Test Method: Compression.msm\nSample ID: b45n2\n").encode(),
    "semicolon-decimal-comma": lambda: _machine('"Time";"Extension";"Load"', ";", comma=True).encode(),
    "tab-decimal-comma-german": lambda: _machine("Zeit\tStandardweg\tStandardkraft", "\t", comma=True).encode(),
    "utf16-le-bom": lambda: _machine(preamble="Test Method: Compression.msm\n").encode("utf-16"),
    "utf16-be-bom": lambda: b"\xfe\xff" + _machine().encode("utf-16-be"),
    "utf8-bom": lambda: b"\xef\xbb\xbf" + _machine().encode(),
}


@pytest.mark.parametrize("kind", sorted(LAB_EXPORTS))
def test_the_files_labs_really_export_are_read_as_the_same_record(tmp_path, kind):
    plain = tmp_path / "plain.csv"
    s, f = _record()
    plain.write_text("stroke_mm,force_N\n" + "".join(f"{a:.4f},{b:.4f}\n" for a, b in zip(s, f)))
    (tmp_path / f"{kind}.csv").write_bytes(LAB_EXPORTS[kind]())
    ref, got = read_curve(plain), read_curve(tmp_path / f"{kind}.csv")
    np.testing.assert_allclose(got.strokes, ref.strokes, atol=1e-12)
    np.testing.assert_allclose(got.forces, ref.forces, atol=1e-12)
    assert got.format.startswith("testing-machine CSV") and got.rows == len(s)


@pytest.mark.parametrize("content, words", [
    ('t\n"' + "x" * 200_000 + '"\n', "is not a CSV the toolkit reads"),                 # was exit 70
    ("\0" * 100_000, "NUL characters"),                                                   # was exit 70
    ("Extension (mm),Load (kN)\n" + "".join(f"{i},{i * 1e306}\n" for i in range(20)), "beyond the 1e+06 N"),
    ("stroke,force\n" + "".join(f"{i * 1e-320},{i}\n" for i in range(20)), "less than 0.001 mm"),   # LinAlgError
    ("Extension (m),Load (N)\n" + "".join(f"{i * 1e306},{i}\n" for i in range(20)), "beyond the 10000 mm"),
    ("stroke,force\n" + "".join(f"{i * 1e300},{i * 1e300}\n" for i in range(20)), "beyond"),
])
def test_a_hostile_record_is_one_line_and_no_warning(tmp_path, content, words):
    (tmp_path / "t.csv").write_text(content)
    (tmp_path / "t.toml").write_text("[spring]\ncone_angle = 45\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")                     # a RuntimeWarning before the error line fails here
        res = runner.invoke(app, ["calibrate", str(tmp_path / "t.csv"), "--fit", "modulus"])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], res.stderr
