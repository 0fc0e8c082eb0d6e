"""The files of one design: every part in every requested format, in memory.

``pattern_outputs`` is what ``rebo pattern`` (and ``rebo design --out``)
write: one OutputSet whose manifest lists each file with its format, part,
profile and the full resolved spec.
"""

from __future__ import annotations

from typing import Any, Iterable

from ..pattern.double import DoubleSpec, design_parts
from ..pattern.layout import PRINTED_SIDE_NOTE, build_pattern
from ..pattern.spec import ReboSpec
from . import render
from .drawing import DrawOptions
from .writer import OutputSet

PATTERN_FORMATS = ("svg", "dxf", "fold", "png")


def pattern_outputs(design: ReboSpec | DoubleSpec, *, part: str = "both",
                    formats: Iterable[str] = ("svg", "dxf", "fold"), profile: str = "laser",
                    command: str = "pattern", stem: str = "rebo",
                    options: DrawOptions | None = None) -> OutputSet:
    """Render every part of ``design`` in every format; nothing is written yet."""
    out = OutputSet(command)
    for name, spec in design_parts(design, part).items():
        pat = build_pattern(spec)
        for fmt in formats:
            prof = "-" if fmt == "fold" else ("preview" if fmt == "png" else profile)
            data = render(pat, fmt, profile=profile, options=options)
            out.add(f"{stem}-{name}.{fmt}", data, format=fmt, part=name, profile=prof,
                    spec=spec.to_dict(), units="mm")
    out.extra["printed_side"] = PRINTED_SIDE_NOTE
    if isinstance(design, DoubleSpec):
        out.extra["nesting"] = {"clearance_mm": design.clearance, "required_mm": design.required_clearance}
    return out


def drawing_options(**kwargs: Any) -> DrawOptions:
    return DrawOptions(**{k: v for k, v in kwargs.items() if v is not None})


def write_patterns(design: ReboSpec | DoubleSpec, out_dir, *, force: bool = False, **kwargs: Any):
    """One call from Python: render every part and format, write them and the manifest.

    Takes the keyword arguments of ``pattern_outputs``; returns the manifest path.
    """
    return pattern_outputs(design, **kwargs).commit(out_dir, force=force)
