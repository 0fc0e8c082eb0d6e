"""The physics stiffness model: ``PhysicsModel``, the ``StiffnessModel`` that solves the folded shell.

It plugs one layer's solve (``layer.solve.layer_stiffness``) into ``predict``,
``force_stroke`` (``layer.stroke``) and ``design`` (``design.designer``), and
gives every K its interval (``design.uncertainty``) and its calibration's name
(``sheets.calibration``).  It sits above ``sheets/``, ``layer/`` and ``design/``,
which never import it (they are handed the model); ``lab/`` sits above it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import SpecError
from ...pattern.spec import BUCKLING_WARN_DEG, LIMITS, ReboSpec
from ..model import IN_DOMAIN, REFUSED, Band
from .layer.assemble import Rig
from .layer.solve import CONVERGED, CONVERGED_LEVEL, FAST, FAST_LEVELS, THICKNESS_FLAG, PhysicsResult, layer_stiffness
from .sheets.presets import resolve_sheet
from .sheets.sheet import Sheet

_SPEC_KEYS = ("cone_angle", "n_sides", "n_layers", "layer_height", "base_side", "tuck", "thickness")


@dataclass(frozen=True)
class PhysicsDomain:
    """Where the shell model answers: every spec that folds (the spec validates), any cone angle.

    Flags (never refusals): another thickness than the sheet's, a cone angle above 45 deg."""

    sheet: Sheet
    reference: dict = field(default_factory=lambda: {"n_sides": 6.0, "n_layers": 8.0, "layer_height": 10.0,
                                                     "base_side": 20.0, "tuck": 6.0, "thickness": 0.2})
    beta_range: tuple[float, float] = (1.0, 89.0)

    @property
    def material(self) -> str:
        return self.sheet.name

    @property
    def bands(self) -> tuple[Band, ...]:
        out = []
        for name in ("n_sides", "n_layers", "layer_height", "base_side", "thickness"):
            lo, hi = LIMITS[name]
            ref = float(self.reference[name])
            out.append(Band(name, ref, (lo, hi), (lo, hi), "within the spec's limits"))
        out.append(Band("tuck", float(self.reference["tuck"]), (0.0, LIMITS["base_side"][1]),
                        (0.0, LIMITS["base_side"][1]), "within the spec's limits"))
        return tuple(out)

    def classify(self, params: Mapping[str, Any]) -> np.ndarray:
        beta = np.asarray(params["cone_angle"], dtype=float)
        lo, hi = self.beta_range
        return np.where((beta >= lo) & (beta <= hi), IN_DOMAIN, REFUSED).astype(np.int8)

    def check(self, spec: ReboSpec, model_name: str) -> tuple[str, ...]:
        flags = []
        if abs(spec.thickness / self.sheet.thickness - 1.0) > THICKNESS_FLAG:
            flags.append(f"thickness = {spec.thickness:g} (sheet '{self.sheet.name}': {self.sheet.thickness:g} mm): "
                         "crease width scaled with the thickness")
        if spec.cone_angle > BUCKLING_WARN_DEG:
            flags.append(f"cone_angle = {spec.cone_angle:g} deg is above {BUCKLING_WARN_DEG:g} deg: small-strain K; "
                         "see the first bifurcation")
        return tuple(flags)


