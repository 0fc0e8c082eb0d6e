"""Python conveniences over the jobs: one call that renders and writes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .jobs.inputs import Design


def write_patterns(design: Design, out_dir: str | Path, *, force: bool = False, **kwargs: Any) -> Path:
    """What ``rebo pattern`` does: render every part and format of ``design``, write them and the
    manifest into ``out_dir``.  Takes the keyword arguments of ``jobs.pattern``; returns the manifest path."""
    from .jobs.flat import pattern
    from .outputs import write_result

    return write_result(pattern(design, **kwargs), out_dir, force)
