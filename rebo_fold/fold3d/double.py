"""Two concentric folded layers and the true 3D clearance between them.

``rest_state`` already puts both tubes on one axis with the same layer phase.
``pattern.double.clearance`` is a lower bound on the gap from horizontal
sections (exact where the layer boundaries bind); here we measure the exact
3D distance between the two folded mid-surfaces (every vertex-triangle and
edge-edge pair near each other), which is what decides whether the sheets
touch.  Both are reported.  A pair collides when the mid-surfaces come closer than half of
each sheet's thickness (the solid sheets would overlap) or cross; that is
refused with the same fixes ``DoubleSpec`` suggests.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

from ..errors import SpecError
from ..pattern.double import DoubleSpec, clearance, clearance_profile, nesting_fixes, required_clearance
from ..pattern.spec import ReboSpec
from .contact import Clearance, mesh_clearance
from .mesh import FoldedRebo, fold_layer

if TYPE_CHECKING:  # pragma: no cover
    import trimesh


def contact_gap(outer: ReboSpec, inner: ReboSpec) -> float:
    """Mid-surface distance below which the two thick sheets overlap (mm)."""
    return 0.5 * (outer.thickness + inner.thickness)


@dataclass(frozen=True, eq=False)
class FoldedDouble:
    """An outer and an inner folded layer, nested; ``mesh`` is both in one trimesh."""

    outer: FoldedRebo
    inner: FoldedRebo
    clearance3d: Clearance        # exact 3D distance between the mid-surfaces
    clearance_bound: float        # pattern.double.clearance: lower bound from horizontal sections

    part = "assembly"

    @property
    def layers(self) -> list[FoldedRebo]:
        return [self.outer, self.inner]

    @property
    def spec(self) -> DoubleSpec:
        return DoubleSpec(outer=self.outer.spec, inner=self.inner.spec)

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        import trimesh

        m = trimesh.util.concatenate([self.outer.mesh, self.inner.mesh])
        assert isinstance(m, trimesh.Trimesh)
        m.metadata.update({"units": "mm", "part": "assembly"})
        return m

    @property
    def sheet_area(self) -> float:
        return self.outer.sheet_area + self.inner.sheet_area


def fold_pair(outer: ReboSpec, inner: ReboSpec) -> FoldedDouble:
    """Fold two layers and verify in 3D that they nest; SpecError if they collide.

    Takes the two specs directly, so it also checks pairs that ``DoubleSpec``
    would refuse on its (conservative) section criterion.
    """
    fo, fi = fold_layer(outer, "outer"), fold_layer(inner, "inner")
    bound = clearance(outer, inner)
    need = contact_gap(outer, inner)
    # the 3D gap never exceeds the smallest horizontal one, so searching a little past it finds the minimum
    horizontal = min(clearance_profile(outer, inner).values())
    search = max(horizontal, required_clearance(outer, inner)) + 0.1
    gap = mesh_clearance(fo.coords3d[fo.triangles], fi.coords3d[fi.triangles], search)
    if gap.crosses or gap.distance < need:
        fixes = nesting_fixes(outer, inner)
        hint = " or ".join(str(f) for f in fixes) if fixes else None
        what = "the sheets cross" if gap.crosses else f"3D clearance {gap.distance:.3f} mm"
        raise SpecError("inner", f"collides with outer when folded: {what} (need >= {need:.3f} mm between "
                        f"mid-surfaces, half of each sheet; horizontal gap {horizontal:.3f} mm)", hint)
    return FoldedDouble(outer=fo, inner=fi, clearance3d=gap, clearance_bound=bound)


def fold_double(design: DoubleSpec) -> FoldedDouble:
    return fold_pair(design.outer, design.inner)


def layer_of(folded: FoldedDouble, part: str) -> FoldedRebo:
    if part not in ("outer", "inner"):
        raise SpecError("part", f"= {part!r} is not a layer", "outer or inner")
    return getattr(folded, part)


__all__ = ["FoldedDouble", "contact_gap", "fold_double", "fold_pair"]
