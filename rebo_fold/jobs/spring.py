"""Jobs of stiffness: ``stiffness`` (predict one design) and ``design`` (springs for a target N/m)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..choices import DesignKind
from ..outputs import JobResult, OutputSet
from ..units import STIFFNESS_UNITS
from ..validate import number, whole
from .inputs import Design, spec_warnings

MAX_COUNT = 1000        # springs in parallel or in series: beyond this it is not a robot


def _count(value: int, name: str) -> int:
    return whole(value, name, 1, MAX_COUNT, example=3)


def _model_or_law(model: Any) -> Any:
    from ..stiffness.model import PAPER_LAW

    return PAPER_LAW if model is None else model


@dataclass(frozen=True)
class StiffnessValues:
    design: Design
    model: Any                  # the StiffnessModel used
    prediction: Any             # stiffness.model.Prediction
    curve: Any                  # stiffness.curve.ForceStrokeCurve
    stress: Any                 # stiffness.stress.StressStrain
    stack_stiffness: float      # N/m of `stacked` springs in series
    effective_stiffness: float  # N/m of `springs` such stacks in parallel
    stacked: int
    springs: int


def stiffness(design: Design, *, model: Any = None, springs: int = 1, stacked: int = 1,
              hookean_fraction: float | None = None, plot: bool = False) -> JobResult[StiffnessValues]:
    """Predicted stiffness (N/m), usable stroke, stored energy and stress-strain of a design.

    With ``plot`` the force-stroke PNG is a single file (role ``plot``).
    """
    from ..pattern.double import DoubleSpec
    from ..stiffness.combine import robot_stiffness, series
    from ..stiffness.curve import HOOKEAN_FRACTION, force_stroke
    from ..stiffness.model import predict
    from ..stiffness.stress import stress_strain

    springs, stacked = _count(springs, "springs"), _count(stacked, "stacked")
    if hookean_fraction is not None:
        hookean_fraction = number(hookean_fraction, "hookean_fraction", 0.05, 0.99, example=0.8)
    model = _model_or_law(model)
    pred = predict(design, model)
    curve = force_stroke(design, model, stiffness=pred.stiffness,
                         hookean_fraction=HOOKEAN_FRACTION if hookean_fraction is None else hookean_fraction)
    stress = stress_strain(design, pred.stiffness)
    k_stack = series(*([pred.stiffness] * stacked))
    k_es = robot_stiffness(k_stack, springs)
    report = {
        "units": STIFFNESS_UNITS, "design": design.to_dict(), "model": model.describe(),
        "prediction": pred.to_dict(), "curve": curve.to_dict(),
        "stress_strain": {**stress.to_dict(),
                          "strain_at_usable_stroke": float(stress.strain(curve.usable_stroke)),
                          "stress_at_usable_stroke_kPa": float(stress.stress_kPa(curve.force(curve.usable_stroke)))},
        "combination": {"stacked_in_series": stacked, "springs_in_parallel": springs,
                        "stack_stiffness_N_per_m": k_stack, "effective_stiffness_N_per_m": k_es},
    }
    out = OutputSet("stiffness")
    if plot:
        from ..formats.stiffness_plot import plot_png

        label = "double" if isinstance(design, DoubleSpec) else "single"
        out.add("force_stroke.png", plot_png([(label, curve)], title=f"{model.name}: {pred.stiffness:.0f} N/m"),
                role="plot", bundle=False, format="png")
    warnings = tuple(f"flagged: {f}" for f in pred.flags) + spec_warnings(design)
    values = StiffnessValues(design, model, pred, curve, stress, k_stack, k_es, stacked, springs)
    return out.result(report, values, warnings)


def _betas(d: Any) -> str:
    return "/".join(f"{b:g}" for b in d.cone_angles) + " deg"


KINDS = {DesignKind.BOTH: ("single", "double"), DesignKind.SINGLE: ("single",), DesignKind.DOUBLE: ("double",)}


def design(target: float, *, kind: DesignKind = DesignKind.BOTH, max_cone_angle: float | None = None,
           max_diameter: float | None = None, stroke: float | None = None, layers: int | None = None,
           layer_height: float | None = None, thickness: float | None = None, theta_rule: str | None = None,
           tolerance_percent: float = 2.0, grid_step: float = 1.0, top: int = 8, pick: int = 1,
           model: Any = None, plot: bool = False, patterns: bool = False) -> JobResult[Any]:
    """The single and concentric-pair springs that reach ``target`` N/m, ranked.

    ``patterns`` adds the crease patterns of the design of rank ``pick`` (the bundle);
    ``plot`` the force-stroke curves of the top three and the pick (a single file, role ``plot``).
    """
    from ..stiffness.curve import force_stroke
    from ..stiffness.design import DesignLimits
    from ..stiffness.design import design as find_designs
    from ..stiffness.design import pick as pick_design
    from .flat import pattern as pattern_job

    target = number(target, "stiffness", 1.0, 1e6, unit="N/m", example=1000.0)   # the target, as the kernel names it
    tolerance_percent = number(tolerance_percent, "tolerance_percent", 0.0, 50.0, lo_open=True, unit="%",
                               example=2.0)
    grid_step = number(grid_step, "grid_step", 0.05, 10.0, unit="deg", example=1.0)
    top = whole(top, "top", 1, 100, example=8)
    pick = whole(pick, "pick", 1, top, example=1)
    for name, value, lo, hi, unit in (("max_cone_angle", max_cone_angle, 1.0, 89.0, "deg"),
                                      ("max_diameter", max_diameter, 1.0, 1e4, "mm"),
                                      ("stroke", stroke, 0.0, 1e4, "mm"),
                                      ("layer_height", layer_height, 0.5, 500.0, "mm"),
                                      ("thickness", thickness, 0.01, 5.0, "mm")):
        if value is not None:
            number(value, name, lo, hi, unit=unit)
    if layers is not None:
        whole(layers, "layers", 1, 1000, example=8)
    model = _model_or_law(model)
    limits = DesignLimits(max_cone_angle=max_cone_angle if max_cone_angle is not None else model.domain.beta_range[1],
                          max_diameter=max_diameter, min_stroke=stroke, thickness=thickness, n_layers=layers,
                          layer_height=layer_height, theta_rule=theta_rule or "exact", kinds=KINDS[DesignKind(kind)])
    result = find_designs(target, model=model, limits=limits, tolerance=tolerance_percent / 100.0,
                          grid_step=grid_step, top=top)
    chosen = pick_design(result, pick)
    out = OutputSet("design")
    if plot:
        from ..formats.stiffness_plot import plot_png

        curves = [(f"#{i} " + _betas(d), force_stroke(d.spec, model, stiffness=d.stiffness))
                  for i, d in enumerate(result.designs[:3], 1)]
        if pick > 3:
            curves = [(f"#{pick} " + _betas(chosen), force_stroke(chosen.spec, model, stiffness=chosen.stiffness))] \
                + curves
        out.add("design.png", plot_png(curves, title=f"designs for {target:g} N/m ({model.name})"),
                role="plot", bundle=False, format="png")
    if patterns:
        chosen_files = pattern_job(chosen.spec, command="design")
        for f in chosen_files.files:
            out.add(f.path, f.data, **f.meta)
        out.extra.update(chosen_files.extra)
        out.extra["design"] = {"units": STIFFNESS_UNITS, "target_N_per_m": result.target,
                               "tolerance": result.tolerance, "model": model.describe(), **chosen.to_dict()}
    report = {**result.to_dict(), "chosen_rank": pick}
    return out.result(report, result)
