"""Load cycles under displacement control: loading, unloading and reloading a path solver, leg by leg.

What a cyclic test machine does: so a first cycle and a second can be compared (creases whose law
remembers, ``creases.YieldingCrease``, are softer on the second).  Units: mm, N, N/m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from .path import PathSolver


@dataclass(frozen=True)
class Branch:
    """One leg of a cycle: ``name`` ("load 1", "unload 1", ...), its strokes (mm) and forces (N) from the
    leg's start, the tangent dF/ds there (N/m) and the solver's points after it (``StrokePoint``)."""

    name: str
    strokes: np.ndarray
    forces: np.ndarray
    start_tangent: float = 0.0
    points: tuple = ()
    stopped: str = ""                    # why a loading turned back before its stroke, if it did
    jumps: tuple = ()                    # mm: strokes where the shell snapped on this leg

    def secant(self) -> float:
        """N/m: the force change over the stroke change of the leg."""
        return float((self.forces[-1] - self.forces[0]) / (self.strokes[-1] - self.strokes[0]) * 1000.0)


def cycles(solver: PathSolver, stroke: float, count: int = 2, steps: int = 20, first_step: float | None = None,
           strict: bool = True) -> list[Branch]:
    """Load the solver's spring from rest to ``stroke`` mm and back, ``count`` times, under displacement
    control, in steps of up to ``stroke / steps`` (each leg starting with ``first_step`` mm and growing
    while Newton converges quickly); each converged step is committed, so the creases remember how far
    they were worked.  Where the shell snaps (displacement control finds no equilibrium near the last one),
    it jumps to the stable state it falls into, as on the test machine (``PathSolver._walk``), loading and
    unloading alike.  A leg that cannot go on even so raises ``SolveError`` naming it and the last stroke;
    with ``strict`` False a loading turns back there instead, saying so, and the later cycles turn at that
    stroke too."""
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise SpecError("count", f"= {count!r} cycles must be a whole number >= 1", "count = 2")
    x, R, f, K, lu, k0 = solver._at_rest(stroke)
    state, scale, ds_max = (x, R, f, K, lu), abs(k0) * stroke, stroke / steps
    s, tangent = 0.0, k0 * 1e3
    out: list[Branch] = []
    for i in range(1, count + 1):
        for name, goal in ((f"load {i}", stroke), (f"unload {i}", 0.0)):
            walk = solver._walk(state, s, goal, ds_max, scale, first_step=first_step, jumps=True,
                                strict=strict or goal == 0.0, name=name)
            why = ""
            if walk.stopped:
                why = f"{name} stopped ({walk.stopped}) and turned back there"
                stroke = walk.stroke
            start_force = float(solver.stroke_dir @ state[2])
            strokes = [s] + [p.stroke for p in walk.points]
            forces = [start_force] + [p.force for p in walk.points]
            out.append(Branch(name, np.array(strokes), np.array(forces), tangent, tuple(walk.points), why,
                              tuple(walk.jumps)))
            state, s = walk.state, walk.stroke
            tangent = walk.points[-1].tangent if walk.points else tangent
    return out



__all__ = ["Branch", "cycles"]
