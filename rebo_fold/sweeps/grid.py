"""The points of a study: a grid (``NAME=A:B:STEP`` or ``NAME=V1,V2,...``) or a seeded Latin hypercube
over ranges (``NAME=A:B`` with ``sample``).

A name is a spec field (``cone_angle``, ``n_sides``, ... or the paper's ``beta``, ``n_r``), one layer's
field of a double design (``outer.cone_angle``), the sheet (``sheet``: preset names) or a sheet constant
of the physics model (``E_MPa``, ``nu``, ``crease_width``, ``crease_factor``).  Points come in a fixed
order (the product of the axes in the order given; samples in the order drawn), so a table's rows do too.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

from ..errors import SpecError
from ..pattern.spec import SPEC_ALIASES, ReboSpec

SPEC_FIELDS = tuple(f for f in ReboSpec.__dataclass_fields__ if f != "theta_rule")
WHOLE = ("n_sides", "n_layers")
SHEET_FIELDS = ("E_MPa", "nu", "crease_width", "crease_factor")
MAX_AXIS_VALUES = 100_000
EXAMPLE = "--grid cone_angle=20:45:5 or --grid n_sides=4,6,8"


@dataclass(frozen=True)
class Axis:
    """One swept parameter: its values (a grid) or its range (sampled)."""

    name: str
    values: tuple[Any, ...] = ()
    low: float | None = None
    high: float | None = None

    @property
    def is_range(self) -> bool:
        return self.low is not None


def canonical(name: str) -> str:
    """The field a user's name sets (``beta`` -> ``cone_angle``, ``outer.b`` -> ``outer.tuck``), or a refusal."""
    layer, _, field = name.rpartition(".")
    field = SPEC_ALIASES.get(field, field)
    if layer in ("", "outer", "inner") and field in SPEC_FIELDS:
        return f"{layer}.{field}" if layer else field
    if not layer and field in (*SHEET_FIELDS, "sheet"):
        return field
    known = ", ".join([*SPEC_FIELDS, "outer.FIELD", "inner.FIELD", "sheet", *SHEET_FIELDS])
    raise SpecError("grid", f"{name!r} is not a parameter a sweep can vary", f"one of {known}")


def _number(text: str, name: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise SpecError("grid", f"{name}: {text!r} is not a number", EXAMPLE) from None
    if not math.isfinite(value):
        raise SpecError("grid", f"{name}: {text!r} is not a finite number", EXAMPLE)
    return value


def _check_sheets(names: tuple[str, ...]) -> None:
    """Each a preset sheet or a sheet file that is there, so a typo is refused before any row is solved."""
    from pathlib import Path

    from ..stiffness.physics.sheets.presets import PRESETS

    for n in names:
        if n not in PRESETS and not (n.endswith(".toml") and Path(n).is_file()):
            raise SpecError("grid", f"sheet: {n!r} is not a preset sheet or a sheet .toml file that exists",
                            "--grid sheet=" + ",".join(PRESETS[:2]))


def _cast(name: str, value: float) -> Any:
    field = name.rpartition(".")[2]
    if field in WHOLE:
        if value != round(value):
            raise SpecError("grid", f"{name}: {value:g} is not a whole number", f"{name}=4,6,8")
        return round(value)
    return value


def parse_axis(text: str, sampled: bool = False) -> Axis:
    """``cone_angle=20:45:5`` (inclusive), ``n_sides=4,6,8``, ``sheet=a,b``; ``cone_angle=20:45`` when sampled."""
    name, sep, values = text.partition("=")
    if not sep or not name.strip() or not values.strip():
        raise SpecError("grid", f"{text!r} is not NAME=VALUES", EXAMPLE)
    name = canonical(name.strip())
    values = values.strip()
    if name == "sheet":
        if sampled or ":" in values:
            raise SpecError("grid", "sheet takes a list of sheet names, not a range", "--grid sheet=NAME,NAME")
        sheets = tuple(dict.fromkeys(v.strip() for v in values.split(",") if v.strip()))
        _check_sheets(sheets)
        return Axis(name, sheets)
    if ":" in values:
        parts = [_number(p, name) for p in values.split(":")]
        if sampled:
            if len(parts) != 2 or not parts[0] < parts[1]:
                raise SpecError("grid", f"{name}: a sampled range is LOW:HIGH with LOW < HIGH", f"{name}=20:45")
            return Axis(name, low=parts[0], high=parts[1])
        if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
            raise SpecError("grid", f"{name}: a grid range is START:STOP:STEP with STEP > 0 and STOP >= START",
                            f"{name}=20:45:5")
        start, stop, step = parts
        steps = (stop - start) / step if math.isfinite(stop - start) else math.inf     # inf: a span or step
        if not steps < MAX_AXIS_VALUES:                   # beyond floats' range, caught before floor() overflows
            many = f"{math.floor(steps) + 1:,} values" if math.isfinite(steps) else "more values than a float counts"
            span = stop - start
            step_hint = f"a step of {span / 100:g}" if math.isfinite(span) and span > 0 else f"{name}=20:45:5"
            raise SpecError("grid", f"{name}: {many}, more than {MAX_AXIS_VALUES:,} on one axis", step_hint)
        count = math.floor(steps + 1e-9) + 1
        return Axis(name, tuple(_cast(name, round(start + i * step, 12)) for i in range(count)))
    if sampled:
        raise SpecError("grid", f"{name}: --sample draws from ranges LOW:HIGH", f"{name}=20:45")
    return Axis(name, tuple(dict.fromkeys(_cast(name, _number(v.strip(), name)) for v in values.split(","))))


def _names(axes: list[Axis]) -> list[str]:
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise SpecError("grid", f"{names} names a parameter twice", "each parameter in one --grid")
    return names


def grid_points(axes: list[Axis]) -> list[dict[str, Any]]:
    """Every combination of the axes' values, the first axis varying slowest."""
    names = _names(axes)
    return [dict(zip(names, combo)) for combo in itertools.product(*(a.values for a in axes))]


def sample_points(axes: list[Axis], count: int, seed: int) -> list[dict[str, Any]]:
    """``count`` points of a seeded Latin hypercube over the axes' ranges (whole fields rounded)."""
    from scipy.stats import qmc

    _names(axes)
    unit = qmc.LatinHypercube(d=len(axes), seed=seed).random(count)
    points = []
    for row in unit:
        point = {}
        for a, u in zip(axes, row):
            assert a.low is not None and a.high is not None
            value = a.low + float(u) * (a.high - a.low)
            point[a.name] = round(value) if a.name.rpartition(".")[2] in WHOLE else round(value, 9)
        points.append(point)
    return points
