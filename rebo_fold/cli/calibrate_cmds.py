"""`rebo calibrate`: fit a sheet file to a lab's own force-stroke tests, or (--plan) cut a kit for them."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app
from .output import echo_json, out_folder, print_files, warn, write_bundle
from .spec_options import AllowLargeOpt, ForceOpt, JsonOpt


@app.command()
def calibrate(
    data: Annotated[Optional[list[Path]], typer.Argument(
        help="Test files: CSV of stroke mm, force N (or a testing machine's export with Extension and Load "
             "columns), each with its spec TOML beside it (t1.csv -> t1.toml).", show_default=False,
        dir_okay=False)] = None,
    sheet: Annotated[Optional[str], typer.Option(
        "--sheet", help="Base sheet the virtual tests run on: a preset or a .toml file "
                        "[synthetic-paper-8mil].")] = None,
    fit: Annotated[str, typer.Option("--fit", help="Constants to fit: modulus, with ends and/or yield (the "
                                                   "creases' yield rotation; needs two cone angles).")
                   ] = "modulus,ends",
    cycle: Annotated[int, typer.Option("--cycle", help="The loading the records are: 1 the first, of creases as "
                                                       "folded; 2 after one cycle to solid [1].")] = 1,
    yields: Annotated[Optional[str], typer.Option(
        "--yields", help="With --fit ...,yield: the yield rotations searched, deg [10,20,30,40].")] = None,
    path_level: Annotated[int, typer.Option("--path-level", help="Mesh level of the virtual tests' paths [1].")] = 1,
    name: Annotated[Optional[str], typer.Option("--name", help="Name of the calibrated sheet.")] = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", help="Write the calibrated sheet to FILE.toml (with --plan: the kit's output folder).")] = None,
    plan: Annotated[bool, typer.Option("--plan", help="Write the cut files, specimen specs and test plan of a "
                                                      "calibration kit instead.")] = False,
    thickness: Annotated[float, typer.Option("--thickness", help="With --plan: the sheet's thickness, mm.")] = 0.2,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Write 1/K against layers, measured and "
                                                                "calibrated, to FILE.png.", dir_okay=False)] = None,
    force: ForceOpt = False, as_json: JsonOpt = False, allow_large: AllowLargeOpt = False,
) -> None:
    """Fit the physics model's sheet to your own compression tests (modulus; the ends' compliance when
    specimens of several layer counts identify it; the creases' yield when two cone angles do) and write the
    sheet file --sheet takes; --plan cuts a kit."""
    from .. import jobs
    from ..errors import SpecError
    from ..outputs import check_file, write_file
    from .output import say

    if plan:
        if data:
            raise SpecError("data", "is not read with --plan, which writes a kit to test", "--plan --out kit")
        folder = out if out is not None else Path("out/calibration-kit")
        out_folder(folder)
        result = jobs.calibration_plan(thickness, allow_large=allow_large)
        print_files(result, folder, write_bundle(result, folder, force), "format")
        typer.echo(f"next: {result.report['next']}")
        return
    if out is not None:
        check_file(out, force, (".toml",), "--out")
    if plot is not None:
        check_file(plot, force, (".png",), "--plot")
    result = jobs.calibrate(data or [], sheet=sheet, fit=fit, level=path_level, name=name, plot=plot is not None,
                            progress=say, cycle=cycle, yields=yields)
    warn(result)
    report = dict(result.report)
    if out is not None:
        write_file(out, result.file("sheet").data, force, (".toml",), "--out")
        report["sheet_file"] = str(out)
        typer.echo(f"{out}  (calibrated sheet: --sheet {out})", err=True)
    if plot is not None:
        write_file(plot, result.file("plot").data, force, (".png",), "--plot")
        report["plot"] = str(plot)
        typer.echo(f"{plot}  (1/K against layers)", err=True)
    if as_json:
        echo_json(report)
        return
    cal = report["calibration"]
    se = cal["modulus_factor_se"]
    typer.echo(f"read        {', '.join(report['formats'])}")
    typer.echo(f"fitted      {', '.join(cal['fitted'])} (virtual tests at path level {cal['path_level']} on "
               f"'{cal['base_sheet']}')")
    typer.echo(f"modulus     E = {cal['E_MPa']:.0f} MPa" + (f" +- {cal['E_MPa_se']:.0f} (1 s.e.)" if se else "")
               + f", factor {cal['modulus_factor']:.4g}")
    if "ends" in cal["fitted"]:
        se_c = cal["end_compliance_se_mm_per_N"]
        typer.echo(f"ends        {cal['end_compliance_mm_per_N']:.4g} mm/N in series with each spring"
                   + (f" +- {se_c:.2g}" if se_c else ""))
    if "yield" in cal["fitted"]:
        se_y = cal["crease_yield_deg_se"]
        grid = ", ".join(f"{g['yield_deg']:g} deg {g['rms_relative_residual']:.1%}" for g in cal["yield_profile"])
        typer.echo(f"yield       creases yield past {cal['crease_yield_deg']:g} deg"
                   + (f" +- {se_y:.2g}" if se_y else "") + f" (loading {cal['cycle']}; rms at {grid})")
    typer.echo(f"residuals   rms {cal['rms_relative_residual']:.1%}")
    for r in cal["tests"]:
        typer.echo(f"  {Path(r['file']).name}: {r['cone_angle_deg']:g} deg, {r['n_layers']} layers: measured "
                   f"{r['measured_N_per_m']:.1f} N/m over {r['hookean_fraction']:.0%} of travel, calibrated "
                   f"{r['calibrated_N_per_m']:.1f} N/m ({r['residual']:+.1%}"
                   + (f"; fit +-{r['calibrated_relative_sigma']:.1%}" if r["calibrated_relative_sigma"] else "") + ")")
    if out is None:
        typer.echo("(pass --out FILE.toml to write the calibrated sheet)")
