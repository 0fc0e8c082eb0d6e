"""The juggler's bill of materials as Markdown and JSON (mm, g)."""

from __future__ import annotations

from typing import Any

from .strict_json import dumps


def _g(x: float | None) -> str:
    if x is None:
        return ""
    return f"{x:.2g}" if abs(x) < 1 else f"{x:.1f}"


def bom_markdown(bom: dict[str, Any]) -> str:
    lines = ["# Juggler bill of materials", "",
             "All lengths in mm, masses in g. Masses are estimates from the parts' areas and volumes.", "",
             "| category | part | qty | size (mm) | unit mass (g) | mass (g) | description |",
             "| --- | --- | ---: | --- | ---: | ---: | --- |"]
    for it in bom["items"]:
        lines.append(f"| {it['category']} | {it['part']} | {it['quantity']} | {it['size_mm']} | "
                     f"{_g(it['unit_mass_g'])} | {_g(it['mass_g'])} | {it['description']} |")
    m, d = bom["masses"], bom["densities"]
    lines += ["", "## Masses", "",
              f"Densities: paper {d['paper_g_per_m2']:g} g/m², acrylic {d['acrylic_g_per_cm3']:g} g/cm³, "
              f"PLA {d['pla_g_per_cm3']:g} g/cm³ (solid), tendon {d['tendon_g_per_m']:g} g/m.", "",
              "| quantity | estimate (g) | paper (g) | ratio |", "| --- | ---: | ---: | ---: |",
              f"| one double-layer spring | {m['spring_g']:.1f} | {m['spring_paper_g']:g} | {m['spring_ratio']:.2f} |",
              f"| compliant body ({m['compliant_body_includes']}) | {m['compliant_body_g']:.1f} | "
              f"{m['compliant_body_paper_g']:g} | {m['compliant_body_ratio']:.2f} |",
              f"| both plates | {m['plates_g']:.1f} | | |", f"| three pulleys | {m['pulleys_g']:.1f} | | |", "",
              "The spring estimate counts the sheet alone (no transfer tape, no trimming margin); the paper does "
              "not give its plates' size or thickness, nor what its 220 g includes.", ""]
    s = bom["stroke"]
    lines += ["## Stroke", "",
              f"Torque limit τ_c = {s['torque_limit_Nm']:.4f} N·m on r_p = {s['pulley_radius_mm']:g} mm gives "
              f"{s['tendon_force_N']:.2f} N of tendon force; with K_s = {s['spring_stiffness_N_per_m']:g} N/m, "
              f"l_min = l_max − (τ_c/r_p)/K_s = {s['l_max_mm']:g} − {s['stroke_mm']:.2f} = {s['l_min_mm']:.2f} mm "
              f"(motor at {s['motor_angle_at_l_min_deg']:.1f}°). "
              f"Spring rest length {s['spring_rest_length_mm']:g} mm, "
              f"plate mid-planes {s['plate_midplane_distance_at_rest_mm']:g} mm apart at rest.", "",
              "## Checks", "", "| check | ok | value | bound | what |", "| --- | --- | ---: | ---: | --- |"]
    for c in bom["checks"]:
        lines.append(f"| {c['name']} | {'yes' if c['ok'] else 'NO'} | {c['value']:.3f} {c['unit']} | "
                     f"{c['bound']:g} | {c['text']} |")
    return "\n".join(lines) + "\n"


def bom_json(bom: dict[str, Any]) -> bytes:
    return dumps(bom)
