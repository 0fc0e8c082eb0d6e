"""Jobs of a design's flat pattern: ``info`` (every derived quantity), ``presets`` and ``pattern`` (the files)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..choices import Part, PatternFormat, Profile
from ..formats.drawing import Drawing, DrawOptions
from ..outputs import JobResult, OutputSet
from ..pattern.layout import CreasePattern
from . import bounds
from .inputs import Design, spec_warnings

DEFAULT_FORMATS = (PatternFormat.SVG, PatternFormat.DXF, PatternFormat.FOLD)
Progress = Callable[[str], None]


def info(design: Design) -> JobResult[Design]:
    """Every derived quantity of a design (mm, degrees); no files."""
    from ..pattern.report import design_report

    return OutputSet("info").result(design_report(design), design, spec_warnings(design))


def presets() -> JobResult[list[dict[str, str]]]:
    """The built-in designs and whether each can be built."""
    from ..pattern.presets import preset_table

    rows = preset_table()
    return OutputSet("presets").result({"presets": rows}, rows)


@dataclass(frozen=True)
class PatternValues:
    design: Design
    patterns: Mapping[str, CreasePattern]       # part name -> its crease pattern
    drawings: Mapping[str, Drawing]             # part name -> its 2D drawing (when SVG, DXF or PNG was asked)


def pattern(design: Design, *, part: Part = Part.BOTH, formats: Sequence[PatternFormat] = DEFAULT_FORMATS,
            profile: Profile = Profile.LASER, options: DrawOptions | None = None, stem: str = "rebo",
            command: str = "pattern", progress: Progress | None = None,
            allow_large: bool = False) -> JobResult[PatternValues]:
    """Every part of ``design`` in every format (SVG/DXF in ``profile``, FOLD, PNG preview).

    Each part's 2D drawing is built once and rendered to SVG, DXF and PNG.  Work
    beyond ``bounds.PATTERN_CELLS`` or ``bounds.PERFORATION_DASHES`` is refused
    unless ``allow_large``.
    """
    from ..formats.drawing import build_drawing
    from ..formats.fold import render_fold
    from ..formats.layers import profile as get_profile
    from ..formats.svg import drawing_to_svg
    from ..pattern.double import DoubleSpec, design_parts
    from ..pattern.layout import PRINTED_SIDE_NOTE, build_pattern

    specs = design_parts(design, part)
    formats = [PatternFormat(f) for f in dict.fromkeys(formats)]
    bounds.PATTERN_CELLS.check(sum(bounds.cells(s) for s in specs.values()), allow_large)
    if formats != [PatternFormat.FOLD] and options is not None:
        bounds.PERFORATION_DASHES.check(sum(bounds.perforation_dashes(s, options.perforation)
                                            for s in specs.values()), allow_large, "perforation = 2/1")
    prof = get_profile(profile)
    if progress:
        progress(f"rendering {len(specs)} part(s) as {','.join(formats)}")
    out = OutputSet(command)
    patterns: dict[str, CreasePattern] = {}
    drawings: dict[str, Drawing] = {}
    for name, spec in specs.items():
        pat = patterns[name] = build_pattern(spec)
        for fmt in formats:
            if fmt is PatternFormat.FOLD:
                data, shown = render_fold(pat), "-"
            else:
                if name not in drawings:
                    drawings[name] = build_drawing(pat, prof, options)
                drawing = drawings[name]
                if fmt is PatternFormat.SVG:
                    data, shown = drawing_to_svg(drawing, prof), prof.name
                elif fmt is PatternFormat.DXF:      # ezdxf takes 0.4 s to import: only for a DXF
                    from ..formats.dxf import drawing_to_dxf

                    data, shown = drawing_to_dxf(drawing, prof), prof.name
                else:
                    from ..formats.png import render_png

                    data, shown = render_png(drawing), "preview"
            out.add(f"{stem}-{name}.{fmt}", data, format=fmt.value, part=name, profile=shown,
                    spec=spec.to_dict(), units="mm")
    out.extra["printed_side"] = PRINTED_SIDE_NOTE
    report: dict[str, Any] = {"parts": {n: s.to_dict() for n, s in specs.items()}}
    if isinstance(design, DoubleSpec):
        out.extra["nesting"] = {"clearance_mm": design.clearance, "required_mm": design.required_clearance}
        report["nesting"] = out.extra["nesting"]
    report["files"] = [{"path": f.path, "format": f.format, "part": f.meta["part"], "bytes": len(f.data)}
                       for f in out.files]
    return out.result(report, PatternValues(design, patterns, drawings), spec_warnings(design, part))


def drawing_options(**kwargs: Any) -> DrawOptions:
    """DrawOptions from the options actually given (None = the default)."""
    return DrawOptions(**{k: v for k, v in kwargs.items() if v is not None})
