"""What a command prints and writes: progress and warning lines, JSON, the bundle and its file list."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

if TYPE_CHECKING:  # pragma: no cover
    from ..outputs import JobResult


def out_folder(out: Path | None) -> None:
    """Refuse an --out that cannot be made before any work is done."""
    from ..outputs import check_folder

    if out is not None:
        check_folder(out)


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
