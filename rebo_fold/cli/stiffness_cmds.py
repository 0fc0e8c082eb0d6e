"""`rebo stiffness` (predict one design) and `rebo design` (springs for a target stiffness)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ..choices import DesignKind, ModelName, Protocol, Twist
from .app import app
from .output import echo_json, out_folder, warn
from .spec_options import (
    AllowLargeOpt,
    DesignFlags,
    ForceOpt,
    JsonOpt,
    LayerHeightOpt,
    LayersOpt,
    ThetaRuleOpt,
    ThicknessOpt,
    takes_design,
)

PlotOpt = Annotated[Optional[Path], typer.Option("--plot", help="Write the force-stroke plot to FILE.png.",
                                                 dir_okay=False)]
CalibrationOpt = Annotated[Optional[Path], typer.Option(
    "--calibration", help="Measured K per cone angle for your sheet (.csv or .toml), fitted like the paper.",
    dir_okay=False)]
HookeanOpt = Annotated[Optional[float], typer.Option(
    "--hookean-fraction", help="Share of the stroke to solid that is Hookean [0.8].")]
ModelOpt = Annotated[Optional[ModelName], typer.Option(
    "--model", help="law (the paper's fitted law, the default) or physics (the shell model of the folded sheet).")]
SheetOpt = Annotated[Optional[str], typer.Option(
    "--sheet", help="Physics: a preset sheet (synthetic-paper-8mil, pet-film, card-300gsm, polyimide-film) "
                    "or a FILE.toml [synthetic-paper-8mil].")]
LevelOpt = Annotated[Optional[str], typer.Option(
    "--level", help="Physics mesh: fast (extrapolated from levels 2 and 3), converged (level 6) or a whole "
                    "level [fast].")]
TwistOpt = Annotated[Optional[Twist], typer.Option("--twist", help="Physics rig: top plate twist held or free [held].")]
CsvOpt = Annotated[Optional[Path], typer.Option("--csv", help="Write the force-stroke curve to FILE.csv.",
                                               dir_okay=False)]


def _model(calibration: Path | None, model: ModelName | None = None, sheet: str | None = None,
           level: str | None = None, twist: Twist | None = None):
    from ..jobs.inputs import stiffness_model

    return stiffness_model(model, sheet=sheet, level=level, twist=twist, calibration=calibration)


def _check_plot(plot: Path | None, force: bool, flag: str = "--plot", suffix: str = ".png") -> None:
    from ..outputs import check_file

    if plot is not None:
        check_file(plot, force, (suffix,), flag)


def _write_plot(plot: Path, result, force: bool, role: str = "plot", suffix: str = ".png",
                what: str = "force-stroke plot") -> None:
    from ..outputs import write_file

    write_file(plot, result.file(role).data, force, (suffix,), f"--{role}")
    typer.echo(f"{plot}  ({what})", err=True)


def _model_text(model) -> str:
    lo, hi = model.domain.beta_range
    if hasattr(model, "calibration_text"):          # the physics model names its own sheet and mesh
        return model.name
    law = model.describe().get("law", "") if hasattr(model, "describe") else ""
    r2 = getattr(model, "r_squared", None)
    return f"{model.name}: {law}" + (f" (R^2 {r2:.4f})" if r2 is not None else "") + f", beta {lo:g}-{hi:g} deg"


def _path_rows(p: dict) -> list[tuple[str, str]]:
    """What the nonlinear path found: how far it went, its limit point, bifurcation, contact, secant."""
    s, f = p["stroke_mm"], p["force_N"]
    mesh = p["mesh"]
    rows = [("nonlinear path", f"corotational shell + ply contact, level {mesh['level']}, {mesh['dofs']} DOFs: "
                               f"{p['reached_stroke_mm']:.3g} of {p['target_stroke_mm']:.3g} mm in "
                               f"{len(s) - 1} steps, {p['seconds']:.1f} s"),
            ("  tangent at rest", f"{p['initial_stiffness_N_per_m']:.1f} N/m (the same mesh's linear K)"),
            ("  secant at the end", f"{f[-1] / s[-1] * 1000:.1f} N/m ({f[-1]:.2f} N at {s[-1]:.3g} mm)")]
    lim = p["limit_point"]
    rows.append(("  first limit point", f"{lim['force_N']:.2f} N at {lim['stroke_mm']:.3g} mm" if lim else "none"))
    bif = p["first_bifurcation_stroke_mm"]
    rows.append(("  first bifurcation", f"at {bif:.3g} mm (a negative pivot with the plate held)" if bif
                 else "none"))
    first_contact = next((x for x, c in zip(s, p["contacts"]) if c), None)
    rows.append(("  ply contact", f"from {first_contact:.3g} mm" if first_contact is not None else "none"))
    if p["stopped"]:
        rows.append(("  stopped", p["stopped"]))
    return rows


def _protocol_rows(t: dict) -> list[tuple[str, str]]:
    """What the virtual test recorded and fitted."""
    chain = t["chain"]
    units = "; ".join(f"{part} {c['units']} units, {c['units_collapsed']} gave way" if part != "single" else
                      f"{c['units']} units, {c['units_collapsed']} gave way" for part, c in chain["parts"].items())
    relaxed = (" in the rest state its relaxed creases settle to"
               if any(c.get("crease_relaxation") for c in chain["parts"].values()) else "")
    worked = t.get("cycle", 1) > 1 and any(c.get("crease_yield_deg") for c in chain["parts"].values())
    whose = f"the worked spring's, loading {t['cycle']}" if worked else f"the model's K{relaxed}"
    return [("virtual test", f"the paper's protocol: chain of {chain['unit_layers']}-layer paths, level "
                             f"{chain['level']} ({units}), {t['seconds']:.1f} s"),
            ("  K (linear fit)", f"{t['stiffness_N_per_m']:.1f} N/m over the Hookean region, R^2 "
                                 f"{t['r_squared']:.4f}"),
            ("  interval", _interval_text(t["interval"])),
            ("  Hookean region", f"{t['hookean_end_stroke_mm']:.2f} mm, {t['hookean_fraction_of_travel']:.0%} of "
                                 f"the {t['travel_mm']:.1f} mm travel"),
            ("  tangent at rest", f"{t['tangent_at_rest_N_per_m']:.1f} N/m ({whose}; the chain on the path's "
                                  f"mesh, before scaling: {t['unscaled_chain_tangent_N_per_m']:.1f} N/m)"),
            ("  record ends", f"{t['reached_stroke_mm']:.2f} mm: {t['stopped']}")] + _mount_rows(t) \
        + _rest_rows(chain["parts"]) \
        + _worked_rows(chain["parts"], t.get("cycle", 1))


def _mount_rows(t: dict) -> list[tuple[str, str]]:
    k = t.get("mount_stiffness_N_per_m")
    return [] if k is None else [("  mount", f"{k:g} N/m in series (--mount: not mechanics; the K and the "
                                             "record above include it)")]


def _rest_rows(parts: dict) -> list[tuple[str, str]]:
    """The rest length each layer's relaxed creases settle to (none when the sheet's creases are as folded)."""
    return [(f"  rest length{'' if part == 'single' else ' (' + part + ')'}",
             f"{c['rest_length_mm']:.2f} mm, designed {c['designed_rest_length_mm']:.2f} mm (creases relaxed by "
             f"{c['crease_relaxation']:.0%} of their fold)")
            for part, c in parts.items() if c.get("crease_relaxation")]


def _worked_rows(parts: dict, cycle: int) -> list[tuple[str, str]]:
    """What a sheet whose creases yield means for the record (none when they are elastic)."""
    yields = sorted({c["crease_yield_deg"] for c in parts.values() if c.get("crease_yield_deg")})
    return [("  creases", f"yield past {', '.join(f'{y:g}' for y in yields)} deg of bending: the record is "
                          + ("the first loading of creases as folded (--cycle 2: after one cycle to solid)"
                             if cycle == 1 else f"loading {cycle}, after {cycle - 1} cycle(s) to solid"))
            ] if yields else []


def _interval_text(iv: dict) -> str:
    terms = ", ".join(f"{name} " + ("not estimated" if iv[f"relative_{name}"] is None else
                                    f"{iv[f'relative_{name}']:.1%}") for name in ("discretisation", "calibration",
                                                                               "model"))
    return f"{iv['low_N_per_m']:.0f}-{iv['high_N_per_m']:.0f} N/m (+-{iv['relative_total']:.0%}, 1 sigma: {terms})"


def _physics_rows(report: dict) -> list[tuple[str, str]]:
    """Discretisation, convergence, energy split, rig and sheet of each layer (the physics model's facts)."""
    facts = report["physics"]
    cal = facts["calibration"]
    rows = [("interval", _interval_text(facts["interval"])),
            ("calibration", f"{cal['applies']} ({cal['constants_fitted']} constants fitted)"),
            ("caveat", facts["caveat"]["text"])]
    for part, d in facts["layers"].items():
        pre = "" if part == "single" else f"{part} "
        disc, conv, split = d["discretisation"], d["convergence"], d["energy_split"]
        ks = " / ".join(f"{k:.1f}" for k in conv["stiffness_per_level_N_per_m"])
        levels = "/".join(map(str, conv["levels"]))
        rows += [(f"{pre}discretisation", f"{disc['method']}: {'/'.join(map(str, disc['elements']))} elements, "
                                          f"{'/'.join(map(str, disc['dofs']))} DOFs ({disc['solver']})"),
                 (f"{pre}convergence", f"K at level {levels}: {ks} N/m"
                  + (f" -> {conv['stiffness_N_per_m']:.1f} N/m extrapolated" if len(conv["levels"]) > 1 else "")),
                 (f"{pre}energy", ", ".join(f"{k} {100 * v:.0f} %" for k, v in split.items()))]
        sheet = d["sheet"]
        rows.append((f"{pre}sheet", f"{sheet['name']}: E {sheet['E_MPa']:.0f} MPa, nu {sheet['nu']:g}, "
                                    f"t {sheet['thickness']:g} mm, crease width {sheet['crease_width']:.3g} mm, "
                                    f"crease factor {sheet['crease_factor']:.3g}"))
    rows.append(("rig", next(iter(facts["layers"].values()))["rig"]))
    return rows


@app.command()
@takes_design
def stiffness(
    design: DesignFlags = DesignFlags(),
    model: ModelOpt = None, sheet: SheetOpt = None, level: LevelOpt = None, twist: TwistOpt = None,
    calibration: CalibrationOpt = None, hookean_fraction: HookeanOpt = None,
    springs: Annotated[int, typer.Option("--springs", help="Springs in parallel on a robot (K_es = N K).")] = 1,
    stacked: Annotated[int, typer.Option("--stacked", help="Springs stacked end to end (1/K = sum 1/K_i).")] = 1,
    path: Annotated[Optional[float], typer.Option(
        "--path", help="Physics: also follow the nonlinear path (corotational shell, ply contact) to MM of "
                       "stroke; the CSV and plot then hold it.")] = None,
    path_level: Annotated[int, typer.Option("--path-level", help="Mesh level of the nonlinear path (of --path "
                                                                 "or --protocol) [1].")] = 1,
    protocol: Annotated[Optional[Protocol], typer.Option(
        "--protocol", help="Physics: run the paper's compression test virtually (to stacked or 40 N) and fit K "
                           "over its Hookean region; the CSV and plot then hold its record.")] = None,
    unit_layers: Annotated[int, typer.Option("--unit-layers", help="Layers per unit of the virtual test's "
                                                                   "chain [1].")] = 1,
    cycle: Annotated[int, typer.Option("--cycle", help="The loading the virtual test records: 2 after one cycle "
                                                       "to solid (a sheet whose creases yield remembers it) [1].")] = 1,
    mount: Annotated[Optional[float], typer.Option(
        "--mount", help="Virtual test: a compliance of N/m in series with the spring, one the mechanics does not "
                        "explain (a hypothesis to test against your data; never a default).")] = None,
    as_json: JsonOpt = False, plot: PlotOpt = None, csv: CsvOpt = None, force: ForceOpt = False,
    allow_large: AllowLargeOpt = False,
) -> None:
    """Predict the stiffness (N/m), usable stroke and stored energy of a design, with a force-stroke plot.
    --model physics solves the folded sheet (any sides, size, sheet) and reports its discretisation."""
    from .. import jobs
    from ..formats.text import ascii_plot
    from ..pattern.double import design_parts
    from ..stiffness.curve import plies_per_half_layer

    _check_plot(plot, force)
    _check_plot(csv, force, "--csv", ".csv")
    chosen = design.resolve()
    result = jobs.stiffness(chosen, model=_model(calibration, model, sheet, level, twist), springs=springs,
                            stacked=stacked, hookean_fraction=hookean_fraction, plot=plot is not None,
                            csv=csv is not None, allow_large=allow_large, path=path, path_level=path_level,
                            protocol=protocol, unit_layers=unit_layers, cycle=cycle, mount=mount)
    warn(result)
    report = dict(result.report)
    if plot is not None:
        _write_plot(plot, result, force)
        report["plot"] = str(plot)
    if csv is not None:
        _write_plot(csv, result, force, "csv", ".csv", "force-stroke curve")
        report["csv"] = str(csv)
    if as_json:
        echo_json(report)
        return
    v = result.values
    pred, curve, model = v.prediction, v.curve, v.model
    first = next(iter(design_parts(chosen).values()))
    status = "in domain" if pred.in_domain else f"FLAGGED ({len(pred.flags)} flag(s), see below)"
    rows = [("model", _model_text(model)), ("stiffness", f"{pred.stiffness:.1f} N/m  [{status}]")]
    if len(pred.layers) > 1:
        rows += [(f"  {name}", f"{k:.1f} N/m") for name, k in pred.layers]
        rows.append(("  nesting clearance", f"{chosen.clearance:.3f} mm (need {chosen.required_clearance:.3f})"))
    if "physics" in report:
        rows += _physics_rows(report)
    if "path" in report["curve"]:
        rows += _path_rows(report["curve"]["path"])
    if "protocol" in report:
        rows += _protocol_rows(report["protocol"])
    strain = report["stress_strain"]
    rows += [
        ("buckling margin", f"{pred.buckling_margin:.1f} deg below 45 deg"),
        ("rest length", f"{curve.rest_length:.1f} mm"),
        ("stack height", f"{curve.stack_height:.2f} mm ({plies_per_half_layer(first)} plies per half-layer "
                         "at the seam: panel, fin inner ply, glue tab)"),
        ("usable stroke", f"{curve.usable_stroke:.1f} mm (Hookean, {curve.hookean_fraction:.0%} of "
                          f"{curve.solid_stroke:.1f} mm to solid)"),
        ("force at usable stroke", f"{float(curve.force(curve.usable_stroke)):.1f} N"),
        ("stored energy", f"{curve.stored_energy:.3f} J (1/2 K x^2 at the usable stroke)"),
        ("effective area", f"{v.stress.area_mm2:.1f} mm^2 (paper: 3 sqrt(3) (a_o - b_o)^2)"),
        ("effective modulus", f"{v.stress.modulus_kPa:.1f} kPa (K L0 / A)"),
        ("at the usable stroke", f"strain {strain['strain_at_usable_stroke']:.3f}, stress "
                                 f"{strain['stress_at_usable_stroke_kPa']:.1f} kPa"),
    ]
    if v.stacked > 1:
        rows.append((f"{v.stacked} stacked in series", f"{v.stack_stiffness:.1f} N/m"))
    if v.springs > 1:
        rows.append((f"K_es, {v.springs} in parallel", f"{v.effective_stiffness:.1f} N/m"))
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
    kind: Annotated[DesignKind, typer.Option("--kind", help="Single layers, concentric pairs or both.")]
        = DesignKind.BOTH,
    tolerance: Annotated[float, typer.Option("--tolerance", help="Accepted error, percent.")] = 2.0,
    grid_step: Annotated[float, typer.Option("--grid-step", help="Cone-angle grid, deg.")] = 1.0,
    top: Annotated[int, typer.Option("--top", help="Number of designs listed.")] = 8,
    pick: Annotated[int, typer.Option("--pick", help="Rank of the design written by --out / plotted.")] = 1,
    model: ModelOpt = None, sheet: SheetOpt = None, level: LevelOpt = None,
    calibration: CalibrationOpt = None,
    as_json: JsonOpt = False, plot: PlotOpt = None,
    out: Annotated[Optional[Path], typer.Option("--out", help="Write the chosen design's patterns and a "
                                                "manifest to this folder.", file_okay=False)] = None,
    force: ForceOpt = False, allow_large: AllowLargeOpt = False,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", help="Physics: run the confirmation solves on this Dask scheduler (tcp://HOST:PORT); "
                            "default: a local Dask cluster where the sweep extra is installed.")] = None,
    workers: Annotated[Optional[int], typer.Option(
        "--workers", help="Physics: local Dask worker processes [one per core].")] = None,
) -> None:
    """Find the single or concentric-pair springs that reach a target stiffness, ranked.
    --model physics searches sides 4-12, side length, layer height, cone angle to 60 deg and the sheets."""
    from .. import jobs
    from ..outputs import check_result, write_result

    _check_plot(plot, force)
    out_folder(out)
    result = jobs.design(stiffness, kind=kind, max_cone_angle=max_cone_angle, max_diameter=max_diameter,
                         stroke=stroke, layers=layers, layer_height=layer_height, thickness=thickness,
                         theta_rule=theta_rule, tolerance_percent=tolerance, grid_step=grid_step, top=top,
                         pick=pick, model=_model(calibration, model, sheet, level), plot=plot is not None,
                         patterns=out is not None, sheets=None if sheet is None else [sheet],
                         allow_large=allow_large, scheduler=scheduler, workers=workers)
    if out is not None:
        check_result(result, out, force)           # refuse before anything is written (the plot included)
    if plot is not None:
        _write_plot(plot, result, force)
    if out is not None:
        manifest = write_result(result, out, force)
        typer.echo(f"{manifest}  (manifest, {len(result.bundle)} pattern file(s))", err=True)
    if as_json:
        payload = dict(result.report)
        if out is not None:
            payload["out"] = str(out)
        echo_json(payload)
        return
    typer.echo(_table(result.values, pick))
    if "caveat" in result.report:
        typer.echo(f"caveat: {result.report['caveat']['text']}")
    if "confirmation_solves_ran" in result.report:
        typer.echo(f"confirmation solves ran {result.report['confirmation_solves_ran']}")


