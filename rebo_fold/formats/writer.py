"""Safe output: everything is rendered in memory first, then written atomically.

``OutputSet`` collects the files of one run.  ``commit`` refuses paths that
leave the output directory and existing files (unless ``force``), then writes
each file to a temporary name beside its target and renames it, and finally
writes ``manifest.json`` describing every file.  A run that fails while
rendering therefore leaves nothing behind; one that fails while writing
leaves only whole files.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import __version__

UNITS = {"length": "mm", "force": "N", "time": "s", "angle": "deg", "stiffness": "N/m"}


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: Path, data: bytes) -> None:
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


def dumps_json(obj: Any) -> bytes:
    """Deterministic JSON: sorted keys are not used so field order stays readable."""
    return (json.dumps(obj, indent=1, ensure_ascii=False, allow_nan=False) + "\n").encode()


@dataclass
class OutputSet:
    """The files of one run, in memory until ``commit``."""

    command: str
    files: list[tuple[str, bytes, dict[str, Any]]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def add(self, relpath: str, data: bytes | str, **meta: Any) -> None:
        if isinstance(data, str):
            data = data.encode()
        if any(relpath == p for p, _, _ in self.files):
            raise ValueError(f"two outputs named {relpath}")
        self.files.append((relpath, data, meta))

    def targets(self, out_dir: Path) -> list[Path]:
        root = Path(out_dir).resolve()
        paths = []
        for rel, _, _ in self.files + [("manifest.json", b"", {})]:
            target = (root / rel).resolve()
            if root != target and root not in target.parents:
                raise FileExistsError(f"output path {rel!r} leaves the output folder {out_dir}")
            paths.append(target)
        return paths

    def commit(self, out_dir: Path, force: bool = False) -> Path:
        """Write every file and the manifest; returns the manifest's path."""
        out_dir = Path(out_dir)
        if out_dir.exists() and not out_dir.is_dir():
            raise FileExistsError(f"--out {out_dir} exists and is not a folder")
        paths = self.targets(out_dir)
        if not force:
            clash = [p for p in paths if p.exists()]
            if clash:
                raise FileExistsError(f"{clash[0]} exists; pass --force to overwrite "
                                      f"({len(clash)} file(s) would be replaced)")
        for (rel, data, _), target in zip(self.files, paths):
            atomic_write(target, data)
        atomic_write(paths[-1], dumps_json(self.manifest()))
        return paths[-1]

    def manifest(self, files: list[tuple[str, bytes, dict[str, Any]]] | None = None) -> dict[str, Any]:
        """What ``manifest.json`` says of ``files`` (default: all of this run's)."""
        return {
            "tool": "rebo_fold",
            "version": __version__,
            "command": self.command,
            "units": UNITS,
            **self.extra,
            "files": [{"path": rel, **meta} for rel, _, meta in (self.files if files is None else files)],
        }
