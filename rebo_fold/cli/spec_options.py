"""The flags every command that takes a REBO design shares, and the CLI's small shared helpers.

A design comes from ``--spec FILE.toml`` or ``--preset NAME`` (default: the
paper's juggler outer layer), then any spec flag overrides it; see
``jobs.inputs.resolve_design``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Optional

import typer

from ..pattern.spec import ThetaRule

if TYPE_CHECKING:  # pragma: no cover
    from ..outputs import JobResult

PresetOpt = Annotated[Optional[str], typer.Option("--preset", help="Built-in design (see `rebo presets`).")]
SpecFileOpt = Annotated[Optional[Path], typer.Option(
    "--spec", help="TOML spec file: a spring table, or outer and inner tables.", exists=False, dir_okay=False)]
SidesOpt = Annotated[Optional[int], typer.Option("--sides", help="Polygon sides n_r (default 6).")]
LayersOpt = Annotated[Optional[int], typer.Option("--layers", help="Bellows layers n_l (default 8).")]
LayerHeightOpt = Annotated[Optional[float], typer.Option("--layer-height", help="Layer height dz, mm (default 10).")]
ConeAngleOpt = Annotated[Optional[float], typer.Option("--cone-angle", help="Cone angle beta, degrees (default 45).")]
BaseSideOpt = Annotated[Optional[float], typer.Option("--base-side", help="Larger polygon side, mm (default 20).")]
TuckOpt = Annotated[Optional[float], typer.Option("--tuck", help="Tuck width b, mm (default 5).")]
ThetaRuleOpt = Annotated[Optional[ThetaRule], typer.Option(
    "--theta-rule", help="Trapezoid rule: exact (isometric) or paper (default exact).")]
ThicknessOpt = Annotated[Optional[float], typer.Option("--thickness", help="Sheet thickness, mm (default 0.2).")]
GlueTabOpt = Annotated[Optional[float], typer.Option("--glue-tab", help="Glue tab width, mm (default 6).")]
ForceOpt = Annotated[bool, typer.Option("--force", help="Overwrite existing files.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar (none is shown when piped).")]
AllowLargeOpt = Annotated[bool, typer.Option("--allow-large", help="Run work beyond the size bounds (slow).")]


def out_folder(out: Path | None) -> None:
    """Refuse an --out that cannot be made before any work is done."""
    from ..outputs import check_folder

    if out is not None:
        check_folder(out)


def design(preset: str | None, spec: Path | None, **fields: Any) -> Any:
    """The design from --preset/--spec and the spec flags given (None = not given)."""
    from ..jobs.inputs import overrides, resolve_design

    return resolve_design(preset, spec, overrides(**fields))


def say(text: str) -> None:
    """A progress line on stderr."""
    typer.echo(f"rebo: {text}", err=True)


def warn(result: JobResult[Any]) -> None:
    """Each of a job's warnings, one stderr line each."""
    for w in result.warnings:
        typer.echo(f"rebo: warning: {w}", err=True)


def echo_json(report: Any) -> None:
    from ..formats.strict_json import dumps_text

    typer.echo(dumps_text(report))


def write_bundle(result: JobResult[Any], out: Path, force: bool) -> Path:
    """Write a job's bundle to ``out`` (atomically, with its manifest); returns the manifest path."""
    from ..outputs import write_result

    return write_result(result, out, force)


def print_files(result: JobResult[Any], out: Path, manifest: Path, *fields: str) -> None:
    """One line per written file: path (fields of its manifest entry, bytes), then the manifest."""
    for f in result.bundle:
        shown = ", ".join(str(f.meta.get(k)) for k in fields)
        typer.echo(f"{out / f.path}  ({shown}, {len(f.data)} bytes)")
    typer.echo(f"{manifest}  (manifest)")
