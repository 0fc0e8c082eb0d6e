"""A sheet is a value: elastic constants, thickness, crease model and areal mass.

Interface units: ``E_MPa`` (N/mm^2), ``thickness`` mm, ``crease_width`` mm,
``density`` kg/m^3.  The crease model is the finite-width compliant crease of
Zhu & Filipov (2019): a crease of width ``w_c`` bends like a strip of the sheet,
so its rotational stiffness per unit length is ``k = crease_factor * D / w_c``
with the plate modulus ``D = E t^3 / (12 (1 - nu^2))``.  ``crease_factor`` < 1
models a scored or worked crease that is softer than the virgin sheet.

The named sheets are ``presets``; the sheet's crease law for the solver is
``Sheet.crease_law`` (``fe.creases``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ....errors import SpecError, brief

# Bounds outside which a value is a typo or not a thin elastic sheet.
BOUNDS = {
    "E_MPa": (1.0, 500_000.0),            # soft elastomer film .. steel foil
    "nu": (0.0, 0.499),
    "thickness": (0.005, 5.0),
    "crease_width": (0.001, 20.0),
    "crease_factor": (1e-4, 100.0),
    "density": (1.0, 25_000.0),
    "end_compliance": (0.0, 10.0),        # mm/N: 0 (ends as held) .. a spring of 100 N/m in series
    "crease_relaxation": (0.0, 0.9),      # share of the fold a crease's natural angle has opened (0: as folded)
    "crease_yield_deg": (0.0, 90.0),      # fold rotation where a crease yields (0: elastic)
    "crease_softening": (0.0, 1.0),       # share of a crease's stiffness left past its yield
}


@dataclass(frozen=True)
class Sheet:
    """An isotropic, linear-elastic thin sheet and its crease model (see module doc)."""

    E_MPa: float
    nu: float
    thickness: float
    crease_width: float
    crease_factor: float = 1.0
    density: float = 1000.0
    name: str = "user sheet"
    source: str = ""
    # mm/N in series with each layer: what a lab's own ends and mounting add (``rebo calibrate`` fits it from
    # specimens of several layer counts).  0 for every preset: the mechanics does not yet explain it.
    end_compliance: float = 0.0
    # share of its fold by which a crease's natural angle has relaxed toward flat (``relaxation``): the folded
    # spring is then self-stressed, and its path starts from that rest state.  0 for every preset.
    crease_relaxation: float = 0.0
    # a crease that yields (``worked``): past ``crease_yield_deg`` of fold rotation its moment keeps only
    # ``crease_softening`` of its stiffness, and a worked crease reloads on the secant.  0 (elastic) for
    # every preset: the paper gives no number.
    crease_yield_deg: float = 0.0
    crease_softening: float = 0.1
    # what a lab's own fit (``rebo calibrate``) says of its K: (cone angle deg, relative 1 sigma) at the cone
    # angles it tested, for the records of loading ``calibration_loading`` (``uncertainty.calibration_share``);
    # empty for the presets, whose calibrations are packaged.  Not in ``key``: it does not change K.
    calibration_sigma: tuple[tuple[float, float], ...] = ()
    calibration_loading: int = 0

    def __post_init__(self) -> None:
        self._check_calibration()
        for key, (lo, hi) in BOUNDS.items():
            value = _finite(key, getattr(self, key), min(max(1.0, lo), hi))
            if not lo <= value <= hi:
                raise SpecError(f"sheet.{key}", f"= {brief(value)} is outside [{brief(lo)}, {brief(hi)}] "
                                "for a thin elastic sheet", f"{key} = {brief(min(max(value, lo), hi))}")
            object.__setattr__(self, key, float(value))
        if self.crease_width < self.thickness / 10:
            raise SpecError("sheet.crease_width", f"= {brief(self.crease_width)} mm is below a tenth of the "
                            f"thickness {brief(self.thickness)} mm: no sheet folds that tightly",
                            f"crease_width >= {brief(self.thickness / 10)}")

    def _check_calibration(self) -> None:
        """The fit's spread as ``rebo calibrate`` writes it: each cone angle tested with a relative 1 sigma,
        and the loading its tests recorded (0 without them)."""
        try:
            pairs = tuple((float(a), float(g)) for a, g in self.calibration_sigma)
        except (TypeError, ValueError):
            pairs = ((math.nan, math.nan),)
        if not all(0.0 < a < 90.0 for a, _ in pairs):
            raise SpecError("sheet.calibration_cone_angles_deg", "must be cone angles in (0, 90) deg",
                            "calibration_cone_angles_deg = [30.0, 45.0]")
        if not all(0.0 <= g < 10.0 for _, g in pairs):
            raise SpecError("sheet.calibration_relative_sigma", "must be relative 1 sigmas in [0, 10)",
                            "calibration_relative_sigma = [0.03, 0.04]")
        loading = self.calibration_loading
        whole = not isinstance(loading, bool) and isinstance(loading, (int, float)) and float(loading).is_integer()
        if not whole or (int(loading) < 1 if pairs else int(loading) != 0):
            raise SpecError("sheet.calibration_loading", f"= {loading!r} must be the loading the tests recorded "
                            "(1, 2, ...) beside calibration_relative_sigma, and 0 (or absent) without it",
                            "calibration_loading = 1" if pairs else "calibration_loading = 0")
        object.__setattr__(self, "calibration_sigma", tuple(sorted(pairs)))
        object.__setattr__(self, "calibration_loading", int(loading))

    # -- derived ------------------------------------------------------------
    @property
    def plate_modulus(self) -> float:
        """D = E t^3 / (12 (1 - nu^2)) in N mm."""
        return self.E_MPa * self.thickness ** 3 / (12.0 * (1.0 - self.nu ** 2))

    @property
    def crease_stiffness(self) -> float:
        """Rotational stiffness of a crease per unit length, N mm / rad / mm."""
        return self.crease_factor * self.plate_modulus / self.crease_width

    def crease_law(self):
        """The solver's crease law of this sheet (``fe.creases``): the finite-width arc, yielding past
        ``crease_yield_deg`` when that is above 0 (``worked``)."""
        from ....fe.creases import ArcCrease, YieldingCrease

        arc = ArcCrease(self.E_MPa, self.nu, self.thickness, self.crease_width,
                        self.crease_factor * self.plate_modulus)
        if self.crease_yield_deg <= 0:
            return arc
        return YieldingCrease(arc, math.radians(self.crease_yield_deg), self.crease_softening)

    @property
    def areal_mass(self) -> float:
        """g/m^2."""
        return self.density * self.thickness

    def replace(self, **changes: Any) -> Sheet:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["plate_modulus_N_mm"] = self.plate_modulus
        d["crease_stiffness_N_mm_per_rad_per_mm"] = self.crease_stiffness
        d["areal_mass_g_per_m2"] = self.areal_mass
        return d

    def key(self) -> tuple:
        """What the mechanics depends on (name and source do not change K)."""
        return (self.E_MPa, self.nu, self.thickness, self.crease_width, self.crease_factor)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], name: str = "user sheet") -> Sheet:
        fields = {f.name for f in dataclasses.fields(cls)} - {"calibration_sigma"}
        fields |= {"calibration_cone_angles_deg", "calibration_relative_sigma"}
        aliases = {"E": "E_MPa", "E_GPa": None, "t": "thickness", "poisson": "nu", "w_c": "crease_width",
                   "grammage_gsm": None, "end_compliance_mm_per_N": "end_compliance"}
        clean: dict[str, Any] = {"name": name}
        for key, value in data.items():
            if key == "E_GPa":
                clean["E_MPa"] = _finite(key, value, 1.0) * 1000.0
                continue
            if key == "grammage_gsm":
                continue       # derived below from density if both are given
            target = aliases.get(key, key)
            if target not in fields:
                raise SpecError(f"sheet.{key}", "unknown sheet key", "one of " + ", ".join(sorted(fields)))
            clean[target] = str(value) if target in ("name", "source") else value
        angles, sigmas = clean.pop("calibration_cone_angles_deg", None), clean.pop("calibration_relative_sigma", None)
        if angles is not None or sigmas is not None:
            lists = [v if isinstance(v, (list, tuple)) else None for v in (angles, sigmas)]
            if lists[0] is None or lists[1] is None or len(lists[0]) != len(lists[1]):
                absent = "calibration_cone_angles_deg" if lists[0] is None else "calibration_relative_sigma"
                raise SpecError(f"sheet.{absent}", "must be a list beside the other calibration_ list, one cone "
                                "angle per relative sigma (as rebo calibrate writes them)",
                                "calibration_cone_angles_deg = [30.0, 45.0] with calibration_relative_sigma = "
                                "[0.03, 0.04]")
            clean["calibration_sigma"] = tuple(zip(lists[0], lists[1]))
        if "grammage_gsm" in data and "density" not in data and "thickness" in clean:
            key = "thickness" if "thickness" in data else "t"
            thickness = _finite(key, data[key], 1.0)
            if thickness > 0:                  # else __post_init__ refuses the thickness
                clean["density"] = _finite("grammage_gsm", data["grammage_gsm"], 1.0) / thickness
        missing = [k for k in ("E_MPa", "nu", "thickness", "crease_width") if k not in clean]
        if missing:
            raise SpecError(f"sheet.{missing[0]}", "is required", f"{missing[0]} = ...")
        return cls(**clean)


def _finite(key: str, value: Any, example: float) -> float:
    """``value`` as a float, or a SpecError naming ``sheet.key`` with ``example`` to try."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SpecError(f"sheet.{key}", f"must be a finite number, got {value!r}", f"{key} = {brief(example)}")
    return float(value)
