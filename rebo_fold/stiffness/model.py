"""Stiffness models: an object with a stated validity domain that predicts K for a spec.

A model never extrapolates silently.  Its ``Domain`` sorts every spec into one
of three classes, per parameter:

* in domain  -- the geometry and sheet the model was fitted on (within 2 %);
* flagged    -- a prediction is returned together with a flag saying why it is
  less certain (e.g. the juggler's inner layer, a = 19 mm, b = 0, which the
  paper itself paired and whose summed prediction matches the measured pair);
* refused    -- ``SpecError`` naming the parameter, the band and a value inside it.

The bands (``bands_around``) are the same for the paper's law and for a user's
calibration, centred on the geometry each was measured on:

=============  ======================  =================================
parameter      in domain               flagged (else refused)
=============  ======================  =================================
n_sides        = reference             never (other polygons: refused)
n_layers       = reference             reference/2 .. 2*reference, K scaled
                                       by the series rule K ~ 1/n_layers
layer_height   +-2 %                   +-10 %
base_side      +-2 %                   +-10 %
tuck           +-2 % of base_side      0 .. reference + 10 % of base_side
thickness      +-2 %                   +-5 % (K ~ t^3 if bending dominates;
                                       another sheet: calibrate)
cone_angle     measured range          never (no data outside it)
=============  ======================  =================================

Why these widths: the paper reports 540 N/m and 700 N/m at the same 35 deg for
two sizes, so size changes of tens of percent change K by tens of percent and a
size law cannot be read from the data -- only small departures are flagged.
The tuck is allowed down to 0 because the juggler's inner layer (b = 0) plus
its outer layer (b = 5) are predicted at 1036.6 N/m against 1035 measured.

A physics model (``stiffness.physics.PhysicsModel``, a refined shell) or any
other model plugs in by providing ``name``, ``domain``, ``stiffness(params)``
(vectorised) -- see ``StiffnessModel``; an optional ``notes(spec)`` adds lines
(discretisation, rig) to the ``Prediction``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from ..errors import SpecError, brief
from ..pattern.spec import BUCKLING_WARN_DEG, ReboSpec
from ..tolerances import TOL

IN_DOMAIN, FLAGGED, REFUSED = 0, 1, 2

# The paper's test specimens (reading B: base_side = a, tuck = b).
SPECIMEN = {"n_sides": 6, "n_layers": 8, "layer_height": 10.0, "base_side": 20.0, "tuck": 6.0,
            "thickness": 0.2}
SPECIMEN_MATERIAL = "8 mil (0.2 mm) polyester-coated synthetic paper, seams glued with transfer tape"

EXACT_TOL = 0.02      # relative departure still counted as the fitted geometry
FLAG_TOL = 0.10       # relative departure that is predicted, but flagged
THICKNESS_FLAG_TOL = 0.05   # narrower: a bending-dominated sheet's K goes roughly as thickness^3


@dataclass(frozen=True)
class Band:
    """Accepted values of one spec parameter: ``exact`` (no flag) inside ``flag`` (flagged)."""

    parameter: str
    reference: float
    exact: tuple[float, float]
    flag: tuple[float, float]
    why: str        # shown with a flag or a refusal

    def classify(self, values: np.ndarray) -> np.ndarray:
        v = np.asarray(values, dtype=float)
        eps = TOL.bound * max(1.0, abs(self.reference))
        inside = (v >= self.exact[0] - eps) & (v <= self.exact[1] + eps)
        near = (v >= self.flag[0] - eps) & (v <= self.flag[1] + eps)
        return np.where(inside, IN_DOMAIN, np.where(near, FLAGGED, REFUSED)).astype(np.int8)


def bands_around(reference: Mapping[str, float]) -> tuple[Band, ...]:
    """The flag/refuse bands of a model fitted on ``reference`` geometry (see module doc)."""
    n, nl = float(reference["n_sides"]), float(reference["n_layers"])
    a, b = float(reference["base_side"]), float(reference["tuck"])
    t = float(reference["thickness"])

    def rel(name: str, why: str) -> Band:
        r = float(reference[name])
        return Band(name, r, (r * (1 - EXACT_TOL), r * (1 + EXACT_TOL)),
                    (r * (1 - FLAG_TOL), r * (1 + FLAG_TOL)), why)

    return (
        Band("n_sides", n, (n, n), (n, n), "the law was measured on one polygon only"),
        Band("n_layers", nl, (nl, nl), (nl / 2, nl * 2),
             f"scaled from {nl:g} layers by the series rule K ~ 1/n_layers"),
        rel("layer_height", "layer height differs from the measured springs"),
        rel("base_side", "base side differs from the measured springs"),
        Band("tuck", b, (b - EXACT_TOL * a, b + EXACT_TOL * a), (0.0, b + FLAG_TOL * a),
             "tuck differs from the measured springs"),
        Band("thickness", t, (t * (1 - EXACT_TOL), t * (1 + EXACT_TOL)),
             (t * (1 - THICKNESS_FLAG_TOL), t * (1 + THICKNESS_FLAG_TOL)),
             "sheet thickness differs from the calibrated sheet; calibrate your own sheet"),
    )


@dataclass(frozen=True)
class Domain:
    """Where a model may be used: geometry bands, material and cone-angle range (deg)."""

    bands: tuple[Band, ...]
    beta_range: tuple[float, float]
    material: str

    @property
    def reference(self) -> dict[str, float]:
        return {b.parameter: b.reference for b in self.bands}

    def classify(self, params: Mapping[str, Any]) -> np.ndarray:
        """Vectorised: IN_DOMAIN, FLAGGED or REFUSED per candidate (broadcast over params)."""
        beta = np.asarray(params["cone_angle"], dtype=float)
        lo, hi = self.beta_range
        status = np.where((beta >= lo - TOL.bound) & (beta <= hi + TOL.bound), IN_DOMAIN, REFUSED).astype(np.int8)
        for band in self.bands:
            if band.parameter in params:
                status = np.maximum(status, band.classify(params[band.parameter]))
        return status

    def check(self, spec: ReboSpec, model_name: str) -> tuple[str, ...]:
        """The flags for ``spec``; raises SpecError naming the first refused parameter."""
        lo, hi = self.beta_range
        if not lo - TOL.bound <= spec.cone_angle <= hi + TOL.bound:
            near = min(max(spec.cone_angle, lo), hi)
            raise SpecError("cone_angle", f"= {brief(spec.cone_angle)} deg is outside the range "
                            f"[{brief(lo)}, {brief(hi)}] deg that model '{model_name}' was measured on "
                            "(no silent extrapolation)", f"cone_angle = {brief(near)}")
        flags = []
        for band in self.bands:
            value = float(getattr(spec, band.parameter))
            status = int(band.classify(np.array(value)))
            if status == REFUSED:
                lo_f, hi_f = band.flag
                near = min(max(value, lo_f), hi_f)
                raise SpecError(band.parameter, f"= {brief(value)} is outside [{brief(lo_f)}, {brief(hi_f)}], "
                                f"where model '{model_name}' can be used ({band.why})",
                                f"{band.parameter} = {brief(near)}, or a calibration for this geometry")
            if status == FLAGGED:
                why = band.why
                if band.parameter == "thickness":
                    why += f" (if bending dominates, K ~ t^3: {((value / band.reference) ** 3 - 1) * 100:+.0f} %)"
                flags.append(f"{band.parameter} = {brief(value)} (measured: {brief(band.reference)}): {why}")
        return tuple(flags)


class StiffnessModel(Protocol):
    """What every stiffness model provides (interface units: N/m, mm, degrees)."""

    @property
    def name(self) -> str: ...

    @property
    def domain(self) -> Domain: ...

    def stiffness(self, params: Mapping[str, Any]) -> np.ndarray:
        """K in N/m for broadcastable arrays of spec fields; no domain check."""
        ...


@dataclass(frozen=True)
class LinearBetaLaw:
    """K = slope * beta_deg + intercept (N/m) on the reference geometry, scaled by the
    series rule for other layer counts.  The paper's fit and user calibrations."""

    name: str
    slope: float             # N/m per degree
    intercept: float         # N/m
    r_squared: float
    domain: Domain
    source: str
    points: tuple[tuple[float, float], ...] = ()   # (beta_deg, K N/m) it was fitted on, if known

    @property
    def reference_layers(self) -> float:
        return self.domain.reference["n_layers"]

    def stiffness(self, params: Mapping[str, Any]) -> np.ndarray:
        beta = np.asarray(params["cone_angle"], dtype=float)
        layers = np.asarray(params.get("n_layers", self.reference_layers), dtype=float)
        return (self.slope * beta + self.intercept) * (self.reference_layers / layers)

    def beta_for(self, stiffness: float, n_layers: float | None = None) -> float:
        """The cone angle (deg) at which the law gives ``stiffness`` (closed form)."""
        scale = (n_layers or self.reference_layers) / self.reference_layers
        return (stiffness * scale - self.intercept) / self.slope

    def describe(self) -> dict[str, Any]:
        sign = "-" if self.intercept < 0 else "+"
        return {"name": self.name, "law": f"K = {self.slope:.4f} * beta_deg {sign} {abs(self.intercept):.4f} N/m",
                "r_squared": self.r_squared, "beta_range_deg": list(self.domain.beta_range),
                "reference": self.domain.reference, "material": self.domain.material, "source": self.source}


