"""Force-stroke and the compressed shape from the physics model.

What is solved and what is not, said plainly:

* the Hookean slope is the shell model's small-strain K (``layer_stiffness``);
* the end of the Hookean region is the smaller of the curve model's usable
  stroke and the first bifurcation of the linearised buckling problem, when
  asked for (``bifurcation=True``; the pre-buckling state is the linear one,
  so this is an estimate of where a limit point may come, not a path-following
  solve);
* lock-up and the solid stack are the stack model of ``stiffness.curve``
  (plies piling up), not a contact solve;
* with ``path=MM`` the curve also carries the geometrically nonlinear path of
  the mechanics with ply contact (``layer.path.path_solve``): its limit point,
  bifurcation and solid rise.

``compressed_state`` returns the deformed fold3d vertices at a stroke from the
linear solution; it refuses strokes past the small-rotation range of the
linear model rather than draw a shape the mechanics did not compute.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ....errors import SpecError
from ....fe.linear import first_bifurcation, linear_stiffness
from ....pattern.double import DoubleSpec
from ....pattern.spec import ReboSpec
from ...curve import HOOKEAN_FRACTION, STACK_MODULUS_MPA, ForceStrokeCurve, stack_height
from ...stress import effective_area
from .assemble import System
from .mesh import build_mesh
from .solve import sheet_for

if TYPE_CHECKING:  # pragma: no cover
    from ..model import PhysicsModel

LINEAR_ROTATION_LIMIT = 0.1      # rad: beyond it the linear shape is not the spring's


@dataclass(frozen=True)
class PhysicsCurve(ForceStrokeCurve):
    """A ForceStrokeCurve whose slope (and optionally the end of its Hookean region) come from the shell model."""

    model: str = ""
    bifurcation_stroke: float = math.inf         # mm, first bifurcation (linearised), inf if not computed/none
    discretisation: tuple = field(default=())    # one dict per layer
    sources: tuple[str, ...] = ()
    path: Any = None                             # fe.path.NonlinearCurve when the path was followed

    @property
    def usable_stroke(self) -> float:
        return min(self.hookean_fraction * self.solid_stroke, self.bifurcation_stroke)

    def to_dict(self) -> dict[str, Any]:
        d = super().to_dict()
        d.update({"model": self.model, "discretisation": list(self.discretisation),
                  "first_bifurcation_stroke_mm": None if math.isinf(self.bifurcation_stroke)
                  else self.bifurcation_stroke, "sources": list(self.sources)})
        if self.path is not None:
            d["path"] = self.path.to_dict()
        return d


def _parts(design: ReboSpec | DoubleSpec) -> dict[str, ReboSpec]:
    return design.parts() if isinstance(design, DoubleSpec) else {"single": design}


def physics_force_stroke(design: ReboSpec | DoubleSpec, model: PhysicsModel, *,
                         bifurcation: bool = False, hookean_fraction: float = HOOKEAN_FRACTION,
                         stack_modulus_MPa: float = STACK_MODULUS_MPA, path: float | None = None,
                         path_level: int = 1) -> PhysicsCurve:
    """The force-stroke curve of a single or double spring from the shell model (see module doc).
    ``path`` (mm) also follows the geometrically nonlinear path with ply contact to that stroke, on a
    mesh of ``path_level`` (``layer.path.path_solve``; one layer spec: a double is refused)."""
    parts = _parts(design)
    nonlinear = None
    if path is not None:
        from .mesh import check_level
        from .path import path_solve

        if isinstance(design, DoubleSpec):
            raise SpecError("path", "follows the path of one layer spec; a concentric pair is two paths",
                            "part = outer, or the inner layer's spec")
        level = check_level(path_level)
        nonlinear = path_solve(design, level, sheet_for(design, model.sheet), float(path), contact=True)
    results = {name: model.solve(spec) for name, spec in parts.items()}
    k = sum(r.stiffness for r in results.values())
    stroke_cr = math.inf
    if bifurcation:
        for spec, r in zip(parts.values(), results.values()):
            level = r.finest.level
            system = System(build_mesh(spec, level, seam=model.seam), r.sheet, model.rig)
            stroke_cr = min(stroke_cr, first_bifurcation(system).stroke)
    specs = list(parts.values())
    h = stack_height(design)
    area = sum(effective_area(s) for s in specs) * 1e-6
    solid = stack_modulus_MPa * 1e6 * area / (h * 1e-3)
    sources = ["Hookean slope: physics shell model, small strain",
               "lock-up and solid: stack model (stiffness.curve), not a contact solve"]
    if bifurcation:
        sources.append("end of the Hookean region capped at the first bifurcation (linearised buckling)")
    if nonlinear is not None:
        sources.append(f"nonlinear path: corotational shell with ply contact, level {nonlinear.mesh['level']}, "
                       f"{nonlinear.mesh['dofs']} DOFs, to {nonlinear.reached:.3g} mm"
                       + (f" ({nonlinear.stopped})" if nonlinear.stopped else ""))
    return PhysicsCurve(stiffness=k, rest_length=specs[0].geometry.rest_length, stack_height=h,
                        solid_stiffness=solid, hookean_fraction=hookean_fraction, model=model.name,
                        bifurcation_stroke=stroke_cr, path=nonlinear,
                        discretisation=tuple({"part": n, **r.discretisation()} for n, r in results.items()),
                        sources=tuple(sources))


@dataclass(frozen=True)
class CompressedState:
    """Deformed positions (mm) of every crease-pattern vertex of each layer at ``stroke``."""

    stroke: float
    coords: dict[str, np.ndarray]       # part -> (V, 3), the fold3d vertex order
    force: float                        # N at the stroke (linear)
    max_stroke: float                   # mm, end of the small-rotation range
    note: str = "linear (small-strain) displacement field of the shell model"


def compressed_state(design: ReboSpec | DoubleSpec, stroke_mm: float, model: PhysicsModel,
                     level: int = 3, nonlinear: bool = False) -> CompressedState:
    """The spring compressed by ``stroke_mm`` on the fold3d mesh (for exporters: mesh and FOLD frames).
    A stroke past the linear field's small-rotation range is refused with that range (``max_stroke``);
    ``nonlinear`` follows the corotational path with ply contact instead (any stroke it can reach; a
    snap-back on the way is a ``SolveError`` naming the last converged stroke)."""
    if isinstance(stroke_mm, bool) or not isinstance(stroke_mm, (int, float)) or not math.isfinite(stroke_mm) \
            or stroke_mm < 0:
        raise SpecError("stroke", f"= {stroke_mm!r} must be a number of mm >= 0", "stroke = 2")
    if nonlinear:
        return _compressed_nonlinear(design, float(stroke_mm), model, level)
    fields = unit_fields(design, model, level)
    limit = min(f.max_stroke for f in fields.values())
    if stroke_mm > limit:
        raise SpecError("stroke", f"= {stroke_mm:g} mm is past the small-rotation range of the linear model "
                        f"({limit:.2f} mm: rotations reach {LINEAR_ROTATION_LIMIT} rad)",
                        f"stroke <= {math.floor(limit * 100) / 100:.2f}")
    coords = {name: f.rest + stroke_mm * f.per_mm for name, f in fields.items()}
    force = sum(f.force_per_mm for f in fields.values()) * stroke_mm
    return CompressedState(stroke=float(stroke_mm), coords=coords, force=force, max_stroke=limit)


@dataclass(frozen=True)
class UnitField:
    """One layer's linear compression field on the fold3d mesh: at stroke s (mm) the vertices are
    ``rest + s * per_mm``, the force ``s * force_per_mm`` (N) and the energy on each pattern face
    ``s**2 * face_energy`` (N mm = mJ), for s up to ``max_stroke`` (rotations below the linear limit)."""

    rest: np.ndarray            # (V, 3) mm
    per_mm: np.ndarray          # (V, 3) mm of vertex motion per mm of compression
    force_per_mm: float         # N/mm (the uncalibrated shell K at this level)
    face_energy: np.ndarray     # (F,) mJ per mm^2 of stroke
    max_stroke: float           # mm


def unit_fields(design: ReboSpec | DoubleSpec, model: PhysicsModel,
                level: int = 3) -> dict[str, UnitField]:
    """Each layer's ``UnitField`` from one linear solve of the shell model at mesh ``level``."""
    fields = {}
    for name, spec in _parts(design).items():
        mesh = build_mesh(spec, level, seam=model.seam)
        system = System(mesh, sheet_for(spec, model.sheet), model.rig)
        lin = linear_stiffness(system)
        u = (system.T @ lin.u_red).reshape(-1, 6)
        rot = float(np.abs(u[:, 3:]).max())
        n_faces = int(mesh.folded.triangle_face.max()) + 1
        # u is the field of a unit extension (the plate moved +z): compression is its negative
        fields[name] = UnitField(rest=mesh.xyz[mesh.vertex_node], per_mm=-u[mesh.vertex_node, :3],
                                 force_per_mm=lin.stiffness * 1e-3,
                                 face_energy=system.energy_per_face(u, n_faces),
                                 max_stroke=LINEAR_ROTATION_LIMIT / rot if rot > 0 else math.inf)
    return fields


def _compressed_nonlinear(design: ReboSpec | DoubleSpec, stroke_mm: float, model: PhysicsModel,
                          level: int) -> CompressedState:
    from .path import layer_path_solver
    from .plies import ply_contact

    coords, force = {}, 0.0
    for name, spec in _parts(design).items():
        mesh = build_mesh(spec, level, seam=model.seam)
        sheet = sheet_for(spec, model.sheet)
        if stroke_mm == 0:
            coords[name] = mesh.xyz[mesh.vertex_node]
            continue
        curve = layer_path_solver(System(mesh, sheet, model.rig), ply_contact(mesh, sheet.thickness)).solve(stroke_mm)
        assert curve.xyz is not None
        coords[name] = curve.xyz[mesh.vertex_node]
        force += float(curve.forces[-1])
    return CompressedState(stroke=stroke_mm, coords=coords, force=force, max_stroke=stroke_mm,
                           note=f"nonlinear path of the shell model (corotational, ply contact), level {level}")
