"""Named sheet and bed sizes (mm), and parsing of a size given in a project file."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from ..errors import SpecError

INCH = 25.4


@dataclass(frozen=True)
class Size:
    """A named rectangle, width along x and height along y (mm)."""

    name: str
    width: float
    height: float
    description: str = ""

    def __post_init__(self) -> None:
        for key in ("width", "height"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise SpecError(key, f"= {v!r} must be a positive size in mm", f"{key} = 300")
            object.__setattr__(self, key, float(v))

    def __str__(self) -> str:
        return f"{self.name} ({self.width:g} x {self.height:g} mm)"


BEDS: dict[str, Size] = {s.name: s for s in (
    Size("laser-600x400", 600.0, 400.0, "common CO2 laser bed, 600 x 400 mm"),
    Size("laser-12x24in", 24 * INCH, 12 * INCH, "12 x 24 in laser bed (609.6 x 304.8 mm)"),
    Size("hobby-495x279", 495.0, 279.0, "hobby laser bed (Glowforge class), 495 x 279 mm"),
    Size("a4", 210.0, 297.0, "ISO A4 sheet (printer, plotter or cutting machine)"),
    Size("letter", 8.5 * INCH, 11 * INCH, "US Letter sheet (215.9 x 279.4 mm)"),
)}

PAPERS: dict[str, Size] = {k: BEDS[k] for k in ("a4", "letter")}

_SIZE_TEXT = re.compile(r"^\s*([0-9.]+)\s*[xX×]\s*([0-9.]+)\s*(mm|in)?\s*$")


def parse_size(value: Any, key: str, presets: dict[str, Size] = BEDS) -> Size:
    """A Size from a preset name, "600x400" / "24x12in", [w, h] or {width, height} (mm)."""
    if isinstance(value, Size):
        return value
    hint = "one of " + ", ".join(presets) + ", or [width, height] in mm"
    if isinstance(value, str):
        if value.lower() in presets:
            return presets[value.lower()]
        m = _SIZE_TEXT.match(value)
        if m is None:
            raise SpecError(key, f"unknown size {value!r}", hint)
        scale = INCH if m.group(3) == "in" else 1.0
        w, h = float(m.group(1)) * scale, float(m.group(2)) * scale
        return _custom(w, h, key)
    if isinstance(value, dict):
        unknown = set(value) - {"width", "height"}
        if unknown or len(value) != 2:
            raise SpecError(key, f"= {value!r} needs exactly the keys width and height (mm)", hint)
        return _custom(value["width"], value["height"], key)
    if isinstance(value, (list, tuple)) and len(value) == 2:
        return _custom(value[0], value[1], key)
    raise SpecError(key, f"= {value!r} is not a size", hint)


def _custom(w: Any, h: Any, key: str) -> Size:
    try:
        size = Size("custom", w, h)
    except SpecError as exc:
        raise SpecError(key, f"= [{w!r}, {h!r}]: {exc}", "[600, 400]") from None
    if max(size.width, size.height) > 10000:
        raise SpecError(key, f"= {size.width:g} x {size.height:g} mm is larger than 10 m; a typo?", "[600, 400]")
    return Size(f"{size.width:g}x{size.height:g}mm", size.width, size.height, "custom size")
