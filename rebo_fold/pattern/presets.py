"""Built-in designs from the paper, under reading B (``a`` = base side, ``b`` = tuck).

``juggler`` is the double-layer spring of the paper's juggling robot; the
``specimen-NN`` series are the single-layer test springs (a = 20, b = 6 mm,
dz = 10 mm, n = 6, 8 layers, beta = 15..45 deg).  ``specimen-15`` cannot be
folded as an exact frustum: its smaller side would be -1.5 mm.  It is listed,
and refused with the reason, rather than silently changed.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..errors import SpecError
from .double import DoubleSpec
from .spec import ReboSpec

Design = ReboSpec | DoubleSpec

JUGGLER_OUTER: dict[str, Any] = dict(cone_angle=45.0, base_side=20.0, tuck=5.0)
JUGGLER_INNER: dict[str, Any] = dict(cone_angle=25.0, base_side=19.0, tuck=0.0)
SPECIMEN_ANGLES = (15, 20, 25, 30, 35, 40, 45)


def _juggler() -> DoubleSpec:
    return DoubleSpec(outer=ReboSpec(**JUGGLER_OUTER), inner=ReboSpec(**JUGGLER_INNER))


def _specimen(beta: float) -> Callable[[], ReboSpec]:
    return lambda: ReboSpec.from_paper(20.0, 6.0, cone_angle=float(beta))


PRESETS: dict[str, tuple[str, Callable[[], Design]]] = {
    "juggler": ("double-layer juggler spring: outer 45 deg a=20 b=5, inner 25 deg a=19 b=0", _juggler),
    "juggler-outer": ("outer layer of the juggler spring (45 deg, a=20, b=5)", lambda: ReboSpec(**JUGGLER_OUTER)),
    "juggler-inner": ("inner layer of the juggler spring (25 deg, a=19, b=0)", lambda: ReboSpec(**JUGGLER_INNER)),
    **{f"specimen-{b}": (f"paper test specimen, beta={b} deg, a=20 b=6", _specimen(b)) for b in SPECIMEN_ANGLES},
}


def preset(name: str) -> Design:
    """The named built-in design; raises SpecError for unknown or unbuildable ones."""
    if name not in PRESETS:
        raise SpecError("preset", f"unknown preset {name!r}", "one of " + ", ".join(PRESETS))
    return PRESETS[name][1]()


def preset_table() -> list[dict[str, str]]:
    """Every preset with its status: 'ok' or the reason it cannot be built."""
    rows = []
    for name, (text, make) in PRESETS.items():
        try:
            make()
            status = "ok"
        except SpecError as exc:
            status = f"refused: {exc}"
        rows.append({"name": name, "description": text, "status": status})
    return rows
