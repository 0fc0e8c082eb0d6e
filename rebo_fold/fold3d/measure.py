"""Measurements of a folded spring (mm, mm^2, mm^3, g).

Mass is the flat sheet's area times an areal density.  The paper's sheet is
8 mil (0.2 mm) polyester-coated synthetic paper; we take 250 g/m^2
(0.2 mm at about 1.25 g/cm^3, typical of polyester-based synthetic papers).
The paper weighs a double REBO at about 16 g; our juggler estimate is lower
(about 10 g) because it counts the sheet alone, not the transfer tape, the
tabs that secure the spring to the plates or any trimming margin.
"""

from __future__ import annotations

from typing import Any

import numpy as np

AREAL_DENSITY_G_M2 = 250.0     # 8 mil polyester-coated synthetic paper (assumed, see module doc)
PAPER_DOUBLE_REBO_MASS_G = 16.0


def measurements(folded, solid=None, areal_density: float = AREAL_DENSITY_G_M2) -> dict[str, Any]:
    """Rest length, envelope diameters, sheet area, mass estimate, solid volume, strain.

    ``outer_diameter_mm``: the circumscribing cylinder of the thick sheet at the rest
    state's fin tips; ``solid_outer_diameter_mm`` (with a solid) that of the solid itself,
    whose fins have crept out by what the ply joints take;
    ``inner_diameter_mm``: the clear bore, the inscribed circle of the innermost
    waist less half a sheet.  Both are exact for the rest state.
    """
    layers = folded.layers
    t_out = layers[0].spec.thickness
    t_in = layers[-1].spec.thickness
    r_max = max(float(np.hypot(f.coords3d[:, 0], f.coords3d[:, 1]).max()) for f in layers)
    bore = min(f.spec.geometry.waist_apothem for f in layers)
    area = sum(f.sheet_area for f in layers)
    out: dict[str, Any] = {
        "part": folded.part,
        "rest_length_mm": float(layers[0].spec.geometry.rest_length),
        "outer_diameter_mm": 2.0 * r_max + t_out,
        "inner_diameter_mm": 2.0 * bore - t_in,
        "sheet_area_mm2": area,
        "areal_density_g_m2": areal_density,
        "mass_g": area * 1e-6 * areal_density,
        "max_edge_strain": max(f.max_strain for f in layers),
        "theta_rule": layers[0].spec.theta_rule.value,
    }
    if folded.part == "assembly":
        out["paper_mass_g"] = PAPER_DOUBLE_REBO_MASS_G
        out["clearance_3d_mm"] = folded.clearance3d.distance
        out["clearance_bound_mm"] = folded.clearance_bound
    if solid is not None:
        from .solid import sheet_radius

        # the thick sheet's own envelope is a little wider: its fins creep out (docs/fold3d.md)
        out["solid_outer_diameter_mm"] = 2.0 * max(sheet_radius(f) for f in layers)
        out["solid_volume_mm3"] = round(solid.volume, 6)     # a union's last digits vary run to run (manifold3d 3)
        out["sheet_volume_mm3"] = solid.expected_volume
        out["solid_caps"] = solid.caps
    return out
