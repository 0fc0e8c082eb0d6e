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


def format_report(report: dict[str, Any]) -> str:
    """A two- or three-column text table of a design report."""
    names = ["outer", "inner"] if report["kind"] == "double" else ["single"]
    cols = [report[n] for n in names]
    lines = [f"{'quantity':<24}" + "".join(f"{n:>14}" for n in names)]

    def row(label: str, values: list[Any]) -> None:
        cells = "".join(f"{v:>14.4f}" if isinstance(v, float) else f"{v!s:>14}" for v in values)
        lines.append(f"{label:<24}{cells}")

    for key in cols[0]["spec"]:
        row(key, [c["spec"][key] for c in cols])
    lines.append("")
    for key in cols[0]["derived"]:
        row(key, [c["derived"][key] for c in cols])
    lines.append("")
    classes = sorted({k for c in cols for k in c["fold_angles_deg"]})
    for key in classes:
        row(f"fold {key} [deg]", [",".join(f"{a:g}" for a in c["fold_angles_deg"].get(key, [])) or "-"
                                  for c in cols])
    if report["kind"] == "double":
        lines.append("")
        row("nesting clearance_mm", [report["nesting"]["clearance_mm"], ""])
        row("nesting required_mm", [report["nesting"]["required_mm"], ""])
    lines.append("")
    lines.append(cols[0]["printed_side"])
    for n, c in zip(names, cols):
        lines.extend(f"warning ({n}): {w}" for w in c["warnings"])
    return "\n".join(lines)
