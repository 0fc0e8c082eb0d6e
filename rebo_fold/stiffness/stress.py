"""Stress-strain view of a spring, as the paper plots it.

Stress uses the paper's effective hexagonal area ``A = 3*sqrt(3)*(a_o - b_o)^2``
and strain the real rest length ``n_layers * layer_height``.  For a double
layer ``a_o, b_o`` are the outer layer's (the paper's subscript o).  Under
reading B (a = base side, b = tuck) ``a - b`` is not a side of the folded
polygon; the formula is kept exactly so that numbers compare with the paper's
plots, and the modulus it gives is an *effective* one, not a material constant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..pattern.spec import ReboSpec


def outermost(design: Any) -> ReboSpec:
    return design.outer if hasattr(design, "outer") else design


def effective_area(design: Any) -> float:
    """The paper's A = 3 sqrt(3) (a_o - b_o)^2 in mm^2."""
    spec = outermost(design)
    return 3.0 * math.sqrt(3.0) * (spec.base_side - spec.tuck) ** 2


@dataclass(frozen=True)
class StressStrain:
    """Effective stress-strain numbers of a spring (mm^2, mm, kPa)."""

    area_mm2: float
    rest_length_mm: float
    stiffness_N_per_m: float

    @property
    def modulus_kPa(self) -> float:
        """E_eff = K L0 / A (N/m * m / m^2 = Pa), in kPa."""
        return self.stiffness_N_per_m * (self.rest_length_mm * 1e-3) / (self.area_mm2 * 1e-6) * 1e-3

    def strain(self, stroke_mm: np.ndarray | float) -> np.ndarray:
        return np.asarray(stroke_mm, dtype=float) / self.rest_length_mm

    def stress_kPa(self, force_N: np.ndarray | float) -> np.ndarray:
        return np.asarray(force_N, dtype=float) / (self.area_mm2 * 1e-6) * 1e-3

    def to_dict(self) -> dict[str, Any]:
        return {"effective_area_mm2": self.area_mm2, "rest_length_mm": self.rest_length_mm,
                "effective_modulus_kPa": self.modulus_kPa,
                "area_formula": "A = 3*sqrt(3)*(a_o - b_o)^2 (paper), a_o = base_side, b_o = tuck of the outer layer"}


def stress_strain(design: Any, stiffness: float) -> StressStrain:
    spec = outermost(design)
    return StressStrain(effective_area(design), spec.geometry.rest_length, float(stiffness))
