"""One layer solved: its small-strain K on a mesh level, or extrapolated from two, with what it came from.

``layer_stiffness(spec, sheet)`` solves one layer and returns a ``PhysicsResult``
(K in N/m, the discretisation it came from, the energy split, the rig);
``model.PhysicsModel`` plugs it into ``predict``, ``force_stroke`` and ``design``.

Discretisation (see docs/physics.md, convergence study): ``level`` is the number
of element rows per half-layer slant edge of a 45-degree layer (``mesh``).
``"fast"`` (the default) is the Richardson extrapolation of levels 2 and 3 in
the element size h (the study shows K converging as h^2 and this estimate
within 3 % of level 8);
``"converged"`` is level 6 (levels 6 and 8 differ by < 3 % on the paper's
specimens and the juggler pair); any whole number picks that level.

The spec is the geometry and the sheet the material: the mechanics uses the
spec's thickness, and when it differs from the sheet's own the crease width is
scaled with it (a crease's radius is set by the thickness) and flagged.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from ....errors import SpecError
from ....fe.linear import linear_stiffness
from ....pattern.spec import BUCKLING_WARN_DEG, ReboSpec
from ..sheets.presets import resolve_sheet
from ..sheets.sheet import Sheet
from .assemble import Rig, System
from .mesh import build_mesh, estimate_nodes

FAST = "fast"
CONVERGED = "converged"
CONVERGED_LEVEL = 6
FAST_LEVELS = (2, 3)
MAX_DOFS = 3_000_000          # a model bigger than this is refused rather than left to swap
THICKNESS_FLAG = 0.05


def sheet_for(spec: ReboSpec, sheet: Sheet) -> Sheet:
    """The sheet at the spec's thickness (crease width scaled with it; a lab's calibration term, measured at
    the sheet's own thickness, does not carry over)."""
    if abs(spec.thickness - sheet.thickness) <= 1e-12:
        return sheet
    scale = spec.thickness / sheet.thickness
    return sheet.replace(thickness=spec.thickness, crease_width=sheet.crease_width * scale, calibration_sigma=(),
                         calibration_loading=0)


@dataclass(frozen=True)
class LevelSolve:
    level: int
    element_size: float       # mm along the slant edge
    stiffness: float          # N/m
    elements: int
    nodes: int
    dofs: int
    energy: dict
    twist_per_mm: float
    seconds: float
    backend: str


@lru_cache(maxsize=512)
def _solve_level(spec: ReboSpec, sheet_key: tuple, level: int, rig: Rig, seam: bool) -> LevelSolve:
    E, nu, t, w, f = sheet_key
    sheet = Sheet(E_MPa=E, nu=nu, thickness=t, crease_width=w, crease_factor=f)
    t0 = time.perf_counter()
    dofs = 6 * estimate_nodes(spec, level, seam=seam)
    if dofs > MAX_DOFS:
        raise SpecError("level", f"= {level} gives {dofs} DOFs, above {MAX_DOFS}", "a lower level")
    if spec.n_layers > 1:        # every layer is the same mesh: condense one, chain n (same K to round-off)
        from .condense import condensed_stiffness

        c = condensed_stiffness(spec, level, sheet, rig, seam)
        return LevelSolve(level=level, element_size=_element_size(spec, level), stiffness=c.stiffness,
                          elements=c.elements, nodes=c.nodes, dofs=c.dofs, energy=c.energy,
                          twist_per_mm=c.twist_per_mm, seconds=time.perf_counter() - t0,
                          backend=f"{c.backend}, one layer condensed")
    mesh = build_mesh(spec, level, seam=seam)
    system = System(mesh, sheet, rig)
    lin = linear_stiffness(system)
    energy = system.energy_split(lin.u_red)
    return LevelSolve(level=level, element_size=mesh.row_height, stiffness=lin.stiffness,
                      elements=mesh.n_elements, nodes=mesh.n_nodes, dofs=lin.dofs, energy=energy,
                      twist_per_mm=lin.twist_per_mm, seconds=time.perf_counter() - t0, backend=lin.backend)


def _element_size(spec: ReboSpec, level: int) -> float:
    from .mesh import grid_layout

    return float(grid_layout(spec, level, True)[2])


def richardson(k_coarse: float, k_fine: float, h_coarse: float, h_fine: float, order: float = 2.0) -> float:
    """Extrapolate K(h) = K0 + C h^order to h -> 0 from two element sizes."""
    a, b = h_coarse ** order, h_fine ** order
    return (k_fine * a - k_coarse * b) / (a - b)


def energy_fractions(energy: Mapping[str, float]) -> dict[str, float]:
    total = energy["stretching"] + energy["bending"] + energy["creases"]
    return {k: energy[k] / total for k in ("stretching", "bending", "creases")}


