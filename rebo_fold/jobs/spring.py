"""Jobs of stiffness: ``stiffness`` (predict one design) and ``design`` (springs for a target N/m)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..choices import DesignKind
from ..errors import SpecError
from ..outputs import JobResult, OutputSet
from ..units import STIFFNESS_UNITS
from ..validate import number, whole
from . import bounds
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


def _protocol(protocol: Any, path: float | None, model: Any, design: Design, unit_layers: int, level: int,
              allow_large: bool) -> str:
    """The protocol asked for, checked: the paper's test, on the physics model, without ``path``."""
    from ..choices import Protocol

    if protocol not in tuple(Protocol):
        raise SpecError("protocol", f"= {protocol!r} is not one of: {', '.join(Protocol)}", "protocol = paper")
    if not hasattr(model, "force_stroke"):
        raise SpecError("protocol", "runs the test on the mechanics of the physics model; a fitted law has none",
                        "model = physics")
    if path is not None:
        raise SpecError("path", "is the plain nonlinear path; protocol runs the whole test, which follows its "
                        "own path", "leave path out with protocol")
    from ..stiffness.physics.lab.protocol import unit_spec

    whole(unit_layers, "unit_layers", 1, 40, example=1)
    parts = design.parts().values() if hasattr(design, "parts") else [design]
    units = [unit_spec(spec, unit_layers) for spec in parts]       # refuses a unit that does not divide a layer
    bounds.PATH_DOFS.check(sum(bounds.path_dofs(u, level) for u in units), allow_large)
    return str(protocol)


def _about(model: Any, pred: Any) -> dict[str, str]:
    """What every output of the stiffness job says of its source: model, calibration, discretisation."""
    about = {"model": model.name}
    if hasattr(model, "calibration_text"):
        about["calibration"] = model.calibration_text()
        # "discretisation: X" for a single layer, "outer: discretisation: X" per layer of a pair
        about["discretisation"] = "; ".join(n.replace("discretisation: ", "") for n in pred.notes
                                            if "discretisation:" in n)
        about["rig"] = model.rig.describe()
    else:
        about["calibration"] = getattr(model, "source", "")
        about["discretisation"] = "none (a fitted law)"
    about["units"] = "stroke mm, force N, stiffness N/m, energy J"
    return about


