"""A byte-reproducible zip of a bundle: fixed dates, fixed modes, sorted names."""

from __future__ import annotations

import io
import zipfile

from ..formats.strict_json import dumps
from ..outputs import OutputSet

ZIP_DATE = (1980, 1, 1, 0, 0, 0)       # the earliest date a zip can hold: no build time leaks in


def zip_outputs(out: OutputSet, stem: str) -> bytes:
    """Every file of ``out`` under ``stem/`` plus a manifest of the archive's own contents."""
    files = sorted(out.files, key=lambda f: f.path)
    entries = [(f.path, f.data) for f in files] + [("manifest.json", dumps(out.manifest(files)))]
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        for rel, data in entries:
            info = zipfile.ZipInfo(f"{stem}/{rel}", date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            info.create_system = 3
            zf.writestr(info, data, compresslevel=9)
    return buf.getvalue()
