"""`rebo sweep`: a study over spec and sheet parameters, on a local Dask cluster or a user's."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import UserError, app
from .output import echo_json, out_folder
from .progress import progress
from .spec_options import AllowLargeOpt, ForceOpt, JsonOpt, PresetOpt, QuietOpt, SpecFileOpt
from .stiffness_cmds import CalibrationOpt, LevelOpt, ModelOpt, SheetOpt, TwistOpt, _model


@app.command("sweep")
def sweep_cmd(
    grid: Annotated[list[str], typer.Option(
        "--grid", help="A parameter and its values: NAME=START:STOP:STEP or NAME=V1,V2 (NAME=LOW:HIGH with "
                       "--sample); repeat for more. Spec fields (cone_angle, n_sides, ...; outer.FIELD for a "
                       "double), sheet (preset names) and E_MPa, nu, crease_width, crease_factor.")],
    sample: Annotated[Optional[int], typer.Option(
        "--sample", help="Draw N designs of a seeded Latin hypercube over the --grid ranges.")] = None,
    seed: Annotated[int, typer.Option("--seed", help="Seed of --sample [0].")] = 0,
    preset: PresetOpt = None, spec: SpecFileOpt = None,
    model: ModelOpt = None, sheet: SheetOpt = None, level: LevelOpt = None, twist: TwistOpt = None,
    calibration: CalibrationOpt = None,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", help="A running Dask scheduler (tcp://HOST:PORT); default: a local cluster.")] = None,
    workers: Annotated[Optional[int], typer.Option(
        "--workers", help="Local worker processes [one per core].")] = None,
    threads: Annotated[int, typer.Option(
        "--threads", help="BLAS/OpenMP threads of each local worker [1].")] = 1,
    timeout: Annotated[Optional[float], typer.Option(
        "--timeout", help="Seconds one design may take; past it, its row says so.")] = None,
    csv: Annotated[bool, typer.Option("--csv", help="Also write the table as CSV.")] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="Draw K against each parameter.")] = True,
    out: Annotated[Path, typer.Option("--out", help="Output folder (the finished rows are kept in it, "
                                      "so a killed sweep resumes).", file_okay=False)] = Path("out/sweep"),
    force: ForceOpt = False, allow_large: AllowLargeOpt = False, as_json: JsonOpt = False, quiet: QuietOpt = False,
) -> None:
    """Solve every design of a grid or a sample with a stiffness model, on Dask; write one table
    (Parquet, CSV), K plots and a manifest. Rerun the same command to resume a killed sweep."""
    from .. import jobs
    from ..jobs.inputs import resolve_design
    from ..jobs.study import study_id
    from ..outputs import write_result
    from ..outputs.write import MANIFEST
    from ..sweeps.store import STORE

    out_folder(out)
    base = resolve_design(preset, spec)
    chosen = _model(calibration, model, sheet, level, twist)
    # a rerun of the same study replaces its own table (that is how it resumes); another needs --force
    same = _study(out / MANIFEST) == study_id(base, grid, sample, seed, chosen)
    if (out / MANIFEST).exists() and not same and not force:
        raise UserError(f"{out} holds the files of another run; pass --force to replace them, or another --out")
    with progress(quiet) as report:
        result = jobs.sweep(base, grid, sample=sample, seed=seed, model=chosen, store=out / STORE, force=force,
                            scheduler=scheduler, workers=workers, threads=threads, timeout=timeout, csv=csv,
                            plots=plots, allow_large=allow_large, progress=report)
    manifest = write_result(result, out, force or same)
    r = result.report
    if as_json:
        echo_json({**r, "out": str(out)})
        return
    typer.echo(f"{r['designs']} designs ({r['feasible']} solved, {r['refused']} refused; {r['computed']} computed "
               f"now, {r['reused']} kept from before) with {r['model']} on a {r['where']}")
    typer.echo(f"validation: {r['validation']}")
    for f in result.bundle:
        typer.echo(f"{out / f.path}  ({len(f.data)} bytes)")
    typer.echo(f"{manifest}  (manifest)")


def _study(manifest: Path) -> object:
    import json

    try:
        return json.loads(manifest.read_text()).get("study")
    except (OSError, ValueError, AttributeError):
        return None
