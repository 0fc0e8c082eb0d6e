"""What every job returns: its files as bytes, its report values and its warnings, in memory.

A job writes nothing.  ``OutputSet`` collects the files while a job renders
them; ``OutputSet.result`` freezes them, with the report, into a
``JobResult``.  ``outputs.write`` turns a result into a folder with a
``manifest.json``; the CLI, the Python API and the server share both.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Generic, TypeVar

from ..units import MANIFEST_UNITS
from ..version import __version__

V = TypeVar("V")


@dataclass(frozen=True)
class OutputFile:
    """One file of a job: its path inside the output folder, its bytes and what the manifest says of it.

    ``role`` names a file that a command can also write on its own (``--plot FILE``);
    ``bundle`` is False for a file that only exists as such a single file.
    """

    path: str
    data: bytes
    meta: Mapping[str, Any]
    role: str | None = None
    bundle: bool = True

    @property
    def format(self) -> str:
        return str(self.meta.get("format", ""))

    def manifest_entry(self) -> dict[str, Any]:
        return {"path": self.path, **self.meta}


def manifest(command: str, extra: Mapping[str, Any], files: Sequence[OutputFile]) -> dict[str, Any]:
    """What a ``manifest.json`` says of ``files``: the tool, the command, the units and each file."""
    return {"tool": "rebo_fold", "version": __version__, "command": command, "units": MANIFEST_UNITS, **extra,
            "files": [f.manifest_entry() for f in files]}


@dataclass(frozen=True)
class JobResult(Generic[V]):
    """A job's whole answer.

    ``report`` is JSON-ready (strict: no NaN) and is what ``--json`` prints and the
    server returns; ``values`` are the toolkit objects it was made from, for Python
    callers; ``warnings`` are one line each; ``extra`` goes into the manifest.
    """

    command: str
    files: tuple[OutputFile, ...]
    report: Mapping[str, Any]
    values: V
    warnings: tuple[str, ...] = ()
    extra: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def file(self, key: str) -> OutputFile:
        """The file at path ``key``, or the one whose role is ``key``."""
        for f in self.files:
            if key in (f.path, f.role):
                return f
        raise KeyError(f"{self.command} made no file {key!r}; it made {', '.join(f.path for f in self.files)}")

    @property
    def bundle(self) -> tuple[OutputFile, ...]:
        """The files that go into an output folder."""
        return tuple(f for f in self.files if f.bundle)

    def manifest(self) -> dict[str, Any]:
        """What ``manifest.json`` says of the bundle."""
        return manifest(self.command, self.extra, self.bundle)

    def with_warnings(self, *more: str) -> JobResult[V]:
        return replace(self, warnings=self.warnings + more)


class OutputSet:
    """The files of one run while a job renders them (in memory)."""

    def __init__(self, command: str, extra: dict[str, Any] | None = None) -> None:
        self.command = command
        self.extra: dict[str, Any] = dict(extra or {})
        self._files: list[OutputFile] = []

    @property
    def files(self) -> tuple[OutputFile, ...]:
        return tuple(self._files)

    def add(self, relpath: str, data: bytes | str, *, role: str | None = None, bundle: bool = True,
            **meta: Any) -> OutputFile:
        if isinstance(data, str):
            data = data.encode()
        if any(relpath == f.path for f in self._files):
            raise ValueError(f"two outputs named {relpath}")
        out = OutputFile(relpath, data, MappingProxyType(meta), role, bundle)
        self._files.append(out)
        return out

    def manifest(self, files: Sequence[OutputFile] | None = None) -> dict[str, Any]:
        """What ``manifest.json`` says of ``files`` (default: every bundle file so far)."""
        return manifest(self.command, self.extra, [f for f in self._files if f.bundle] if files is None else files)

    def result(self, report: Mapping[str, Any], values: V, warnings: tuple[str, ...] = ()) -> JobResult[V]:
        return JobResult(self.command, self.files, MappingProxyType(dict(report)), values, tuple(warnings),
                         MappingProxyType(dict(self.extra)))
