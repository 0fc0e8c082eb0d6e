"""The paper's test done virtually, and calibration from a lab's tests: print a table; never asserts on time.

Run: python benchmarks/bench_protocol.py
Goals (issue 18): the 8-layer virtual test under 1 minute at the coarse level and under 10 minutes at a finer
one; the chain of one-layer units against a full three-layer path; `rebo calibrate` on three tests (and its
yield fit on three second loadings); the rest state of relaxed creases and the cycles of worked ones.
"""

from __future__ import annotations

import math
from pathlib import Path

from timing import print_goal_table, timed

from rebo_fold.stiffness.physics.lab.protocol import FIRST_STEP, chain, hookean_fit, unit_path, virtual_test
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets import calibration

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def main() -> None:
    model = PhysicsModel()
    sheet = model.sheet
    rows = []
    # 45 deg: no unit snaps back; 25 deg: each unit snaps 10 times on its way to solid (nonlinear.solve(jumps));
    # 20 deg: the largest unit mesh of the law's specimens
    for beta, level, goal in ((45.0, 1, 60.0), (45.0, 2, 600.0), (35.0, 1, 60.0), (25.0, 1, 60.0), (20.0, 1, 60.0)):
        unit_path.cache_clear()
        t, vt = timed(lambda beta=beta, level=level: virtual_test(calibration.specimen(beta), model, level=level),
                      repeat=1)
        rows.append((f"virtual test, 8-layer specimen {beta:g} deg, level {level}", t, goal,
                     f"K {vt.fit.slope:.0f} N/m over {vt.fit.fraction:.0%} (tangent {vt.model_stiffness:.0f}); "
                     f"{vt.stopped}"))
    # the chain of one-layer units against the full three-layer path, both on level 1, unscaled
    three = calibration.specimen(45.0).replace(n_layers=3)
    unit_path.cache_clear()
    t1, one = timed(lambda: unit_path(three.replace(n_layers=1), 1, sheet, 8.8), repeat=1)
    c = chain(one.strokes, one.forces, 3, spread=0.0, force_limit=math.inf)
    from rebo_fold.stiffness.physics.layer.path import path_solve

    travel = 3 * 8.8
    t3, full = timed(lambda: path_solve(three, 1, sheet, travel, contact=True, strict=False, steps=60,
                                        first_step=travel * FIRST_STEP), repeat=1)
    fit_c = hookean_fit(c.strokes, c.forces, travel)
    fit_f = hookean_fit(full.strokes[: full.monotone], full.forces[: full.monotone], travel)
    peak_c = float(c.forces.max())
    peak_f = full.limit_point[1] if full.limit_point else float(full.forces.max())
    rows.append(("chain of 3 one-layer units (level 1)", t1, None,
                 f"tangent {one.initial_stiffness / 3:.0f} N/m, Hookean K {fit_c.slope:.0f} over "
                 f"{fit_c.fraction:.0%}, first peak {peak_c:.1f} N"))
    rows.append((f"full three-layer path (level 1, {full.mesh['dofs']} DOFs)", t3, None,
                 f"tangent {full.initial_stiffness:.0f} N/m, Hookean K {fit_f.slope:.0f} over {fit_f.fraction:.0%}, "
                 f"first peak {peak_f:.1f} N; chain/full: tangent "
                 f"{one.initial_stiffness / 3 / full.initial_stiffness:.2f}, peak {peak_c / peak_f:.2f}"))
    from rebo_fold.stiffness.physics.design.uncertainty import interval
    from rebo_fold.stiffness.physics.layer.solve import _solve_level, layer_stiffness

    spec = calibration.specimen(35.0)
    for level in ("fast", 3):
        _solve_level.cache_clear()
        result = layer_stiffness(spec, sheet, level=level)
        t, iv = timed(lambda result=result: interval(result), repeat=1)
        rows.append((f"interval of a K, 8-layer specimen 35 deg, level {level}", t, None,
                     f"+-{iv.total:.0%} ({'levels already solved' if level == 'fast' else 'solves level 2'})"))
    from rebo_fold.stiffness.physics.layer.path import path_solver

    for beta in (25.0, 45.0):        # the self-stressed rest state of relaxed creases (r = 0.5), one layer
        solver = path_solver(calibration.specimen(beta).replace(n_layers=1), 1,
                             sheet.replace(crease_relaxation=0.5), contact=True)
        t, rest = timed(solver.rest_state, repeat=1)
        rows.append((f"rest state of relaxed creases, one layer {beta:g} deg, level 1", t, None,
                     f"+{rest.change:.3f} mm, {rest.iterations} Newton iterations"))
    from rebo_fold.fe.cycles import cycles

    worked = sheet.replace(crease_yield_deg=10.0, crease_softening=0.1)
    for beta in (25.0, 45.0):        # worked creases: two cycles of one layer to a quarter of its travel
        solver = path_solver(calibration.specimen(beta).replace(n_layers=1), 1, worked, contact=True)
        t, legs = timed(lambda solver=solver: cycles(solver, 2.2, count=2, steps=24, first_step=0.0044), repeat=1)
        rows.append((f"two cycles of worked creases (yield 10 deg), one layer {beta:g} deg, level 1", t, None,
                     f"{sum(len(leg.points) for leg in legs)} steps; second loading's tangent at rest "
                     f"{legs[2].start_tangent / legs[0].start_tangent:.2f} of the first's"))
    unit_path.cache_clear()
    t, vt = timed(lambda: virtual_test(calibration.specimen(45.0), PhysicsModel(sheet=worked), cycle=2), repeat=1)
    rows.append(("virtual test, cycle 2 of worked creases, 8-layer specimen 45 deg, level 1", t, None,
                 f"K {vt.fit.slope:.0f} N/m over {vt.fit.fraction:.0%} (tangent {vt.model_stiffness:.0f})"))
    tests = [EXAMPLES / "lab_tests" / f"n{n}.csv" for n in (1, 2, 4)]
    if all(p.is_file() for p in tests):
        from rebo_fold import jobs

        unit_path.cache_clear()
        t, res = timed(lambda: jobs.calibrate(tests), repeat=1)
        cal = res.report["calibration"]
        rows.append(("rebo calibrate, 3 synthetic tests (examples/lab_tests)", t, None,
                     f"factor {cal['modulus_factor']:.3f} (made with 1.25), ends {cal['end_compliance_mm_per_N']:.3f} "
                     f"mm/N (0.5)"))
    rows.append(worked_kit_row(worked))
    print_goal_table(rows, digits=1)