PAPER_LAW = LinearBetaLaw(
    name="paper fitted law",
    slope=16.0571, intercept=-43.7143, r_squared=0.9548,
    domain=Domain(bands_around(SPECIMEN), (15.0, 45.0), SPECIMEN_MATERIAL),
    source="Chen et al., arXiv 1910.13584: single-layer specimens, beta 15..45 deg",
)


@dataclass(frozen=True)
class Prediction:
    """Predicted axial stiffness of a single or double REBO (N/m), with its flags."""

    stiffness: float                          # N/m
    model: str
    flags: tuple[str, ...] = ()
    layers: tuple[tuple[str, float], ...] = ()   # (part name, N/m) for each concentric layer
    buckling_margin: float = 0.0              # deg below the 45 deg buckling limit (largest beta)
    notes: tuple[str, ...] = field(default=())

    @property
    def in_domain(self) -> bool:
        return not self.flags

    def to_dict(self) -> dict[str, Any]:
        return {"stiffness_N_per_m": self.stiffness, "model": self.model, "in_domain": self.in_domain,
                "flags": list(self.flags), "layers": {k: v for k, v in self.layers},
                "buckling_margin_deg": self.buckling_margin, "notes": list(self.notes)}


def spec_params(spec: ReboSpec) -> dict[str, float]:
    return {name: float(getattr(spec, name)) for name in
            ("cone_angle", "n_sides", "n_layers", "layer_height", "base_side", "tuck", "thickness")}