@dataclass(frozen=True)
class PhysicsModel:
    """The shell model as a ``StiffnessModel`` (N/m; see module doc)."""

    sheet: Sheet = field(default_factory=lambda: resolve_sheet(None))   # a preset name is resolved too
    level: int | str = FAST
    rig: Rig = field(default_factory=Rig)
    seam: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "sheet", resolve_sheet(self.sheet))

    @property
    def name(self) -> str:
        return f"physics shell model ({self.sheet.name}, {self.calibration_text()}, {self.level_text()})"

    def solve_levels(self) -> tuple[int, ...]:
        """The mesh levels one solve of this model runs."""
        if self.level == FAST:
            return FAST_LEVELS
        return (CONVERGED_LEVEL,) if self.level == CONVERGED else (int(self.level),)

    def level_text(self) -> str:
        if self.level == FAST:
            return f"fast = richardson{FAST_LEVELS}"
        if self.level == CONVERGED:
            return f"converged = level {CONVERGED_LEVEL}"
        return f"level {self.level}"

    def calibration_text(self) -> str:
        """Which calibration the sheet's crease constants come from (every output names it)."""
        from .sheets.calibration import provenance

        return provenance(self.sheet)["name"]

    def describe(self) -> dict[str, Any]:
        """What the model is, for menus and reports (the server lists it; JSON-ready)."""
        from .sheets.calibration import load_fit, provenance

        fit, source = load_fit(), provenance(self.sheet)
        return {"name": self.name, "kind": "physics",
                "formulation": "flat shell triangles (DKT bending + GT9 membrane) on the exact folded rest state, "
                               "finite-width crease line springs, rigid-plate rig; small strain",
                "discretisation": self.level_text(), "rig": self.rig.describe(), "sheet": self.sheet.to_dict(),
                "calibration": {"version": fit.version, "applies": source["name"], "kind": source["kind"],
                                "constants_fitted": source["constants_fitted"], "fitted": source["fitted"],
                                "fitted_to": source["fitted_to"], "rms_N_per_m": fit.rms},
                "caveat": _caveat(source),
                "beta_range_deg": list(self.domain.beta_range), "material": self.sheet.name,
                "reference": "OpenSees ShellDKGT and ASDShellT3 on the same mesh (docs/physics.md)"}

    def facts(self, design: Any) -> dict[str, Any]:
        """The physics of each layer of ``design`` (solved, cached): K, discretisation, convergence,
        energy split, rig, sheet, flags; and the model's calibration.  What ``jobs.stiffness`` reports."""
        from ...pattern.double import DoubleSpec
        from .design.uncertainty import combined

        parts = design.parts() if isinstance(design, DoubleSpec) else {"single": design}
        layers, intervals = {}, []
        for part, spec in parts.items():
            d = self.solve(spec).to_dict()
            d.pop("spec")
            intervals.append(self.interval(spec))
            d["interval"] = intervals[-1].to_dict()
            layers[part] = d
        about = self.describe()
        return {"model": self.name, "calibration": about["calibration"], "caveat": about["caveat"],
                "discretisation": self.level_text(), "layers": layers,
                "interval": combined(intervals).to_dict()}

    def caveat(self) -> dict[str, Any]:
        """What every K of this model carries until its layer has the measured shape: the model's Hookean share
        in the virtual paper test against the measured one, and how many constants its calibration fitted
        (``sheets.calibration.provenance``)."""
        from .sheets.calibration import provenance

        return _caveat(provenance(self.sheet))

    def interval(self, spec: ReboSpec):
        """The interval of one layer's K (``uncertainty.interval``: discretisation, calibration, model)."""
        from .design.uncertainty import interval

        return interval(self.solve(spec))

    def force_stroke(self, design: Any, **options: Any) -> Any:
        """The force-stroke curve of this model (``stroke.physics_force_stroke``)."""
        from .layer.stroke import physics_force_stroke

        return physics_force_stroke(design, self, **options)

    @property
    def domain(self) -> PhysicsDomain:
        return PhysicsDomain(self.sheet)

    def spec_from(self, params: Mapping[str, Any]) -> ReboSpec:
        values: dict[str, Any] = {k: float(params[k]) for k in _SPEC_KEYS if k in params}
        values.setdefault("thickness", self.sheet.thickness)
        for key in ("n_sides", "n_layers"):
            if key in values:
                values[key] = round(values[key])
        spec = ReboSpec(**{**values, "glue_tab": 1.0})
        glue = float(params.get("glue_tab", min(6.0, spec.geometry.glue_tab_limit)))
        return spec.replace(glue_tab=glue, theta_rule=params.get("theta_rule", "exact"))

    def solve(self, spec: ReboSpec) -> PhysicsResult:
        return layer_stiffness(spec, self.sheet, level=self.level, rig=self.rig, seam=self.seam)

    def stiffness(self, params: Mapping[str, Any]) -> np.ndarray:
        """K (N/m) for broadcastable arrays of spec fields; each distinct spec is solved once (cached)."""
        keys = [k for k in _SPEC_KEYS if k in params]
        arrays = np.broadcast_arrays(*[np.asarray(params[k], dtype=float) for k in keys])
        shape = arrays[0].shape
        flat = np.stack([a.ravel() for a in arrays], axis=1) if keys else np.zeros((1, 0))
        out = np.empty(len(flat))
        for i, row in enumerate(flat):
            try:
                out[i] = self.solve(self.spec_from(dict(zip(keys, row)))).stiffness
            except SpecError:
                out[i] = np.nan
        return out.reshape(shape)

    def notes(self, spec: ReboSpec) -> tuple[str, ...]:
        r = self.solve(spec)
        split = ", ".join(f"{k} {100 * v:.0f} %" for k, v in r.energy_split.items())
        return (self.caveat()["text"], f"discretisation: {r.describe()}", f"rig: {r.rig.describe()}",
                f"energy: {split}",
                f"sheet: {r.sheet.name}, E {r.sheet.E_MPa:.0f} MPa, crease width {r.sheet.crease_width:.3g} mm, "
                f"crease factor {r.sheet.crease_factor:.3g}")

    def design_for(self, target: float, *, limits=None, tolerance: float = 0.02, top: int = 5, space=None,
                   map_fn=None):
        """``stiffness.design`` with this model: see ``designer.design_physics``.  Of ``DesignLimits``,
        ``max_cone_angle`` (when raised above 45), ``max_diameter``, ``n_layers``, ``layer_height`` and
        ``thickness`` (keeps the sheets of that thickness) narrow the design space."""
        import dataclasses

        from .design.designer import DesignSpace, design_physics

        space = space or DesignSpace()
        if limits is not None:
            changes: dict = {}
            if limits.max_cone_angle > BUCKLING_WARN_DEG:
                changes["cone_angle"] = (space.cone_angle[0], float(limits.max_cone_angle))
            if limits.max_diameter is not None:
                changes["max_diameter"] = float(limits.max_diameter)
            if limits.n_layers is not None:
                changes["n_layers"] = int(limits.n_layers)
            if limits.layer_height is not None:
                changes["layer_heights"] = (float(limits.layer_height),)
            if limits.thickness is not None:
                keep = tuple(s for s in space.sheets if abs(resolve_sheet(s).thickness - limits.thickness) < 1e-9)
                if not keep:
                    raise SpecError("thickness", f"= {limits.thickness:g} mm matches no sheet of the design space",
                                    "one of " + ", ".join(f"{resolve_sheet(s).thickness:g}" for s in space.sheets))
                changes["sheets"] = keep
            space = dataclasses.replace(space, **changes)
        return design_physics(target, model=self, space=space, tolerance=tolerance, top=top, map_fn=map_fn)


