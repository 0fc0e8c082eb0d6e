"""A job's answer over HTTP: its report and file list as JSON, or one of its files as bytes.

The bytes are the job's own, so a download is the file the CLI writes for
the same inputs, under the same name.
"""

from __future__ import annotations

import base64
import hashlib
from pathlib import PurePosixPath
from typing import Any

from fastapi.responses import JSONResponse, Response

from ..errors import SpecError
from ..formats.strict_json import json_ready
from ..outputs import JobResult, OutputFile

MEDIA_TYPES = {
    "svg": "image/svg+xml", "dxf": "image/vnd.dxf", "fold": "application/json", "png": "image/png",
    "glb": "model/gltf-binary", "stl": "model/stl", "3mf": "model/3mf", "obj": "model/obj", "ply": "model/ply",
    "pdf": "application/pdf", "md": "text/markdown; charset=utf-8", "zip": "application/zip",
    "csv": "text/csv; charset=utf-8", "json": "application/json",
}
TEXT_SUFFIXES = {"svg", "dxf", "fold", "md", "csv", "json", "obj"}


class NoSuchFile(SpecError):
    """A file a job did not make (HTTP 404, same body as every refusal)."""


def suffix(path: str) -> str:
    return PurePosixPath(path).suffix.lower().lstrip(".")


def media_type(path: str) -> str:
    return MEDIA_TYPES.get(suffix(path), "application/octet-stream")


def file_entry(f: OutputFile, inline: bool) -> dict[str, Any]:
    entry: dict[str, Any] = {"path": f.path, **json_ready(dict(f.meta)), "bytes": len(f.data),
                             "sha256": hashlib.sha256(f.data).hexdigest(), "media_type": media_type(f.path),
                             "bundle": f.bundle}
    if inline:
        if suffix(f.path) in TEXT_SUFFIXES:
            entry["text"] = f.data.decode("utf-8")
        else:
            entry["base64"] = base64.b64encode(f.data).decode("ascii")
    return entry


def job_reply(result: JobResult[Any], inline: bool = False, **more: Any) -> JSONResponse:
    """``{command, report, warnings, files, manifest, ...more}`` as strict JSON."""
    payload = {"command": result.command, "report": json_ready(dict(result.report)),
               "warnings": list(result.warnings), "files": [file_entry(f, inline) for f in result.files],
               "manifest": json_ready(result.manifest()), **json_ready(more)}
    return JSONResponse(payload)


def file_reply(result: JobResult[Any], path: str) -> Response:
    """One file of a job's answer, as an attachment named like the file the CLI writes."""
    for f in result.files:
        if f.path == path:
            name = PurePosixPath(f.path).name
            return Response(f.data, media_type=media_type(f.path),
                            headers={"Content-Disposition": f'attachment; filename="{name}"'})
    made = ", ".join(f.path for f in result.files) or "no files"
    raise NoSuchFile("path", f"= {path!r} is not a file of this {result.command} job (it made {made})",
                    result.files[0].path if result.files else None)
