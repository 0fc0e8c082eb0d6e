"""Worked creases of a REBO sheet: the test's first cycle against the later ones.

Folded paper and card are not elastic at their creases: a fold's moment
against its rotation is nonlinear and depends on how far the crease has been
worked (Pradier, Cavoret, Dureisseix, Jean-Mistral & Ville, "An experimental
study and model determination of the mechanical stiffness of paper folds",
J. Mech. Des. 138, 041401, 2016: a hinge with a nonlinear torsional spring;
Grey, Scarpa & Schenk, "Mechanics of paper-folded origami: a cautionary
tale", Mech. Res. Commun. 107, 103540, 2020: the folds' pseudo-plastic
behaviour).  The paper's own springs show it: the first compression was much
stiffer than the later ones, which repeat (SPEC.md, "cyclic test").

``fe.creases.YieldingCrease`` is the simplest law of that kind (``Sheet.crease_law``).  For a crease bent by ``phi``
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
the chord or the bisector (``fe.creases.ArcCrease``: 57 % of the energy at rest, the fold 19-22 %),
and yielding is of the arc's material, so the law acts on all the bending
modes together: a crease's demand is the fold rotation that would store the
elastic energy of its fold, twist and opening modes, and all of them keep the
secant share of the demand's virgin curve (isotropic damage of the crease; the
chord mode's small stretching part softens with it).

Its constants are a sheet's (``Sheet.crease_yield_deg``, ``crease_softening``;
0 yield: elastic, every preset).  ``fe.cycles.cycles`` drives a path solver through
loading, unloading and reloading under displacement control; ``reloaded`` is the
loading a virtual test records after the earlier cycles.

Units: mm, N, N mm; rotations in radians inside, degrees in the sheet.
"""

from __future__ import annotations

from ....errors import SpecError


def reloaded(solver, stroke: float, cycle: int, steps: int = 40, first_step: float | None = None):
    """The ``cycle``-th loading from rest to ``stroke`` mm (after ``cycle - 1`` full cycles) as a
    ``NonlinearCurve``: its tangent at rest is the worked spring's, its ``designed_stiffness`` the virgin
    one (what the virtual test scales by)."""
    import time

    from ....fe.cycles import cycles
    from ....fe.path import NonlinearCurve, path_events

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


__all__ = ["refuse_relaxed", "reloaded"]