# the registered model (stiffness.registry): the paper's calibrated sheet, fast level, the test rig
DEFAULT_MODEL = PhysicsModel()


def _caveat(source: dict[str, Any]) -> dict[str, Any]:
    """The caveat's part of a ``provenance``: its text, the Hookean shares and the constants fitted."""
    return {"text": source["caveat"], "hookean_share_model": source["hookean_share_model"],
            "hookean_share_measured_at_least": source["hookean_share_measured_at_least"],
            "constants_fitted": source["constants_fitted"]}


# The entry points of the package with the model as an option (``physics.__init__``): the modules below take it
# as an argument, since they sit under this one
def physics_force_stroke(design: Any, model: PhysicsModel | None = None, **options: Any) -> Any:
    """``layer.stroke.physics_force_stroke`` with the default model when none is given."""
    from .layer.stroke import physics_force_stroke as curve

    return curve(design, model or DEFAULT_MODEL, **options)


def compressed_state(design: Any, stroke_mm: float, model: PhysicsModel | None = None, **options: Any) -> Any:
    """``layer.stroke.compressed_state`` with the default model when none is given."""
    from .layer.stroke import compressed_state as state

    return state(design, stroke_mm, model or DEFAULT_MODEL, **options)


def design_physics(target: float, *, model: PhysicsModel | None = None, **options: Any) -> Any:
    """``design.designer.design_physics`` with the default model when none is given."""
    from .design.designer import design_physics as search

    return search(target, model=model or DEFAULT_MODEL, **options)

