"""The spec fields as the API names them: units in every name, and how the page offers each one.

The API says ``cone_angle_deg`` where a spec (and a TOML spec file) says
``cone_angle``; this table is the one translation between the two, and the
page builds its controls from it (``GET /api/fields``).  Hard bounds are the
spec's own (``pattern.spec.LIMITS``); the slider range is only what the page
offers by dragging, the number box takes anything the spec accepts.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from ..jobs.inputs import FLAG_NAMES, PER_LAYER
from ..pattern.spec import LIMITS, ReboSpec, ThetaRule


@dataclass(frozen=True)
class SpecField:
    api: str                     # name in a request: cone_angle_deg
    spec: str                    # name in ReboSpec and TOML: cone_angle
    unit: str                    # mm, deg or "" (a count)
    label: str                   # what the page shows
    slider: tuple[float, float] | None = None   # range offered by the page's slider (None: a choice)
    step: float | None = None


SPEC_FIELDS: tuple[SpecField, ...] = (
    SpecField("n_sides", "n_sides", "", "sides n_r", (3, 12), 1),
    SpecField("n_layers", "n_layers", "", "layers n_l", (1, 30), 1),
    SpecField("layer_height_mm", "layer_height", "mm", "layer height dz", (2, 30), 0.5),
    SpecField("cone_angle_deg", "cone_angle", "deg", "cone angle β", (5, 85), 0.5),
    SpecField("base_side_mm", "base_side", "mm", "base side a", (5, 60), 0.5),
    SpecField("tuck_mm", "tuck", "mm", "tuck b", (0, 20), 0.5),
    SpecField("theta_rule", "theta_rule", "", "trapezoid rule"),
    SpecField("thickness_mm", "thickness", "mm", "sheet thickness t", (0.05, 1.0), 0.05),
    SpecField("glue_tab_mm", "glue_tab", "mm", "glue tab", (1, 15), 0.5),
)
BY_SPEC = {f.spec: f for f in SPEC_FIELDS}
BY_API = {f.api: f for f in SPEC_FIELDS}


def spec_fields_of(values: dict[str, Any]) -> dict[str, Any]:
    """API field values (given ones only) -> spec field values."""
    return {BY_API[k].spec: v for k, v in values.items() if k in BY_API and v is not None}


def api_fields_of(spec: dict[str, Any]) -> dict[str, Any]:
    """A spec's ``to_dict()`` -> the same values under API names."""
    return {BY_SPEC[k].api: v for k, v in spec.items() if k in BY_SPEC}


def field_table() -> list[dict[str, Any]]:
    """What ``GET /api/fields`` returns: each field, its default, bounds and whether it is per layer."""
    defaults = {f.name: f.default for f in dataclasses.fields(ReboSpec)}
    rows = []
    for f in SPEC_FIELDS:
        default = defaults[f.spec]
        row: dict[str, Any] = {"name": f.api, "spec_name": f.spec, "flag": FLAG_NAMES[f.spec], "unit": f.unit,
                               "label": f.label, "per_layer": f.spec in PER_LAYER,
                               "default": getattr(default, "value", default)}
        if f.slider is None:
            row["choices"] = [rule.value for rule in ThetaRule]
        else:
            row.update(integer=f.spec in ("n_sides", "n_layers"), slider_min=f.slider[0], slider_max=f.slider[1],
                       step=f.step, bounds=list(LIMITS.get(f.spec, (None, None))))
        rows.append(row)
    return rows