@dataclass(frozen=True)
class PhysicsResult:
    """K of one layer with everything needed to trust or reproduce it."""

    spec: ReboSpec
    sheet: Sheet
    rig: Rig
    stiffness: float                      # N/m
    method: str                           # "level N" or "richardson(2, 3)"
    levels: tuple[LevelSolve, ...]
    seam: bool = True
    flags: tuple[str, ...] = ()
    body_stiffness: float = 0.0           # N/m of the folded sheet alone (= stiffness unless the sheet has ends)

    @property
    def finest(self) -> LevelSolve:
        return self.levels[-1]

    @property
    def energy_split(self) -> dict[str, float]:
        return energy_fractions(self.finest.energy)

    @property
    def seconds(self) -> float:
        return sum(lv.seconds for lv in self.levels)

    def discretisation(self) -> dict[str, Any]:
        return {"method": self.method, "levels": [lv.level for lv in self.levels],
                "element_size_mm": [round(lv.element_size, 4) for lv in self.levels],
                "elements": [lv.elements for lv in self.levels], "nodes": [lv.nodes for lv in self.levels],
                "dofs": [lv.dofs for lv in self.levels],
                "stiffness_per_level_N_per_m": [lv.stiffness for lv in self.levels],
                "solver": self.finest.backend}

    def describe(self) -> str:
        d = self.discretisation()
        return (f"{self.method}: {'/'.join(map(str, d['elements']))} elements, "
                f"{'/'.join(map(str, d['dofs']))} DOFs")

    def convergence(self) -> dict[str, Any]:
        """K per level and, with two levels, the change between them and the extrapolated K (N/m)."""
        ks = [lv.stiffness for lv in self.levels]
        out: dict[str, Any] = {"method": self.method, "levels": [lv.level for lv in self.levels],
                               "stiffness_per_level_N_per_m": ks, "stiffness_N_per_m": self.stiffness}
        if len(ks) > 1:
            out["change_between_levels"] = ks[-1] / ks[-2] - 1.0
            out["extrapolation_vs_finest"] = self.stiffness / ks[-1] - 1.0
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"stiffness_N_per_m": self.stiffness, "body_stiffness_N_per_m": self.body_stiffness,
                "end_compliance_mm_per_N": self.sheet.end_compliance, "discretisation": self.discretisation(),
                "convergence": self.convergence(), "energy_split": self.energy_split,
                "energy_detail_N_mm": self.finest.energy,
                "rig": self.rig.describe(), "twist_rad_per_mm": self.finest.twist_per_mm,
                "sheet": self.sheet.to_dict(), "seam": self.seam, "flags": list(self.flags),
                "spec": self.spec.to_dict(), "seconds": self.seconds}


def layer_stiffness(spec: ReboSpec, sheet: Sheet | str | None = None, *, level: int | str = FAST,
                    rig: Rig = Rig(), seam: bool = True) -> PhysicsResult:
    """Axial K (N/m) of one folded layer from the shell model (see module doc for ``level``)."""
    base = resolve_sheet(sheet)
    mech = sheet_for(spec, base)
    flags = []
    if abs(spec.thickness / base.thickness - 1.0) > THICKNESS_FLAG:
        flags.append(f"thickness {spec.thickness:g} mm differs from sheet '{base.name}' "
                     f"({base.thickness:g} mm): crease width scaled to {mech.crease_width:.3g} mm")
    if spec.cone_angle > BUCKLING_WARN_DEG:
        flags.append(f"cone angle {spec.cone_angle:g} deg is above {BUCKLING_WARN_DEG:g} deg: "
                     "small-strain K; check the first bifurcation")
    if level == FAST:
        levels = tuple(_solve_level(spec, mech.key(), lv, rig, seam) for lv in FAST_LEVELS)
        k = richardson(levels[0].stiffness, levels[1].stiffness, levels[0].element_size, levels[1].element_size)
        method = f"richardson{FAST_LEVELS}"
    else:
        lv = CONVERGED_LEVEL if level == CONVERGED else level
        if isinstance(lv, str) or isinstance(lv, bool):
            raise SpecError("level", f"= {level!r} must be 'fast', 'converged' or a whole number", "level = fast")
        levels = (_solve_level(spec, mech.key(), int(lv), rig, seam),)
        k = levels[0].stiffness
        method = f"level {int(lv)}"
    body = float(k)
    if mech.end_compliance > 0:          # a lab's measured ends, in series with the folded sheet
        k = 1.0 / (1.0 / body + mech.end_compliance / 1000.0)
        flags.append(f"ends: {mech.end_compliance:.3g} mm/N in series (sheet '{base.name}'), body {body:.1f} N/m")
    return PhysicsResult(spec=spec, sheet=mech, rig=rig, stiffness=float(k), method=method, levels=levels,
                         seam=seam, flags=tuple(flags), body_stiffness=body)
