"""Derived geometry of a REBO: the closed-form relations of the paper
(Chen et al., arXiv 1910.13584) and the exact n-gon rule of docs/pattern.md.

Everything here is in radians and millimetres.  ``Geometry`` collects every
derived quantity of one spec; the free functions are the formulas, so the
spec validation and the inverse solvers can use them on plain numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def theta_exact(n_sides: int, beta: float) -> float:
    """Apex angle of the developed trapezoid of a regular n-gon frustum."""
    return 2.0 * math.atan(math.tan(math.pi / n_sides) * math.cos(beta))


def theta_paper(n_sides: int, beta: float) -> float:
    """The paper's circular-cone limit theta = 2 pi cos(beta) / n."""
    return 2.0 * math.pi * math.cos(beta) / n_sides


def side_drop(n_sides: int, layer_height: float, beta: float) -> float:
    """How much shorter the smaller polygon side is than the larger one (exact)."""
    return layer_height * math.tan(math.pi / n_sides) / math.tan(beta)


def smallest_feasible_beta(n_sides: int, layer_height: float, base_side: float,
                           min_small_side: float) -> float:
    """The cone angle at which the smaller side equals ``min_small_side``."""
    drop = base_side - min_small_side
    if drop <= 0:
        return math.pi / 2
    return math.atan(layer_height * math.tan(math.pi / n_sides) / drop)


@dataclass(frozen=True)
class Geometry:
    """Every derived quantity of one spec (mm, radians)."""

    n_sides: int
    n_layers: int
    layer_height: float
    beta: float
    base_side: float
    tuck: float
    glue_tab: float
    theta: float            # apex angle of the trapezoid used to lay out the pattern
    theta_exact: float      # the isometric value, whatever rule drew the pattern
    alpha: float            # diagonal crease angle from horizontal, (pi - theta) / 2
    l1: float               # slant height of one half-layer, dz / (2 sin beta)
    c: float                # horizontal run of a diagonal crease, l1 cot(alpha)
    c_exact: float          # the same under the exact rule (true frustum)

    @property
    def h(self) -> float:
        """Height of one layer in the flat pattern, dz csc(beta)."""
        return 2.0 * self.l1

    @property
    def fin(self) -> float:
        """Width of one ply of the tuck fin at the layer boundary (tuck / 2)."""
        return self.tuck / 2.0

    @property
    def column_width(self) -> float:
        return self.base_side + self.tuck

    @property
    def small_side(self) -> float:
        """Smaller polygon side of the true frustum (mm)."""
        return self.base_side - 2.0 * self.c_exact

    @property
    def small_side_drawn(self) -> float:
        """Smaller side implied by the drawn pattern (differs under the paper rule)."""
        return self.base_side - 2.0 * self.c

    @property
    def rest_length(self) -> float:
        return self.n_layers * self.layer_height

    @property
    def sheet_width(self) -> float:
        """Flat sheet width: n columns plus the glue tab (mm)."""
        return self.n_sides * self.column_width + self.glue_tab

    @property
    def sheet_height(self) -> float:
        return self.n_layers * self.h

    @property
    def circumradius(self) -> float:
        """Circumradius of the larger polygon (layer boundaries)."""
        return self.base_side / (2.0 * math.sin(math.pi / self.n_sides))

    @property
    def waist_circumradius(self) -> float:
        return self.small_side / (2.0 * math.sin(math.pi / self.n_sides))

    @property
    def apothem(self) -> float:
        return self.base_side / (2.0 * math.tan(math.pi / self.n_sides))

    @property
    def waist_apothem(self) -> float:
        return self.small_side / (2.0 * math.tan(math.pi / self.n_sides))

    @property
    def glue_tab_limit(self) -> float:
        """Widest glue tab that crosses no diagonal crease of the first column."""
        return self.base_side + self.fin - self.c

    @property
    def outer_radius(self) -> float:
        """Largest distance of the folded sheet from the axis: the fin tips at
        the layer boundaries, which stand ``fin`` beyond the polygon corners."""
        return math.hypot(self.apothem, self.base_side / 2.0 + self.fin)
