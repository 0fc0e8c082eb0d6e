"""What a user sees when the toolkit itself fails: one line and a file with the details.

An exception no refusal anticipated is a defect of ours (or of a dependency's
API), not of the command.  The user gets

    rebo: internal error: <type>: <message> (rebo_fold <version>; details in <file>)

and exit code 70 (EX_SOFTWARE); the traceback goes into ``<file>`` under the
user's cache folder, so it can be attached to a bug report.  ``--debug`` (or
``REBO_DEBUG=1``) prints the traceback instead.  Where the failing call went
into a dependency, the line names the package, the installed version and the
range this release supports: an API that moved is then plain to see.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
import traceback
from pathlib import Path
from types import TracebackType

EXIT_INTERNAL = 70


def crash_folder() -> Path:
    """``$XDG_CACHE_HOME/rebo_fold/crashes`` (default ``~/.cache``; a relative one is ignored, as the XDG
    base-directory spec says, so no crash file lands in the working folder), or the temporary folder."""
    base = os.environ.get("XDG_CACHE_HOME", "")
    if not os.path.isabs(base):
        base = os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rebo_fold" / "crashes"


def _dependency(exc: BaseException) -> str | None:
    """The distribution whose code (or missing name) raised ``exc``, if it is one of ours."""
    module = None
    if isinstance(exc, ImportError) and exc.name:
        module = exc.name
    elif isinstance(exc, AttributeError) and getattr(exc, "obj", None) is not None:
        obj = exc.obj
        module = getattr(obj, "__name__", None) if isinstance(obj, type(os)) else type(obj).__module__
    tb: TracebackType | None = exc.__traceback__
    if module is None or module.split(".")[0] in ("builtins", "rebo_fold"):
        last = None
        while tb is not None:          # the first installed package called below our innermost frame
            name = tb.tb_frame.f_globals.get("__name__", "")
            if name.split(".")[0] == "rebo_fold":
                last = None            # frames above our own code (typer calling us) do not count
            elif last is None and "site-packages" in tb.tb_frame.f_code.co_filename:
                last = name
            tb = tb.tb_next
        module = last
    if not module:
        return None
    top = module.split(".")[0]
    from importlib import metadata

    dists = metadata.packages_distributions().get(top, [])
    if dists:
        return dists[0]
    try:                                          # a compiled module (no .py files): named as its distribution
        return metadata.distribution(top).metadata["Name"]
    except metadata.PackageNotFoundError:
        return None


def _supported(dist: str) -> str:
    """The range of ``dist`` that rebo_fold's metadata asks for (``manifold3d>=3.0,<5``)."""
    import re
    from importlib import metadata

    wanted = re.sub(r"[-_.]+", "-", dist).lower()
    for req in metadata.requires("rebo_fold") or []:
        name = re.split(r"[\s<>=!~;\[(]", req, maxsplit=1)[0]
        if re.sub(r"[-_.]+", "-", name).lower() == wanted:
            spec = req.split(";")[0].strip()[len(name):].strip()
            bounds = sorted(spec.split(","), key=lambda b: not b.startswith(">"))    # lower bound first
            return name + ",".join(b.strip() for b in bounds)
    return f"{dist} (not a declared dependency)"


def dependency_note(exc: BaseException) -> str:
    """``manifold3d 4.0.0 is installed; rebo_fold supports manifold3d>=3.0,<5`` (empty if not a dependency)."""
    try:
        from importlib import metadata

        dist = _dependency(exc)
        if dist is None:
            return ""
        return f"{dist} {metadata.version(dist)} is installed; rebo_fold supports {_supported(dist)}; "
    except Exception:  # the note must never hide the error it explains
        return ""


def save_details(exc: BaseException, argv: list[str]) -> Path | None:
    """Write the traceback and the context to a new file; None if no folder will take it."""
    from ..version import __version__

    text = "".join([
        f"rebo_fold {__version__}, Python {sys.version.split()[0]} on {sys.platform}\n",
        f"command: rebo {' '.join(argv)}\n",
        f"time: {time.strftime('%Y-%m-%d %H:%M:%S %z')}\n\n",
        *traceback.format_exception(type(exc), exc, exc.__traceback__),
    ])
    stamp = time.strftime("%Y%m%d-%H%M%S")
    for folder in (crash_folder(), Path(tempfile.gettempdir())):
        try:
            folder.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(prefix=f"rebo-crash-{stamp}-", suffix=".txt", dir=folder)
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            return Path(name)
        except OSError:
            continue
    return None


def internal_error_line(exc: BaseException, argv: list[str]) -> str:
    """The one line for an unexpected exception (and the details file it names, written now)."""
    from ..version import __version__

    message = " ".join(str(exc).split()) or "(no message)"
    details = save_details(exc, argv)
    where = f"details in {details}" if details else "no details file could be written"
    return f"rebo: internal error: {type(exc).__name__}: {message} ({dependency_note(exc)}" \
           f"rebo_fold {__version__}; {where})"