def predict_single(spec: ReboSpec, model: StiffnessModel = PAPER_LAW) -> tuple[float, tuple[str, ...]]:
    """K (N/m) and flags of one layer; SpecError if the model cannot be used for it."""
    flags = model.domain.check(spec, model.name)
    return float(model.stiffness(spec_params(spec))), flags


def predict(design: Any, model: StiffnessModel = PAPER_LAW) -> Prediction:
    """Predicted stiffness of a ReboSpec or DoubleSpec (concentric layers add)."""
    from ..pattern.double import DoubleSpec
    from .combine import parallel

    parts = design.parts() if isinstance(design, DoubleSpec) else {"single": design}
    values: list[tuple[str, float]] = []
    flags: list[str] = []
    extra: list[str] = []
    for name, spec in parts.items():
        k, f = predict_single(spec, model)
        values.append((name, k))
        prefix = f"{name}: " if len(parts) > 1 else ""
        flags.extend(prefix + x for x in f)
        if hasattr(model, "notes"):          # e.g. the physics model's discretisation and rig
            extra.extend(prefix + x for x in model.notes(spec))
    notes: tuple[str, ...] = ("concentric layers act as parallel springs: stiffness adds",) if len(parts) > 1 else ()
    notes += tuple(extra)
    beta_max = max(s.cone_angle for s in parts.values())
    return Prediction(stiffness=parallel(*(k for _, k in values)), model=model.name, flags=tuple(flags),
                      layers=tuple(values), buckling_margin=BUCKLING_WARN_DEG - beta_max, notes=notes)
