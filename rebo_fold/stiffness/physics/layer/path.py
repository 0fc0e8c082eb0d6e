"""The nonlinear path of one REBO layer: its mesh, sheet and the test rig on ``fe.path.PathSolver``.

The plate moves the top ring down by the stroke (rotations and twist held, the
bottom ring held).  A sheet whose creases have relaxed (``Sheet.crease_relaxation``)
starts from its self-stressed rest state (``relaxation``); a sheet whose creases
yield has the yielding crease law (``Sheet.crease_law``, ``worked``); ply contact
is ``plies``.  Units: mm, N, N/m.
"""

from __future__ import annotations

from functools import partial

from ....errors import SpecError
from ....fe.path import NonlinearCurve, PathSolver
from .assemble import Rig, System


def layer_path_solver(system: System, contact=None) -> PathSolver:
    """The path solver of a layer's system under the test rig (the bottom ring held, the top ring on the
    plate), with ``contact`` (``plies.ply_contact``) or none."""
    if system.rig != Rig():
        raise SpecError("rig", "the path-following solve holds the plate's twist and clamps the ends",
                        "twist = held")
    m = system.mesh
    rest = None
    if system.sheet.crease_relaxation > 0:
        from .relaxation import relaxed_rest

        rest = partial(relaxed_rest, relaxation=system.sheet.crease_relaxation)
    return PathSolver(system, m.ring(0), m.ring(2 * m.spec.n_layers), contact, rest=rest,
                      facts={"level": m.level})


def path_solver(spec, level: int, sheet, contact: bool = False) -> PathSolver:
    """The path solver of one layer spec on a mesh of ``level``, with ply contact when ``contact``."""
    from .mesh import build_mesh

    system = System(build_mesh(spec, level), sheet)
    plies = None
    if contact:
        from .plies import ply_contact

        plies = ply_contact(system.mesh, sheet.thickness)
    return layer_path_solver(system, plies)


def path_solve(spec, level: int, sheet, stroke: float, *, steps: int = 20, contact: bool = False,
               progress=None, max_seconds: float | None = None, strict: bool = True,
               first_step: float | None = None, arc: bool = False) -> NonlinearCurve:
    """The nonlinear force-stroke path of one layer spec (see module doc); ``arc`` follows it by arc-length
    continuation instead (``PathSolver.solve_arc``: past snap-backs; ``steps`` sets the arc step)."""
    solver = path_solver(spec, level, sheet, contact)
    if arc:
        return solver.solve_arc(stroke, steps=steps)
    return solver.solve(stroke, steps=steps, progress=progress, max_seconds=max_seconds, strict=strict,
                        first_step=first_step)


__all__ = ["layer_path_solver", "path_solve", "path_solver"]
