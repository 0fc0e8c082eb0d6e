"""Writing results to disk, safely: a file appears whole or not at all.

``write_result`` refuses paths that leave the output folder and existing files
(unless ``force``), writes each file to a temporary name beside its target and
renames it, and writes ``manifest.json`` last.  ``write_file`` does the same for
one file that a flag such as ``--plot FILE`` names.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

from ..formats.strict_json import dumps


class OutputError(Exception):
    """An output that cannot go where it was asked to: a file in the way, a wrong suffix (one line)."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())        # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def targets(result: Any, out_dir: str | Path) -> list[Path]:
    """Where each bundle file and the manifest would go (refusing paths that leave ``out_dir``)."""
    root = Path(out_dir).resolve()
    paths = []
    for rel in [f.path for f in result.bundle] + ["manifest.json"]:
        target = (root / rel).resolve()
        if root != target and root not in target.parents:
            raise OutputError(f"output path {rel!r} leaves the output folder {out_dir}")
        paths.append(target)
    return paths


def check_result(result: Any, out_dir: str | Path, force: bool = False) -> list[Path]:
    """Refuse before anything is written: a file where the folder should be, or files that exist."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputError(f"--out {out_dir} exists and is not a folder")
    paths = targets(result, out_dir)
    if not force:
        clash = [p for p in paths if p.exists()]
        if clash:
            raise OutputError(f"{clash[0]} exists; pass --force to overwrite "
                              f"({len(clash)} file(s) would be replaced)")
    return paths


def write_result(result: Any, out_dir: str | Path, force: bool = False) -> Path:
    """Write a result's bundle and its manifest into ``out_dir``; returns the manifest's path."""
    paths = check_result(result, out_dir, force)
    for f, target in zip(result.bundle, paths):
        atomic_write(target, f.data)
    atomic_write(paths[-1], dumps(result.manifest()))
    return paths[-1]


def check_file(path: str | Path, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """Refuse a single output file with the wrong suffix, a folder, or an existing file without force."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        kinds = "/".join(x.lstrip(".").upper() for x in suffixes)
        raise OutputError(f"{flag} {path}: the file is {kinds}; its name must end in {' or '.join(suffixes)}")
    if path.exists() and path.is_dir():
        raise OutputError(f"{flag} {path} is a folder")
    if path.exists() and not force:
        raise OutputError(f"{path} exists; pass --force to overwrite")


def write_file(path: str | Path, data: bytes, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """One output file, atomically; never overwrites without ``force``."""
    check_file(path, force, suffixes, flag)
    atomic_write(path, data)
