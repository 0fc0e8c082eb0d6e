"""Force-stroke curve: a Hookean region, a short lock-up, then the solid stack.

Compressed fully, every half-layer lies flat and the sheets stack.  The stack
is as high as its thickest column, so plies are counted where they pile up
most: at the seam corner one half-layer holds the panel's outer ply, the
corner fin's inner ply (fins are double-ply: the fin is folded 180 degrees
onto the face -- a triangle when tuck = 0, so it is there for every tuck) and
the glue tab glued under the face: 3 plies.  Hence

    stack height = 2 * n_layers * 3 * thickness       (8 layers of 0.2 mm: 9.6 mm)

(transfer tape not counted).  Concentric layers stack side by side, so a double
spring's stack is the higher of its two.

Regions (stroke x from the rest length, mm):

* Hookean, ``0 <= x <= x_u``: F = K x.  ``x_u = hookean_fraction * (L0 - stack)``;
  the paper reports Hookean behaviour over "well over 2/3" of the stroke; the
  default 0.8 is this toolkit's assumption, exposed as a parameter.
* lock-up, ``x_u < x < x_s = L0 - stack``: the tangent stiffness grows
  geometrically from K to the solid stiffness, so F and dF/dx are continuous.
* solid, ``x >= x_s``: the stack itself, K_solid = E_stack * A / stack height with
  the paper's effective area A and an order-of-magnitude through-thickness
  modulus of a compacted sheet stack (100 MPa by default; it only sets how
  steep the wall is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecError
from ..pattern.spec import ReboSpec
from ..tolerances import TOL
from .model import PAPER_LAW, StiffnessModel, predict
from .stress import effective_area

HOOKEAN_FRACTION = 0.8
STACK_MODULUS_MPA = 100.0
PLIES = {"panel (outer ply of the fin)": 1, "fin inner ply (fins are double-ply)": 1, "glue tab at the seam": 1}


def plies_per_half_layer(spec: ReboSpec) -> int:
    """Sheets piled up at the thickest column of one flattened half-layer (see module doc)."""
    return sum(PLIES.values())


def stack_height(design: Any) -> float:
    """Height (mm) of the fully compressed stack of a single or double spring."""
    specs = design.parts().values() if hasattr(design, "parts") else [design]
    return max(2 * s.n_layers * plies_per_half_layer(s) * s.thickness for s in specs)


@dataclass(frozen=True)
class ForceStrokeCurve:
    """Axial force (N) against compression stroke (mm) of one spring."""

    stiffness: float          # N/m, the Hookean stiffness
    rest_length: float        # mm
    stack_height: float       # mm
    solid_stiffness: float    # N/m of the compressed stack
    hookean_fraction: float = HOOKEAN_FRACTION

    def __post_init__(self) -> None:
        if not 0.0 < self.hookean_fraction < 1.0:
            raise SpecError("hookean_fraction", f"= {self.hookean_fraction:g} must lie in (0, 1)",
                            f"hookean_fraction = {HOOKEAN_FRACTION}")
        if self.stack_height >= self.rest_length:
            raise SpecError("thickness", f"stack height {self.stack_height:.3g} mm is not below the rest length "
                            f"{self.rest_length:.3g} mm: the spring is solid at rest", "a thinner sheet")

    @property
    def solid_stroke(self) -> float:
        """Stroke (mm) at which the layers are fully stacked."""
        return self.rest_length - self.stack_height

    @property
    def usable_stroke(self) -> float:
        """End of the Hookean region (mm)."""
        return self.hookean_fraction * self.solid_stroke

    @property
    def _ratio(self) -> float:
        return max(self.solid_stiffness / self.stiffness, 1.0 + TOL.bound)

    def force(self, stroke_mm: Any) -> np.ndarray:
        """Force (N) at compression ``stroke_mm`` (vectorised)."""
        x = np.asarray(stroke_mm, dtype=float) * 1e-3
        xu, xs = self.usable_stroke * 1e-3, self.solid_stroke * 1e-3
        k, span, lr = self.stiffness, xs - xu, math.log(self._ratio)
        s = np.clip((x - xu) / span, 0.0, 1.0)
        lockup = k * xu + k * span * (np.expm1(s * lr)) / lr
        f = np.where(x <= xu, k * x, lockup)
        return np.where(x > xs, k * xu + k * span * (self._ratio - 1) / lr + self.solid_stiffness * (x - xs), f)

    def tangent_stiffness(self, stroke_mm: Any) -> np.ndarray:
        """dF/dx (N/m) at ``stroke_mm``."""
        x = np.asarray(stroke_mm, dtype=float)
        s = np.clip((x - self.usable_stroke) / (self.solid_stroke - self.usable_stroke), 0.0, 1.0)
        k = self.stiffness * self._ratio ** s
        return np.where(x > self.solid_stroke, self.solid_stiffness, k)

    def energy(self, stroke_mm: Any) -> np.ndarray:
        """Stored energy (J) at ``stroke_mm`` (integral of the force; 1/2 K x^2 while Hookean)."""
        x = np.asarray(stroke_mm, dtype=float) * 1e-3
        xu, xs = self.usable_stroke * 1e-3, self.solid_stroke * 1e-3
        k, span, lr = self.stiffness, xs - xu, math.log(self._ratio)
        s = np.clip((x - xu) / span, 0.0, 1.0)
        lock = 0.5 * k * xu ** 2 + k * xu * s * span + k * span ** 2 * (np.expm1(s * lr) / lr - s) / lr
        e = np.where(x <= xu, 0.5 * k * x ** 2, lock)
        past = np.maximum(x - xs, 0.0)
        f_s = k * xu + k * span * (self._ratio - 1) / lr
        return e + f_s * past + 0.5 * self.solid_stiffness * past ** 2

    @property
    def stored_energy(self) -> float:
        """1/2 K x_u^2 (J): the energy a Hookean stroke can store."""
        return 0.5 * self.stiffness * (self.usable_stroke * 1e-3) ** 2

    def sample(self, n: int = 400, beyond: float = 1.02) -> tuple[np.ndarray, np.ndarray]:
        x = np.linspace(0.0, self.solid_stroke * beyond, n)
        return x, self.force(x)

    def to_dict(self) -> dict[str, Any]:
        return {"stiffness_N_per_m": self.stiffness, "rest_length_mm": self.rest_length,
                "stack_height_mm": self.stack_height, "solid_stroke_mm": self.solid_stroke,
                "usable_stroke_mm": self.usable_stroke, "hookean_fraction": self.hookean_fraction,
                "force_at_usable_stroke_N": float(self.force(self.usable_stroke)),
                "stored_energy_J": self.stored_energy, "solid_stiffness_N_per_m": self.solid_stiffness}


def force_stroke(design: Any, model: StiffnessModel = PAPER_LAW, *, stiffness: float | None = None,
                 hookean_fraction: float = HOOKEAN_FRACTION,
                 stack_modulus_MPa: float = STACK_MODULUS_MPA) -> ForceStrokeCurve:
    """The force-stroke curve of a ReboSpec or DoubleSpec (K from ``model`` unless given)."""
    k = float(stiffness) if stiffness is not None else predict(design, model).stiffness
    specs = list(design.parts().values()) if hasattr(design, "parts") else [design]
    h = stack_height(design)
    area = sum(effective_area(s) for s in specs) * 1e-6
    solid = stack_modulus_MPa * 1e6 * area / (h * 1e-3)
    return ForceStrokeCurve(stiffness=k, rest_length=specs[0].geometry.rest_length, stack_height=h,
                            solid_stiffness=solid, hookean_fraction=hookean_fraction)
