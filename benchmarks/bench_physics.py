"""Physics stiffness benchmarks: print a table; never asserts on time.

Run: python benchmarks/bench_physics.py
Goals (issue 11): small-strain K of the 8-layer hexagonal specimen at the
converged mesh under 2 s and its full force-stroke curve under 20 s on this
2-core machine; OpenSees' time for the same K; time growing near-linearly
with the number of nodes (layers, sides).
"""

from __future__ import annotations

import time

from timing import print_goal_table, timed

from rebo_fold.fe.linear import Factor, _partition, linear_stiffness
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.layer.assemble import System
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.layer.solve import CONVERGED_LEVEL, layer_stiffness
from rebo_fold.stiffness.physics.layer.stroke import physics_force_stroke
from rebo_fold.stiffness.physics.model import PhysicsModel
from rebo_fold.stiffness.physics.sheets import calibration


def steps(spec: ReboSpec, level: int, sheet) -> dict[str, float]:
    """Wall time of each step of one linear solve."""
    out = {}
    t0 = time.perf_counter()
    mesh = build_mesh(spec, level)
    out["mesh"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    system = System(mesh, sheet)
    out["springs+rig"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    K, d, idx = _partition(system)
    out["assembly"] = time.perf_counter() - t0
    Kff = K[idx][:, idx]
    t0 = time.perf_counter()
    f = Factor(Kff)
    out["factorisation"] = time.perf_counter() - t0
    b = -K[idx, d].toarray().ravel()
    t0 = time.perf_counter()
    f.solve(b)
    out["back-substitution"] = time.perf_counter() - t0
    out.update(nodes=mesh.n_nodes, dofs=len(idx), backend=f.backend)
    return out


def main() -> None:
    sheet = calibration.load_fit().sheet
    spec = calibration.specimen(35.0)
    rows = []
    for level in (3, CONVERGED_LEVEL):
        s = steps(spec, level, sheet)
        for key in ("mesh", "springs+rig", "assembly", "factorisation", "back-substitution"):
            rows.append((f"level {level}: {key} ({s['nodes']} nodes, {s['dofs']} DOFs, {s['backend']})",
                         s[key], None, ""))
    from rebo_fold.stiffness.physics import model as model_mod

    def fresh(level):
        model_mod._solve_level.cache_clear()
        return layer_stiffness(spec, sheet, level=level)

    t, r = timed(lambda: fresh("fast"), repeat=2)
    rows.append((f"K, 8-layer hexagon, fast = {r.method}, condensed: {r.stiffness:.1f} N/m", t, 2.0, r.describe()))
    t, r6 = timed(lambda: fresh(CONVERGED_LEVEL), repeat=1)
    rows.append((f"K, 8-layer hexagon, level {CONVERGED_LEVEL}, condensed: {r6.stiffness:.1f} N/m", t, 2.0,
                 r6.describe()))

    def direct(level):
        system = System(build_mesh(spec, level), sheet)
        lin = linear_stiffness(system)
        system.energy_split(lin.u_red)
        return lin

    for level in (3, CONVERGED_LEVEL):
        t, lin = timed(lambda level=level: direct(level), repeat=1)
        rows.append((f"K, level {level}, direct sparse solve of the whole mesh: {lin.stiffness:.1f} N/m", t, None,
                     "the same K to round-off"))
    model_mod._solve_level.cache_clear()
    t, c = timed(lambda: physics_force_stroke(spec, PhysicsModel(sheet=sheet)), repeat=1)
    rows.append(("force-stroke curve (physics slope + stack model)", t, 20.0, f"usable {c.usable_stroke:.1f} mm"))
    model_mod._solve_level.cache_clear()
    t, c = timed(lambda: physics_force_stroke(spec, PhysicsModel(sheet=sheet), bifurcation=True), repeat=1)
    rows.append(("  ... with the linearised buckling check", t, 20.0,
                 f"first bifurcation at {c.bifurcation_stroke:.1f} mm"))
    from rebo_fold.stiffness.physics.layer.path import path_solve

    for layers, level, stroke in ((1, 1, 9.2), (1, 2, 9.2), (2, 2, 6.0)):
        sp_ = calibration.specimen(45.0).replace(n_layers=layers)
        t, pc = timed(lambda sp_=sp_, level=level, stroke=stroke: path_solve(sp_, level, sheet, stroke, contact=True,
                                                                              strict=False), repeat=1)
        lim = f"limit {pc.limit_point[1]:.1f} N at {pc.limit_point[0]:.2f} mm" if pc.limit_point else "no limit"
        rows.append((f"nonlinear path, 45 deg, {layers} layer(s), level {level} ({pc.mesh['dofs']} DOFs), to "
                     f"{stroke:g} mm with ply contact", t, 20.0 if layers == 8 else None,
                     f"{len(pc.points)} steps, reached {pc.reached:.2f} mm, {lim}"))
    try:
        from rebo_fold.stiffness.physics.layer.reference_fe import reference_stiffness

        for level in (3, CONVERGED_LEVEL):
            system = System(build_mesh(spec, level), sheet)
            k = linear_stiffness(system).stiffness
            for element in ("ShellDKGT", "ASDShellT3"):
                ref = reference_stiffness(system, element)
                rows.append((f"OpenSees {element}, level {level}: {ref.stiffness:.1f} N/m "
                             f"({100 * (ref.stiffness / k - 1):+.2g} % vs this model, same mesh)",
                             ref.seconds, None, ""))
    except Exception as exc:                       # the fe extra is optional outside CI
        rows.append((f"OpenSees not run: {exc}", float("nan"), None, ""))
    from rebo_fold.stiffness import design
    from rebo_fold.stiffness.physics.design import scaling

    model_mod._solve_level.cache_clear()
    scaling._surrogate.cache_clear()
    t, res = timed(lambda: design(3000.0, model=PhysicsModel(sheet=sheet)), repeat=1)
    rows.append((f"design(3000 N/m, physics), cold caches: {len(res.designs)} designs", t, None,
                 f"best {res.best.spec.n_sides} sides, {res.best.stiffness:.0f} N/m"))
    from rebo_fold.stiffness.physics.layer.condense import condensed_stiffness

    for n_layers in (2, 4, 8, 16):
        sp_ = spec.replace(n_layers=n_layers)
        s = steps(sp_, 3, sheet)
        total = sum(s[k] for k in ("mesh", "springs+rig", "assembly", "factorisation", "back-substitution"))
        t, _ = timed(lambda sp_=sp_: condensed_stiffness(sp_, 3, sheet), repeat=1)
        rows.append((f"growth: {n_layers:2d} layers, level 3 ({s['nodes']} nodes): direct / condensed", total, None,
                     f"{1e6 * total / s['nodes']:.0f} / {1e6 * t / s['nodes']:.0f} us/node (condensed {t:.2f} s)"))
    for n_sides in (4, 6, 8, 12):
        sp_ = spec.replace(n_sides=n_sides, cone_angle=45.0)
        s = steps(sp_, 3, sheet)
        total = sum(s[k] for k in ("mesh", "springs+rig", "assembly", "factorisation", "back-substitution"))
        t, _ = timed(lambda sp_=sp_: condensed_stiffness(sp_, 3, sheet), repeat=1)
        rows.append((f"growth: {n_sides:2d} sides, level 3 ({s['nodes']} nodes): direct / condensed", total, None,
                     f"{1e6 * total / s['nodes']:.0f} / {1e6 * t / s['nodes']:.0f} us/node (condensed {t:.2f} s)"))
    print_goal_table(rows)


if __name__ == "__main__":
    main()
