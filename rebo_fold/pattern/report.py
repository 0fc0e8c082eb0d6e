"""Every derived quantity of a design, as a plain dict (interface units: mm, deg)."""

from __future__ import annotations

import math
from typing import Any

from .double import DoubleSpec, clearance_profile
from .geometry import theta_exact, theta_paper
from .layout import PRINTED_SIDE_NOTE, build_pattern
from .spec import ReboSpec


def spec_report(spec: ReboSpec) -> dict[str, Any]:
    geo = spec.geometry
    pat = build_pattern(spec)
    return {
        "spec": spec.to_dict(),
        "derived": {
            "theta_deg": math.degrees(geo.theta),
            "theta_exact_deg": math.degrees(theta_exact(spec.n_sides, geo.beta)),
            "theta_paper_deg": math.degrees(theta_paper(spec.n_sides, geo.beta)),
            "alpha_deg": math.degrees(geo.alpha),
            "h_mm": geo.h,
            "l1_mm": geo.l1,
            "c_mm": geo.c,
            "column_width_mm": geo.column_width,
            "base_side_mm": geo.base_side,
            "small_side_mm": geo.small_side,
            "small_side_drawn_mm": geo.small_side_drawn,
            "circumradius_mm": geo.circumradius,
            "waist_circumradius_mm": geo.waist_circumradius,
            "outer_radius_mm": geo.outer_radius,
            "rest_length_mm": geo.rest_length,
            "sheet_width_mm": pat.width,
            "sheet_height_mm": pat.height,
            "vertices": len(pat.vertices_coords),
            "edges": len(pat.edges_vertices),
            "faces": len(pat.faces_vertices),
        },
        "fold_angles_deg": pat.fold_angles_by_class(),
        "printed_side": PRINTED_SIDE_NOTE,
        "warnings": spec.warnings(),
    }


def design_report(design: ReboSpec | DoubleSpec) -> dict[str, Any]:
    if isinstance(design, DoubleSpec):
        return {
            "kind": "double",
            "outer": spec_report(design.outer),
            "inner": spec_report(design.inner),
            "nesting": {"clearance_mm": design.clearance, "required_mm": design.required_clearance,
                        **{f"horizontal_gap_{k}_mm": v
                           for k, v in clearance_profile(design.outer, design.inner).items()}},
        }
    return {"kind": "single", "single": spec_report(design)}
