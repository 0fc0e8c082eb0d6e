"""Small specs over the feasible grid the fold3d tests walk (n_sides 3..12, beta lowest..60, tuck 0 and > 0)."""

from __future__ import annotations

import math

from rebo_fold.pattern import geometry as g
from rebo_fold.pattern.spec import ReboSpec

SIDES = (3, 4, 6, 9, 12)
TUCKS = (0.0, 4.0)


def lowest_beta(n: int, base_side: float = 20.0, dz: float = 10.0, thickness: float = 0.2) -> float:
    """Just above the smallest cone angle that still folds (smaller side > 2 t)."""
    beta = math.degrees(g.smallest_feasible_beta(n, dz, base_side, 2 * thickness))
    return math.ceil(beta * 10) / 10 + 0.5


def make(n: int, beta: float, tuck: float, *, layers: int = 2, thickness: float = 0.2,
         theta_rule: str = "exact", base_side: float = 20.0) -> ReboSpec:
    probe = ReboSpec(n_sides=n, cone_angle=beta, tuck=tuck, base_side=base_side, n_layers=layers,
                     thickness=thickness, glue_tab=1.0, theta_rule=theta_rule)
    return probe.replace(glue_tab=min(4.0, 0.9 * probe.geometry.glue_tab_limit))


def grid(thickness: float = 0.2, theta_rule: str = "exact") -> list[ReboSpec]:
    out = []
    for n in SIDES:
        lo = lowest_beta(n, thickness=thickness)
        for beta in (lo, (lo + 60.0) / 2, 60.0):
            for tuck in TUCKS:
                out.append(make(n, beta, tuck, thickness=thickness, theta_rule=theta_rule))
    return out


def label(spec: ReboSpec) -> str:
    return f"n{spec.n_sides}-b{spec.cone_angle:.1f}-t{spec.tuck:g}"
