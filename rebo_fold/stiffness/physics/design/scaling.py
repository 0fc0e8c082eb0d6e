"""Scaling laws of the physics model: sweeps, fitted exponents and the design surrogate.

``sweep`` solves the shell model along one spec parameter and ``power_law``
fits K ~ x^p to it (log-log least squares, with the range it holds on);
docs/physics.md shows them for thickness, side length, layer height, sides,
layers, tuck and cone angle (``examples/physics_figures.py`` draws them).

``Surrogate`` is the separable model the designer shortlists with:
log K = log K_ref(beta) + g_n(n_sides) + g_a(base_side) + g_h(layer_height)
- log(n_layers / 8), each g piecewise linear in log of its variable through a
few cheap solves (level 2, two layers), scaled once to the full model of the
reference spring.
It only chooses where to look; designs are confirmed by the full model.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ....pattern.spec import ReboSpec
from ..sheets.sheet import Sheet

REFERENCE = dict(n_sides=6, n_layers=8, layer_height=10.0, base_side=20.0, cone_angle=35.0)
TUCK_RATIO = 0.3


def reference_spec(sheet: Sheet, **changes) -> ReboSpec:
    values = {**REFERENCE, **changes}
    a = values["base_side"]
    values.setdefault("tuck", TUCK_RATIO * a)
    values.setdefault("thickness", sheet.thickness)
    values.setdefault("glue_tab", min(6.0, 0.9 * a))
    return ReboSpec(**values)


def sweep(parameter: str, values: Sequence[float], sheet: Sheet, level="fast", base: ReboSpec | None = None,
          scale_tuck: bool = True) -> np.ndarray:
    """K (N/m) of ``base`` (default: the reference spec) with ``parameter`` set to each value."""
    from ..layer.solve import layer_stiffness

    base = base or reference_spec(sheet)
    out = []
    for v in values:
        changes = {parameter: v}
        if parameter == "base_side" and scale_tuck:
            changes["tuck"] = TUCK_RATIO * v
            changes["glue_tab"] = min(6.0, 0.9 * v)
        if parameter in ("n_sides", "n_layers"):
            changes[parameter] = int(v)
        spec = base.replace(**changes)
        out.append(layer_stiffness(spec, sheet, level=level).stiffness)
    return np.array(out)


@dataclass(frozen=True)
class PowerLaw:
    exponent: float
    prefactor: float
    r_squared: float
    range: tuple[float, float]

    def __call__(self, x):
        return self.prefactor * np.asarray(x, dtype=float) ** self.exponent


def power_law(x: Sequence[float], k: Sequence[float]) -> PowerLaw:
    lx, lk = np.log(np.asarray(x, float)), np.log(np.asarray(k, float))
    p, c = np.polyfit(lx, lk, 1)
    resid = lk - (p * lx + c)
    ss = float(np.sum((lk - lk.mean()) ** 2))
    return PowerLaw(float(p), float(np.exp(c)), 1.0 - float(np.sum(resid ** 2)) / ss if ss > 0 else 1.0,
                    (float(np.min(x)), float(np.max(x))))


@dataclass(frozen=True)
class Surrogate:
    betas: np.ndarray
    log_k: np.ndarray                          # at the reference geometry, 8 layers
    axes: dict                                 # name -> (log values, log K offsets)
    n_layers_ref: int = 8

    def predict(self, n_sides, base_side, layer_height, cone_angle, n_layers=8) -> np.ndarray:
        out = np.interp(np.asarray(cone_angle, float), self.betas, self.log_k)
        for name, x in (("n_sides", n_sides), ("base_side", base_side), ("layer_height", layer_height)):
            lx, dl = self.axes[name]
            lv = np.log(np.asarray(x, float))
            # piecewise linear in log x, extended linearly past the sampled ends
            slope_lo = (dl[1] - dl[0]) / (lx[1] - lx[0])
            slope_hi = (dl[-1] - dl[-2]) / (lx[-1] - lx[-2])
            inner = np.interp(lv, lx, dl)
            out = out + np.where(lv < lx[0], dl[0] + slope_lo * (lv - lx[0]),
                                 np.where(lv > lx[-1], dl[-1] + slope_hi * (lv - lx[-1]), inner))
        return np.exp(out) * self.n_layers_ref / np.asarray(n_layers, float)


SURROGATE_AXES = {"n_sides": (4, 6, 9, 12), "base_side": (15.0, 20.0, 30.0), "layer_height": (8.0, 10.0, 12.0)}
SURROGATE_BETAS = (20.0, 30.0, 40.0, 50.0, 60.0)


SURROGATE_LAYERS = 2         # the shape of K(n, a, dz, beta) from short springs; the series rule scales it


@lru_cache(maxsize=16)
def _surrogate(sheet_key: tuple, name: str, n_layers: int) -> Surrogate:
    E, nu, t, w, f = sheet_key
    sheet = Sheet(E_MPa=E, nu=nu, thickness=t, crease_width=w, crease_factor=f, name=name)
    ref = reference_spec(sheet, n_layers=SURROGATE_LAYERS)
    betas, logk = [], []
    for b in SURROGATE_BETAS:
        try:
            betas.append(b)
            logk.append(np.log(sweep("cone_angle", [b], sheet, level=2, base=ref)[0]))
        except Exception:
            betas.pop()
    # one full-model solve of the real layer count anchors the level
    full = reference_spec(sheet, n_layers=n_layers)
    scale = np.log(sweep("cone_angle", [REFERENCE["cone_angle"]], sheet, level="fast", base=full)[0]) \
        - np.interp(REFERENCE["cone_angle"], betas, logk)
    axes = {}
    k_ref = sweep("cone_angle", [REFERENCE["cone_angle"]], sheet, level=2, base=ref)[0]
    for name_, values in SURROGATE_AXES.items():
        k = sweep(name_, values, sheet, level=2, base=ref)
        axes[name_] = (np.log(np.asarray(values, float)), np.log(k / k_ref))
    return Surrogate(betas=np.array(betas), log_k=np.array(logk) + scale, axes=axes,
                     n_layers_ref=n_layers)


def surrogate_for(sheet: Sheet, n_layers: int = 8) -> Surrogate:
    return _surrogate(sheet.key(), sheet.name, int(n_layers))