def stiffness(design: Design, *, model: Any = None, springs: int = 1, stacked: int = 1,
              hookean_fraction: float | None = None, plot: bool = False, csv: bool = False,
              allow_large: bool = False, path: float | None = None, path_level: int = 1,
              protocol: str | None = None, unit_layers: int = 1, cycle: int = 1,
              mount: float | None = None) -> JobResult[StiffnessValues]:
    """Predicted stiffness (N/m), usable stroke, stored energy and stress-strain of a design.

    With ``plot`` the force-stroke PNG is a single file (role ``plot``), with ``csv`` the sampled
    force-stroke curve (role ``csv``).  A model with extra facts (the physics model: discretisation,
    convergence, energy split, rig, sheet, calibration) adds them under ``physics``; its own
    force-stroke curve is the one reported, plotted and written.  The physics solve is bounded
    (``bounds.PHYSICS_DOFS``) before any work; ``allow_large`` lifts the bound.  ``path`` (mm, physics
    model, one layer spec) also follows the geometrically nonlinear path with ply contact to that stroke
    on a mesh of ``path_level`` (bounded by ``bounds.PATH_DOFS``): it is then the curve the CSV holds and
    the plot draws over the analytic one, and ``report["curve"]["path"]`` says where it limits or buckles.
    ``protocol="paper"`` (physics model) runs the paper's compression test virtually
    (``stiffness.physics.lab.protocol``: a chain of ``unit_layers``-layer paths on a mesh of ``path_level``) and
    reports its fitted K, Hookean share and R^2 under ``report["protocol"]``; its record is then the curve
    the CSV holds and the plot draws.  ``cycle`` (protocol only) is the loading it records: 2 after one
    cycle to solid, which creases that yield (``Sheet.crease_yield_deg``) remember.  ``mount`` (N/m,
    protocol only, never a default) puts a linear compliance the mechanics does not explain in series with
    the spring (``protocol.with_mount``): a hypothesis to try against a lab's data, not a design number.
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
    bounds.PHYSICS_DOFS.check(bounds.physics_dofs(design, model), allow_large)
    options: dict[str, Any] = {}
    path_level = whole(path_level, "path_level", 1, 40, example=1)
    if protocol is not None:
        protocol = _protocol(protocol, path, model, design, unit_layers, path_level, allow_large)
    elif unit_layers != 1 or cycle != 1 or mount is not None:
        key = "unit_layers" if unit_layers != 1 else "cycle" if cycle != 1 else "mount"
        raise SpecError(key, "sets the virtual test, which only protocol asks for",
                        f"protocol = paper with it, or leave {key} out")
    from ..stiffness.physics.lab.protocol import MAX_CYCLE

    cycle = whole(cycle, "cycle", 1, MAX_CYCLE, example=2)
    if mount is not None:
        mount = number(mount, "mount", 0.0, 1e7, lo_open=True, unit="N/m", example=2000)
    if path is None and protocol is None and path_level != 1:
        raise SpecError("path_level", "sets the mesh of the nonlinear path, which only path or protocol asks "
                        "for", "path = 20 with it, or leave path_level out")
    if path is not None:
        if not hasattr(model, "force_stroke"):
            raise SpecError("path", "follows the mechanics of the physics model; a fitted law has none",
                            "model = physics")
        rest = (design.outer if isinstance(design, DoubleSpec) else design).geometry.rest_length
        options["path"] = number(path, "path", 0.0, rest, lo_open=True, unit="mm", example=round(rest / 4, 1))
        options["path_level"] = path_level
        bounds.PATH_DOFS.check(bounds.path_dofs(design, options["path_level"]), allow_large)
    pred = predict(design, model)
    fraction = HOOKEAN_FRACTION if hookean_fraction is None else hookean_fraction
    if hasattr(model, "force_stroke"):          # a model with its own curve (the physics model)
        curve = model.force_stroke(design, hookean_fraction=fraction, **options)
    else:
        curve = force_stroke(design, model, stiffness=pred.stiffness, hookean_fraction=fraction)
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
    about = _about(model, pred)
    report["source"] = about
    if hasattr(model, "facts"):
        report["physics"] = model.facts(design)
    test = None
    if protocol is not None:
        from ..stiffness.physics.lab.protocol import virtual_test

        test = virtual_test(design, model, level=path_level, unit_layers=unit_layers, cycle=cycle,
                            mount_stiffness=mount)
        report["protocol"] = test.to_dict()
    out = OutputSet("stiffness")
    if plot:
        from ..formats.stiffness_plot import plot_png

        label = "double" if isinstance(design, DoubleSpec) else "single"
        # the second line says where the number comes from: the mesh of a model, the data of a law
        source = about["discretisation"] if hasattr(model, "calibration_text") else about["calibration"]
        title = f"{model.name}: {pred.stiffness:.0f} N/m\n{source}"
        nonlinear = getattr(curve, "path", None)
        paths = [] if nonlinear is None else [(f"nonlinear path, level {nonlinear.mesh['level']}",
                                               nonlinear.strokes, nonlinear.forces)]
        if test is not None:
            paths = [(f"virtual test (level {test.level} chain): {test.fit.slope:.0f} N/m over "
                      f"{test.fit.fraction:.0%} of travel", test.strokes, test.forces)]
        out.add("force_stroke.png", plot_png([(label, curve)], title=title, paths=paths),
                role="plot", bundle=False, format="png", model=model.name)
    if csv:
        from ..formats.csv import force_stroke_csv, path_csv, protocol_csv

        nonlinear = getattr(curve, "path", None)
        if test is not None:
            text = protocol_csv(test, about)
        else:
            text = force_stroke_csv(curve, about) if nonlinear is None else path_csv(nonlinear, about)
        out.add("force_stroke.csv", text.encode(), role="csv", bundle=False,
                format="csv", units="mm, N, N/m, J", model=model.name)
    warnings = tuple(f"flagged: {f}" for f in pred.flags) + spec_warnings(design)
    values = StiffnessValues(design, model, pred, curve, stress, k_stack, k_es, stacked, springs)
    return out.result(report, values, warnings)


def _design_itself(model: Any, target: float, kind: DesignKind, max_cone_angle: float | None,
                   max_diameter: float | None, stroke: float | None, layers: int | None, layer_height: float | None,
                   thickness: float | None, sheets: Sequence[Any] | None, tolerance: float, top: int,
                   map_fn: Any = None) -> Any:
    """The physics model's own search (``stiffness.physics.design.designer``): single layers of any sides and sheet."""
    import dataclasses

    from ..stiffness.design import DesignLimits
    from ..stiffness.physics.design.designer import DesignSpace
    from ..stiffness.physics.sheets.presets import resolve_sheet

    if kind is DesignKind.DOUBLE:
        raise SpecError("kind", "= double: the physics designer proposes single layers (any sides, size and "
                        "sheet reach further than a pair)", "kind = single")
    space = DesignSpace()
    if max_cone_angle is not None:
        space = dataclasses.replace(space, cone_angle=(min(space.cone_angle[0], max_cone_angle), max_cone_angle))
    if sheets is not None:
        space = dataclasses.replace(space, sheets=tuple(resolve_sheet(s) for s in sheets))
    if stroke is not None:
        space = dataclasses.replace(space, min_stroke=stroke)
    limits = DesignLimits(max_diameter=max_diameter, thickness=thickness, n_layers=layers, layer_height=layer_height)
    return model.design_for(target, limits=limits, tolerance=tolerance, top=top, space=space, map_fn=map_fn)


