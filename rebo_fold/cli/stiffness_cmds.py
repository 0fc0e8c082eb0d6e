"""`rebo stiffness` (predict one design) and `rebo design` (springs for a target stiffness)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from . import app
from .spec_options import (BaseSideOpt, ConeAngleOpt, GlueTabOpt, LayerHeightOpt, LayersOpt, PresetOpt,
                           SidesOpt, SpecFileOpt, ThetaRuleOpt, ThicknessOpt, TuckOpt, check_output_file,
                           overrides, resolve, warn_specs)
from ..errors import SpecError

UNITS = {"stiffness": "N/m", "length": "mm", "force": "N", "energy": "J", "angle": "deg", "stress": "kPa"}

JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
PlotOpt = Annotated[Optional[Path], typer.Option("--plot", help="Write the force-stroke plot to FILE.png.",
                                                 dir_okay=False)]
ForceOpt = Annotated[bool, typer.Option("--force", help="Overwrite existing files.")]
CalibrationOpt = Annotated[Optional[Path], typer.Option(
    "--calibration", help="Measured K per cone angle for your sheet (.csv or .toml), fitted like the paper.",
    dir_okay=False)]
HookeanOpt = Annotated[Optional[float], typer.Option(
    "--hookean-fraction", help="Share of the stroke to solid that is Hookean [0.8].")]


def _model(calibration: Path | None):
    from ..stiffness.calibration import load_calibration
    from ..stiffness.model import PAPER_LAW

    return load_calibration(calibration) if calibration else PAPER_LAW


def _check_plot(plot: Path | None, force: bool) -> None:
    if plot is not None:
        check_output_file(plot, force, (".png",), "--plot")


def _write_plot(plot: Path, curves, title: str) -> None:
    from ..formats.writer import atomic_write
    from ..formats.stiffness_plot import plot_png

    atomic_write(plot, plot_png(curves, title=title))
    typer.echo(f"{plot}  (force-stroke plot)", err=True)


def _count(value: int, flag: str) -> int:
    if value < 1:
        raise SpecError(flag, f"= {value} must be >= 1", f"{flag} 3")
    return value


def _model_text(model) -> str:
    lo, hi = model.domain.beta_range
    law = model.describe().get("law", "") if hasattr(model, "describe") else ""
    r2 = getattr(model, "r_squared", None)
    return f"{model.name}: {law}" + (f" (R^2 {r2:.4f})" if r2 is not None else "") + f", beta {lo:g}-{hi:g} deg"


@app.command()
def stiffness(
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    sides: SidesOpt = None, layers: LayersOpt = None, layer_height: LayerHeightOpt = None,
    cone_angle: ConeAngleOpt = None, base_side: BaseSideOpt = None, tuck: TuckOpt = None,
    theta_rule: ThetaRuleOpt = None, thickness: ThicknessOpt = None, glue_tab: GlueTabOpt = None,
    calibration: CalibrationOpt = None, hookean_fraction: HookeanOpt = None,
    springs: Annotated[int, typer.Option("--springs", help="Springs in parallel on a robot (K_es = N K).")] = 1,
    stacked: Annotated[int, typer.Option("--stacked", help="Springs stacked end to end (1/K = sum 1/K_i).")] = 1,
    as_json: JsonOpt = False, plot: PlotOpt = None, force: ForceOpt = False,
) -> None:
    """Predict the stiffness (N/m), usable stroke and stored energy of a design, with a force-stroke plot."""
    from ..pattern.double import design_parts as parts
    from ..stiffness.combine import robot_stiffness, series
    from ..formats.text import ascii_plot
    from ..stiffness.curve import HOOKEAN_FRACTION, force_stroke, plies_per_half_layer
    from ..stiffness.model import predict
    from ..stiffness.stress import stress_strain

    _check_plot(plot, force)
    springs, stacked = _count(springs, "--springs"), _count(stacked, "--stacked")
    design = resolve(preset, spec, overrides(
        n_sides=sides, n_layers=layers, layer_height=layer_height, cone_angle=cone_angle,
        base_side=base_side, tuck=tuck, theta_rule=theta_rule, thickness=thickness, glue_tab=glue_tab))
    model = _model(calibration)
    pred = predict(design, model)
    curve = force_stroke(design, model, stiffness=pred.stiffness,
                         hookean_fraction=hookean_fraction if hookean_fraction is not None else HOOKEAN_FRACTION)
    stress = stress_strain(design, pred.stiffness)
    k_stack = series(*([pred.stiffness] * stacked))
    k_es = robot_stiffness(k_stack, springs)
    for f in pred.flags:
        typer.echo(f"rebo: warning: flagged: {f}", err=True)
    warn_specs(parts(design))
    report = {
        "units": UNITS, "design": design.to_dict(), "model": model.describe(), "prediction": pred.to_dict(),
        "curve": curve.to_dict(), "stress_strain": {**stress.to_dict(),
                                                    "strain_at_usable_stroke": float(stress.strain(curve.usable_stroke)),
                                                    "stress_at_usable_stroke_kPa":
                                                        float(stress.stress_kPa(curve.force(curve.usable_stroke)))},
        "combination": {"stacked_in_series": stacked, "springs_in_parallel": springs,
                        "stack_stiffness_N_per_m": k_stack, "effective_stiffness_N_per_m": k_es},
    }
    if plot is not None:
        label = "double" if hasattr(design, "outer") else "single"
        _write_plot(plot, [(label, curve)], f"{model.name}: {pred.stiffness:.0f} N/m")
        report["plot"] = str(plot)
    if as_json:
        typer.echo(json.dumps(report, indent=1))
        return
    first = next(iter(parts(design).values()))
    status = "in domain" if pred.in_domain else f"FLAGGED ({len(pred.flags)} flag(s), see below)"
    rows = [("model", _model_text(model)), ("stiffness", f"{pred.stiffness:.1f} N/m  [{status}]")]
    if len(pred.layers) > 1:
        rows += [(f"  {name}", f"{k:.1f} N/m") for name, k in pred.layers]
        rows.append(("  nesting clearance", f"{design.clearance:.3f} mm (need {design.required_clearance:.3f})"))
    rows += [
        ("buckling margin", f"{pred.buckling_margin:.1f} deg below 45 deg"),
        ("rest length", f"{curve.rest_length:.1f} mm"),
        ("stack height", f"{curve.stack_height:.2f} mm ({plies_per_half_layer(first)} plies per half-layer "
                         "at the seam: panel, fin inner ply, glue tab)"),
        ("usable stroke", f"{curve.usable_stroke:.1f} mm (Hookean, {curve.hookean_fraction:.0%} of "
                          f"{curve.solid_stroke:.1f} mm to solid)"),
        ("force at usable stroke", f"{float(curve.force(curve.usable_stroke)):.1f} N"),
        ("stored energy", f"{curve.stored_energy:.3f} J (1/2 K x^2 at the usable stroke)"),
        ("effective area", f"{stress.area_mm2:.1f} mm^2 (paper: 3 sqrt(3) (a_o - b_o)^2)"),
        ("effective modulus", f"{stress.modulus_kPa:.1f} kPa (K L0 / A)"),
        ("at the usable stroke", f"strain {report['stress_strain']['strain_at_usable_stroke']:.3f}, stress "
                                 f"{report['stress_strain']['stress_at_usable_stroke_kPa']:.1f} kPa"),
    ]
    if stacked > 1:
        rows.append((f"{stacked} stacked in series", f"{k_stack:.1f} N/m"))
    if springs > 1:
        rows.append((f"K_es, {springs} in parallel", f"{k_es:.1f} N/m"))
    width = max(len(r[0]) for r in rows)
    for key, value in rows:
        typer.echo(f"{key:<{width}}  {value}")
    for f in pred.flags:
        typer.echo(f"flag: {f}")
    typer.echo("")
    typer.echo(ascii_plot(curve))


@app.command("design")
def design_cmd(
    stiffness: Annotated[float, typer.Option("--stiffness", help="Target axial stiffness, N/m.")],
    max_cone_angle: Annotated[Optional[float], typer.Option(
        "--max-cone-angle", help="Largest cone angle, deg [45, the buckling limit].")] = None,
    max_diameter: Annotated[Optional[float], typer.Option(
        "--max-diameter", help="Largest outer diameter across the fin tips, mm.")] = None,
    stroke: Annotated[Optional[float], typer.Option("--stroke", help="Usable stroke needed, mm.")] = None,
    layers: LayersOpt = None, layer_height: LayerHeightOpt = None, thickness: ThicknessOpt = None,
    theta_rule: ThetaRuleOpt = None,
    kind: Annotated[str, typer.Option("--kind", help="single, double or both.")] = "both",
    tolerance: Annotated[float, typer.Option("--tolerance", help="Accepted error, percent.")] = 2.0,
    grid_step: Annotated[float, typer.Option("--grid-step", help="Cone-angle grid, deg.")] = 1.0,
    top: Annotated[int, typer.Option("--top", help="Number of designs listed.")] = 8,
    pick: Annotated[int, typer.Option("--pick", help="Rank of the design written by --out / plotted.")] = 1,
    calibration: CalibrationOpt = None,
    as_json: JsonOpt = False, plot: PlotOpt = None,
    out: Annotated[Optional[Path], typer.Option("--out", help="Write the chosen design's patterns and a "
                                                "manifest to this folder.", file_okay=False)] = None,
    force: ForceOpt = False,
) -> None:
    """Find the single or concentric-pair springs that reach a target stiffness, ranked."""
    from ..stiffness.curve import force_stroke
    from ..stiffness.design import DesignLimits, design, pick as pick_design

    _check_plot(plot, force)
    kinds = {"both": ("single", "double"), "single": ("single",), "double": ("double",)}
    if kind not in kinds:
        raise SpecError("--kind", f"= {kind!r} is not one of single, double, both", "--kind both")
    model = _model(calibration)
    limits = DesignLimits(max_cone_angle=max_cone_angle if max_cone_angle is not None else
                          model.domain.beta_range[1],
                          max_diameter=max_diameter, min_stroke=stroke, thickness=thickness, n_layers=layers,
                          layer_height=layer_height, theta_rule=theta_rule or "exact", kinds=kinds[kind])
    result = design(stiffness, model=model, limits=limits, tolerance=tolerance / 100.0, grid_step=grid_step,
                    top=top)
    chosen = pick_design(result, pick)
    outputs = None
    if out is not None:
        outputs = _design_outputs(chosen, result, model)
        if not force:                      # refuse before anything is written (the plot included)
            clash = [p for p in outputs.targets(out) if p.exists()]
            if clash:
                raise FileExistsError(f"{clash[0]} exists; pass --force to overwrite")
    if plot is not None:
        curves = [(f"#{i} " + _betas(d), force_stroke(d.spec, model, stiffness=d.stiffness))
                  for i, d in enumerate(result.designs[:3], 1)]
        chosen_curve = (f"#{pick} " + _betas(chosen), force_stroke(chosen.spec, model, stiffness=chosen.stiffness))
        if pick > 3:
            curves = [chosen_curve] + curves
        _write_plot(plot, curves, f"designs for {stiffness:g} N/m ({model.name})")
    if outputs is not None:
        manifest = outputs.commit(out, force=force)
        typer.echo(f"{manifest}  (manifest, {len(outputs.files)} pattern file(s))", err=True)
    if as_json:
        payload = result.to_dict()
        payload["chosen_rank"] = pick
        if out is not None:
            payload["out"] = str(out)
        typer.echo(json.dumps(payload, indent=1))
        return
    typer.echo(_table(result, pick))


def _betas(d) -> str:
    return "/".join(f"{b:g}" for b in d.cone_angles) + " deg"


def _design_outputs(chosen, result, model):
    from ..formats.bundle import pattern_outputs

    outputs = pattern_outputs(chosen.spec, command="design")
    outputs.extra["design"] = {"units": UNITS, "target_N_per_m": result.target, "tolerance": result.tolerance,
                               "model": model.describe(), **chosen.to_dict()}
    return outputs


def _table(result, pick: int) -> str:
    from ..stiffness.design import FIT_ALLOWANCE

    lines = [f"target {result.target:g} N/m, tolerance {result.tolerance:.0%}, model: {result.model}",
             f"{'rank':>4} {'kind':<6} {'beta_o':>7} {'beta_i':>7} {'K N/m':>8} {'error':>7} "
             f"{'clear mm':>9} {'stroke mm':>9} {'energy J':>8} {'margin deg':>10} {'D mm':>6} {'flags':>5}"]
    for i, d in enumerate(result.designs, 1):
        bi = f"{d.cone_angles[1]:7.2f}" if d.kind == "double" else f"{'-':>7}"
        clear = f"{d.clearance:9.3f}" if d.clearance is not None else f"{'-':>9}"
        mark = "*" if i == pick else " "
        error = d.error if abs(d.error) >= 5e-5 else 0.0      # no "-0.00%"
        lines.append(f"{i:>3}{mark} {d.kind:<6} {d.cone_angles[0]:7.2f} {bi} {d.stiffness:8.1f} {error:+7.2%} "
                     f"{clear} {d.usable_stroke:9.1f} {d.stored_energy:8.3f} {d.buckling_margin:10.2f} "
                     f"{d.outer_diameter:6.1f} {len(d.flags):>5}")
    chosen = result.designs[pick - 1]
    lines.append("")
    lines.append(f"* chosen: rank {pick}, {chosen.kind} {_betas(chosen)} ({chosen.origin})")
    if chosen.kind == "double":
        o, n = chosen.spec.outer, chosen.spec.inner
        lines.append(f"  outer: base_side {o.base_side:g} mm, tuck {o.tuck:g} mm; "
                     f"inner: base_side {n.base_side:g} mm, tuck {n.tuck:g} mm")
    lines.extend(f"  flag: {f}" for f in chosen.flags)
    lines.append("")
    if any(d.kind == "double" for d in result.designs):
        lines.append(f"clear mm: nesting clearance (required {chosen_required(result):.3f} mm "
                     f"+ {FIT_ALLOWANCE:g} mm fit allowance for hand folding)")
    lines.append("stroke: usable (Hookean) stroke; energy: 1/2 K x^2 at that stroke; margin: to the 45 deg "
                 "buckling limit; D: across the fin tips")
    return "\n".join(lines)


def chosen_required(result) -> float:
    return next(d.required_clearance for d in result.designs if d.required_clearance is not None)