def _betas(d) -> str:
    return "/".join(f"{b:g}" for b in d.cone_angles) + " deg"


def _table(result, pick: int) -> str:
    from ..stiffness.design import FIT_ALLOWANCE

    physics = result.model.startswith("physics")
    geometry = f" {'sides':>5} {'a mm':>5} {'dz mm':>5} {'sheet':<20}" if physics else ""
    lines = [f"target {result.target:g} N/m, tolerance {result.tolerance * 100:g}%, model: {result.model}",
             f"{'rank':>4} {'kind':<6} {'beta_o':>7} {'beta_i':>7} {'K N/m':>8} {'error':>7} "
             f"{'clear mm':>9} {'stroke mm':>9} {'energy J':>8} {'margin deg':>10} {'D mm':>6} {'flags':>5}"
             + geometry]
    for i, d in enumerate(result.designs, 1):
        bi = f"{d.cone_angles[1]:7.2f}" if d.kind == "double" else f"{'-':>7}"
        clear = f"{d.clearance:9.3f}" if d.clearance is not None else f"{'-':>9}"
        mark = "*" if i == pick else " "
        error = d.error if abs(d.error) >= 5e-5 else 0.0      # no "-0.00%"
        shape = ""
        if physics:     # the physics designer varies the geometry and the sheet too (its first flag names it)
            s = d.spec
            shape = f" {s.n_sides:>5} {s.base_side:5g} {s.layer_height:5g} {d.flags[0].split()[1]:<20}"
        lines.append(f"{i:>3}{mark} {d.kind:<6} {d.cone_angles[0]:7.2f} {bi} {d.stiffness:8.1f} {error:+7.2%} "
                     f"{clear} {d.usable_stroke:9.1f} {d.stored_energy:8.3f} {d.buckling_margin:10.2f} "
                     f"{d.outer_diameter:6.1f} {len(d.flags):>5}" + shape)
    chosen = result.designs[pick - 1]
    lines.append("")
    lines.append(f"* chosen: rank {pick}, {chosen.kind} {_betas(chosen)} ({chosen.origin})")
    if chosen.kind == "double":
        o, n = chosen.spec.outer, chosen.spec.inner
        lines.append(f"  outer: base_side {o.base_side:g} mm, tuck {o.tuck:g} mm; "
                     f"inner: base_side {n.base_side:g} mm, tuck {n.tuck:g} mm")
    lines.extend(f"  flag: {f}" for f in chosen.flags)
    if chosen.interval is not None:
        lines.append(f"  interval: {chosen.interval.describe()}")
        inside = [i for i in result.inside() if i != pick]
        if inside:
            ranks = ", ".join(map(str, inside))
            many = len(inside) > 1
            lines.append(f"  the target {result.target:g} N/m is also inside the interval of rank{'s' * many} "
                         f"{ranks}: the model cannot tell {'them' if many else 'it'} from the chosen one")
    lines.append("")
    if any(d.kind == "double" for d in result.designs):
        lines.append(f"clear mm: nesting clearance (required {chosen_required(result):.3f} mm "
                     f"+ {FIT_ALLOWANCE:g} mm fit allowance for hand folding)")
    lines.append("stroke: usable (Hookean) stroke; energy: 1/2 K x^2 at that stroke; margin: to the 45 deg "
                 "buckling limit; D: across the fin tips")
    return "\n".join(lines)


def chosen_required(result) -> float:
    return next(d.required_clearance for d in result.designs if d.required_clearance is not None)
