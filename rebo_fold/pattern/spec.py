"""The REBO spec: one frozen, validated value that everything else reads.

Interface units are millimetres and degrees; ``spec.geometry`` gives the
derived quantities in millimetres and radians.

Reading of the paper's ``a_o, b_o`` (docs/pattern.md, "Reading of the paper's a, b"): we take
*reading B* — ``a`` is the larger polygon side (``base_side``) and ``b`` the
tuck width (``tuck``).  Under reading A (larger side ``a - b``) the paper's
own juggler double layer could not nest (inner larger side 19 mm, outer
15 mm); under reading B it nests with 0.87 mm to spare.  ``ReboSpec.from_paper``
applies the reading; the explicit names are always accepted.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property
from typing import Any

from ..errors import SpecError, brief
from ..validate import number, whole
from . import geometry as g

BUCKLING_WARN_DEG = 45.0   # the paper: above 45 degrees the REBO may buckle irreversibly

# The range of every number of a spec (mm, degrees).  Beyond these a value is a typo,
# not a design: no cutter or printer makes it, or the fold degenerates.
WHOLE_LIMITS = {"n_sides": (3, 64), "n_layers": (1, 1000)}
LIMITS = {
    "layer_height": (0.5, 500.0),
    "cone_angle": (1.0, 89.0),
    "base_side": (1.0, 2000.0),
    "tuck": (0.0, 2000.0),
    "thickness": (0.01, 5.0),
    "glue_tab": (1.0, 2000.0),       # narrower than 1 mm holds no tape
}
UNITS = {"cone_angle": "deg"}
MIN_FEATURE = 0.1                    # mm: the finest width a laser or a knife can cut (a nonzero tuck)
# the paper's names (and short forms) for the spec's fields, accepted in files
SPEC_ALIASES = {"a": "base_side", "a_o": "base_side", "b": "tuck", "b_o": "tuck",
                "beta": "cone_angle", "dz": "layer_height", "n_r": "n_sides", "n_l": "n_layers"}


class ThetaRule(StrEnum):
    """Which trapezoid angle lays out the pattern."""

    EXACT = "exact"   # 2 atan(tan(pi/n) cos beta): the fold is an exact isometry
    PAPER = "paper"   # 2 pi cos(beta) / n: the paper's circular-cone limit


@dataclass(frozen=True)
class ReboSpec:
    """One single-layer REBO spring.

    ``n_sides`` (n_r) polygon sides, ``n_layers`` (n_l) bellows layers of
    height ``layer_height`` (dz, mm); ``cone_angle`` (beta, degrees) between a
    frustum's base and its side; ``base_side`` the larger polygon side (mm);
    ``tuck`` the extra width folded into each corner fin (mm, b);
    ``thickness`` of the sheet (mm); ``glue_tab`` width of the seam tab (mm).
    """

    n_sides: int = 6
    n_layers: int = 8
    layer_height: float = 10.0
    cone_angle: float = 45.0
    base_side: float = 20.0
    tuck: float = 5.0
    theta_rule: ThetaRule = ThetaRule.EXACT
    thickness: float = 0.2
    glue_tab: float = 6.0

    # -- construction ------------------------------------------------------
    @classmethod
    def from_paper(cls, a: float, b: float, **kwargs: Any) -> ReboSpec:
        """Build from the paper's ``a_o, b_o`` under reading B (see module doc)."""
        return cls(base_side=a, tuck=b, **kwargs)

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "") -> ReboSpec:
        """From a table of fields (or the paper's names for them); ``where`` prefixes the names in a
        refusal (``outer.``).  Every value is one number or string, and each field is named once."""
        names = {f.name for f in dataclasses.fields(cls)}
        if not isinstance(data, dict):
            raise SpecError(where.rstrip(".") or "spec", "must be a table of spec fields", "cone_angle = 45")
        clean: dict[str, Any] = {}
        given: dict[str, str] = {}
        for key, value in data.items():
            name = SPEC_ALIASES.get(key, key)
            if name not in names:
                raise SpecError(where + key, "unknown spec key", "one of " + ", ".join(sorted(names)))
            if name in given:
                raise SpecError("spec", f"{where + given[name]} and {where + key} both set {name}",
                                "keeping one of them")
            if isinstance(value, (dict, list)):
                kind = "a table" if isinstance(value, dict) else "an array"
                example = next(f.default for f in dataclasses.fields(cls) if f.name == name)
                raise SpecError(where + key, f"must be a single value, not {kind}", f"{key} = {example!r}")
            given[name] = key
            clean[name] = value
        return cls(**clean)

    def replace(self, **changes: Any) -> ReboSpec:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["theta_rule"] = self.theta_rule.value
        return d

    # -- validation --------------------------------------------------------
    def __post_init__(self) -> None:
        defaults: dict[str, Any] = {f.name: f.default for f in dataclasses.fields(self)}
        for name, (lo, hi) in WHOLE_LIMITS.items():
            object.__setattr__(self, name, whole(getattr(self, name), name, lo, hi, example=int(defaults[name])))
        for name, (flo, fhi) in LIMITS.items():
            value = number(getattr(self, name), name, flo, fhi, unit=UNITS.get(name, "mm"),
                           example=float(defaults[name]))
            object.__setattr__(self, name, value)
        try:
            object.__setattr__(self, "theta_rule", ThetaRule(self.theta_rule))
        except ValueError:
            raise SpecError("theta_rule", f"must be 'exact' or 'paper', got {self.theta_rule!r}",
                            "theta_rule = exact") from None
        if 0.0 < self.tuck < MIN_FEATURE:
            raise SpecError("tuck", f"= {brief(self.tuck)} mm is narrower than the finest cut ({MIN_FEATURE:g} mm)",
                            f"tuck = 0 or tuck >= {MIN_FEATURE:g}")
        if self.tuck > self.base_side:
            # Fins lie in their face's plane outside the corner, so they never overlap at rest
            # (fold3d's self-contact test checks it up to this bound); beyond it the spring is
            # more fin than face, a size we treat as a typo rather than a design.
            raise SpecError("tuck", f"= {brief(self.tuck)} mm exceeds base_side {brief(self.base_side)} mm: "
                            "the fins would be wider than the faces they hang from",
                            f"tuck <= {brief(self.base_side)}")
        self._check_folds()
        geo = self.geometry
        narrowest, limit = LIMITS["glue_tab"][0], geo.glue_tab_limit
        if limit < narrowest:
            raise SpecError("glue_tab", f"has no room: a tab that crosses no diagonal crease can be at most "
                            f"{brief(limit)} mm wide, under the {brief(narrowest)} mm that holds tape",
                            f"base_side >= {brief(self.base_side + narrowest - limit)}")
        if self.glue_tab > limit:
            raise SpecError("glue_tab", f"= {brief(self.glue_tab)} mm must be in [{brief(narrowest)}, {brief(limit)}] "
                            "so that no diagonal crease crosses the tab", f"glue_tab = {brief(min(6.0, limit))}")

    @property
    def min_small_side(self) -> float:
        """A side shorter than two sheet thicknesses cannot be folded."""
        return 2.0 * self.thickness

    def _check_folds(self) -> None:
        # The paper's theta never exceeds the exact one (atan is concave), so the
        # true frustum's smaller side is the binding one under either rule.
        n, dz, a = self.n_sides, self.layer_height, self.base_side
        beta = math.radians(self.cone_angle)
        small = a - g.side_drop(n, dz, beta)
        need = self.min_small_side
        if small > need:
            return
        beta_min = math.degrees(g.smallest_feasible_beta(n, dz, a, need))
        a_min = need + g.side_drop(n, dz, beta)
        dz_max = (a - need) * math.tan(beta) / math.tan(math.pi / n)
        raise SpecError(
            "cone_angle",
            f"= {brief(self.cone_angle)} deg leaves a smaller polygon side of {small:.3f} mm "
            f"(must be > {brief(need)} mm, two sheet thicknesses) for base_side {brief(a)} mm, "
            f"layer_height {brief(dz)} mm, n_sides {n}",
            f"cone_angle >= {math.ceil(beta_min * 10) / 10:.1f}, or base_side >= {math.ceil(a_min * 10) / 10:.1f}"
            f", or layer_height <= {math.floor(dz_max * 10) / 10:.1f}",
        )

    def warnings(self) -> list[str]:
        out = []
        if self.cone_angle > BUCKLING_WARN_DEG:
            out.append(f"cone_angle {brief(self.cone_angle)} deg is above {BUCKLING_WARN_DEG:g} deg: "
                       "the paper reports a risk of irreversible buckling")
        return out

    # -- derived geometry --------------------------------------------------
    @cached_property
    def geometry(self) -> g.Geometry:
        n, dz = self.n_sides, self.layer_height
        beta = math.radians(self.cone_angle)
        th_exact = g.theta_exact(n, beta)
        theta = th_exact if self.theta_rule is ThetaRule.EXACT else g.theta_paper(n, beta)
        l1 = dz / (2.0 * math.sin(beta))
        return g.Geometry(
            n_sides=n, n_layers=self.n_layers, layer_height=dz, beta=beta,
            base_side=self.base_side, tuck=self.tuck, glue_tab=self.glue_tab,
            theta=theta, theta_exact=th_exact, alpha=(math.pi - theta) / 2.0, l1=l1,
            c=l1 * math.tan(theta / 2.0), c_exact=l1 * math.tan(th_exact / 2.0),
        )

    def describe(self) -> str:
        return (f"REBO n_sides={self.n_sides} n_layers={self.n_layers} layer_height={brief(self.layer_height)}mm "
                f"cone_angle={brief(self.cone_angle)}deg base_side={brief(self.base_side)}mm "
                f"tuck={brief(self.tuck)}mm theta_rule={self.theta_rule.value}")

