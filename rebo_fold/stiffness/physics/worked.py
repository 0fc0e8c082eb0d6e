"""Worked creases: a fold moment that yields, and the test's first cycle against the later ones.

Folded paper and card are not elastic at their creases: a fold's moment
against its rotation is nonlinear and depends on how far the crease has been
worked (Pradier, Cavoret, Dureisseix, Jean-Mistral & Ville, "An experimental
study and model determination of the mechanical stiffness of paper folds",
J. Mech. Des. 138, 041401, 2016: a hinge with a nonlinear torsional spring;
Grey, Scarpa & Schenk, "Mechanics of paper-folded origami: a cautionary
tale", Mech. Res. Commun. 107, 103540, 2020: the folds' pseudo-plastic
behaviour).  The paper's own springs show it: the first compression was much
stiffer than the later ones, which repeat (SPEC.md, "cyclic test").

``CreaseLaw`` is the simplest law of that kind.  For a crease bent by ``phi``
(rad) from rest about its fold:

* **the virgin curve** is bilinear: ``M = k phi`` up to the yield rotation
  ``phi_y``, then ``M = k (phi_y + h (|phi| - phi_y))`` (``h`` the share of
  the stiffness left: saturation, ``h = 0`` a plateau);
* **a worked crease** unloads and reloads on the secant to the largest
  rotation ``kappa`` it has been through, ``M = phi M_virgin(kappa) / kappa``,
  and follows the virgin curve again past it (stiffness lost to damage, no
  permanent set: the paper's 5 % offset after 2000 cycles is creep, not
  modelled).

A crease spring here also bends its arc when its faces are pushed apart along
the chord or the bisector (``crease``: 57 % of the energy at rest, the fold 19-22 %),
and yielding is of the arc's material, so the law acts on all the bending
modes together: a crease's demand is the fold rotation that would store the
elastic energy of its fold, twist and opening modes, and all of them keep the
secant share of the demand's virgin curve (isotropic damage of the crease; the
chord mode's small stretching part softens with it).

Its constants are a sheet's (``Sheet.crease_yield_deg``, ``crease_softening``;
0 yield: elastic, every preset).  ``cycles`` drives a path solver through
loading, unloading and reloading under displacement control, so the first
cycle and the second can be compared.

Units: mm, N, N mm; rotations in radians inside, degrees in the sheet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import SpecError


@dataclass(frozen=True)
class CreaseLaw:
    """The worked crease's fold moment (see module doc)."""

    yield_rotation: float        # rad
    softening: float             # share of the elastic stiffness past yield

    @classmethod
    def of(cls, sheet) -> CreaseLaw | None:
        """The sheet's law, or None for an elastic crease."""
        if sheet.crease_yield_deg <= 0:
            return None
        return cls(math.radians(sheet.crease_yield_deg), sheet.crease_softening)

    def virgin(self, n: int) -> np.ndarray:
        """(n,) the worked rotation of creases as folded: their yield rotation (nothing lost yet)."""
        return np.full(n, self.yield_rotation)

    def envelope(self, a: np.ndarray) -> np.ndarray:
        """The virgin curve's moment over the elastic stiffness (rad) at rotation ``a`` >= 0."""
        y = self.yield_rotation
        return np.where(a <= y, a, y + self.softening * (a - y))

    def secant(self, worked: np.ndarray) -> np.ndarray:
        """The share of its stiffness a crease worked to ``worked`` (>= the yield rotation) keeps."""
        return self.envelope(worked) / worked


@dataclass(frozen=True)
class Branch:
    """One leg of a cycle: ``name`` ("load 1", "unload 1", ...), its strokes (mm) and forces (N) from the
    leg's start, the tangent dF/ds there (N/m) and the solver's points after it (``nonlinear.StrokePoint``)."""

    name: str
    strokes: np.ndarray
    forces: np.ndarray
    start_tangent: float = 0.0
    points: tuple = ()
    stopped: str = ""                    # why a loading turned back before its stroke, if it did
    jumps: tuple = ()                    # mm: strokes where a layer snapped on this leg

    def secant(self) -> float:
        """N/m: the force change over the stroke change of the leg."""
        return float((self.forces[-1] - self.forces[0]) / (self.strokes[-1] - self.strokes[0]) * 1000.0)


def cycles(solver, stroke: float, count: int = 2, steps: int = 20, first_step: float | None = None,
           strict: bool = True) -> list[Branch]:
    """Load the solver's spring from rest to ``stroke`` mm and back, ``count`` times, under displacement
    control, in steps of up to ``stroke / steps`` (each leg starting with ``first_step`` mm and growing
    while Newton converges quickly); each converged step is committed, so the creases remember how far
    they were worked.  Where a layer snaps (displacement control finds no equilibrium near the last one),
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


def reloaded(solver, stroke: float, cycle: int, steps: int = 40, first_step: float | None = None):
    """The ``cycle``-th loading from rest to ``stroke`` mm (after ``cycle - 1`` full cycles) as a
    ``NonlinearCurve``: its tangent at rest is the worked spring's, its ``designed_stiffness`` the virgin
    one (what the virtual test scales by)."""
    import time

    from .nonlinear import NonlinearCurve, path_events

    refuse_relaxed(solver.system.sheet, cycle)
    t0 = time.perf_counter()
    legs = cycles(solver, stroke, count=cycle, steps=steps, first_step=first_step, strict=False)
    leg = legs[-2]                                           # the last loading
    turned = next((b.stopped for b in legs if b.stopped), "")
    bif, limit = path_events(leg.points)
    return NonlinearCurve(points=leg.points, initial_stiffness=leg.start_tangent, first_bifurcation=bif,
                          limit_point=limit, target=float(stroke), mesh={**solver.mesh_facts(), "cycle": cycle},
                          stopped=turned and f"{turned}: the creases were worked to there",
                          seconds=time.perf_counter() - t0,
                          designed_stiffness=legs[0].start_tangent, jumps=leg.jumps)


def refuse_relaxed(sheet, cycle: int) -> None:
    """A later cycle of relaxed creases is refused: the worked, self-stressed spring takes a set whose new
    rest length is not solved for yet."""
    if cycle > 1 and sheet.crease_relaxation > 0 and sheet.crease_yield_deg > 0:
        raise SpecError("cycle", f"= {cycle} of creases that are relaxed and yield: the worked spring takes a "
                        "set whose rest length is not solved for yet", "cycle = 1, or crease_relaxation = 0")


__all__ = ["Branch", "CreaseLaw", "cycles", "refuse_relaxed", "reloaded"]