def _betas(d: Any) -> str:
    return "/".join(f"{b:g}" for b in d.cone_angles) + " deg"


KINDS = {DesignKind.BOTH: ("single", "double"), DesignKind.SINGLE: ("single",), DesignKind.DOUBLE: ("double",)}


def design(target: float, *, kind: DesignKind = DesignKind.BOTH, max_cone_angle: float | None = None,
           max_diameter: float | None = None, stroke: float | None = None, layers: int | None = None,
           layer_height: float | None = None, thickness: float | None = None, theta_rule: str | None = None,
           tolerance_percent: float = 2.0, grid_step: float = 1.0, top: int = 8, pick: int = 1,
           model: Any = None, plot: bool = False, patterns: bool = False,
           sheets: Sequence[Any] | None = None, allow_large: bool = False, parallel: bool = True,
           scheduler: str | None = None, workers: int | None = None) -> JobResult[Any]:
    """The single and concentric-pair springs that reach ``target`` N/m, ranked.

    ``patterns`` adds the crease patterns of the design of rank ``pick`` (the bundle);
    ``plot`` the force-stroke curves of the top three and the pick (a single file, role ``plot``).
    A model that designs itself (the physics model) searches its own space -- sides, side length,
    layer height, cone angle up to ``max_cone_angle`` (default 60 deg, limit points checked above
    45) and ``sheets`` (default: every preset) -- for single layers.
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
    confirmed_on = ""
    if hasattr(model, "design_for"):
        # each confirmation solve is bounded as `stiffness` bounds one: the specimen of the layers asked for
        from ..pattern.spec import ReboSpec

        specimen = ReboSpec(n_layers=layers) if layers is not None else ReboSpec()
        bounds.PHYSICS_DOFS.check(bounds.physics_dofs(specimen, model), allow_large)
        from contextlib import nullcontext

        from ..sweeps.engine import parallel_map

        # the confirmation solves run on Dask (local by default, or at scheduler) unless parallel is False
        engine = parallel_map(scheduler, workers) if parallel or scheduler else nullcontext((None, "in turn"))
        with engine as (map_fn, confirmed_on):
            result = _design_itself(model, target, DesignKind(kind), max_cone_angle, max_diameter, stroke, layers,
                                    layer_height, thickness, sheets, tolerance_percent / 100.0, top, map_fn)
    else:
        if sheets is not None:
            raise SpecError("sheet", "applies to the physics model only", "model = physics")
        limits = DesignLimits(max_cone_angle=max_cone_angle if max_cone_angle is not None
                              else model.domain.beta_range[1], max_diameter=max_diameter, min_stroke=stroke,
                              thickness=thickness, n_layers=layers, layer_height=layer_height,
                              theta_rule=theta_rule or "exact", kinds=KINDS[DesignKind(kind)])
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
    if hasattr(model, "caveat"):             # the physics model: what its K are not yet (its base sheet's)
        report["caveat"] = model.caveat()
    if hasattr(model, "design_for"):
        report["confirmation_solves_ran"] = confirmed_on
    return out.result(report, result)