def worked_kit_row(worked) -> tuple:
    """`rebo calibrate --fit modulus,yield --cycle 2` on three synthetic second loadings (45 deg x 2 and 4
    layers, 30 deg x 2; made with factor 1.3 and a 20 deg yield), grid 10/20/30, from cold caches."""
    import tempfile

    from rebo_fold import jobs
    from rebo_fold.pattern.spec import ReboSpec
    from rebo_fold.stiffness.physics.lab.calibrate import synthetic_record

    with tempfile.TemporaryDirectory() as folder:
        files = []
        for beta, n in ((45.0, 2), (45.0, 4), (30.0, 2)):
            spec = ReboSpec(n_layers=n, cone_angle=beta, tuck=6.0)
            x, f = synthetic_record(spec, 1.3, 0.0, base=worked.replace(crease_yield_deg=20.0), cycle=2)
            path = Path(folder) / f"b{beta:g}n{n}.csv"
            path.write_text("".join(f"{a:.5f},{b:.5f}\n" for a, b in zip(x, f)))
            path.with_suffix(".toml").write_text(f"[spring]\ncone_angle = {beta}\ntuck = 6.0\nn_layers = {n}\n")
            files.append(path)
        unit_path.cache_clear()
        t, res = timed(lambda: jobs.calibrate(files, fit="modulus,yield", cycle=2, yields="10,20,30"), repeat=1)
    cal = res.report["calibration"]
    return ("rebo calibrate --fit modulus,yield --cycle 2, 3 tests, 3 yields", t, None,
            f"yield {cal['crease_yield_deg']:g} deg +- {cal['crease_yield_deg_se']:.1f} (made with 20), factor "
            f"{cal['modulus_factor']:.3f} (1.3)")


if __name__ == "__main__":
    main()
