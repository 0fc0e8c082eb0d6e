"""The job sheet: what to cut, score and fold, in which order, and what each spring should do.

Written as Markdown (readable as plain text) and as PDF pages.  Every number
comes from the build: sheet counts and use from the nesting, line lengths
from the sheet drawings (arcs and circles at their true length), masses
from the part areas and the materials' densities, fold angles from the
patterns' rest states, stiffness from ``rebo_fold.stiffness.predict`` (with
its validity flags).  Operations are listed per material: paper is
engraved, scored and cut; acrylic plates only engraved and cut.
"""

from __future__ import annotations

import textwrap

from ..errors import SpecError
from ..formats.layers import CUT_ORDER, Operation
from ..formats.layers import profile as get_profile
from ..pattern.layout import CLASSES, PRINTED_SIDE_NOTE, CreasePattern
from ..version import __version__

CLASS_TEXT = {
    "layer": "layer boundary across a panel (larger polygon side)",
    "layer_fin": "layer boundary across a fin's inner ply",
    "waist_long": "waist across a panel (smaller polygon side)",
    "waist_short": "waist across a fin's inner ply",
    "diagonal": "diagonal: a corner edge of the frustum",
    "fin_fold": "fin fold (flat, 180 deg)",
    "tab_hinge": "glue-tab hinge (flat, 180 deg)",
    "tab_layer": "layer boundary across the glue tab",
    "tab_waist": "waist across the glue tab",
    "mount_hinge": "mounting-tab hinge",
}
OPERATION_TEXT = {
    Operation.LABEL: "engrave or mark lightly (part names, plate marks; never through)",
    Operation.MOUNTAIN: "score, from the printed side: mountain creases",
    Operation.VALLEY: "score, from the printed side: valley creases",
    Operation.GLUE: "mark only (glue area), or switch the layer off",
    Operation.CUT: "cut through: inner cuts, then every outline last",
}


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"] + \
        ["| " + " | ".join(r) + " |" for r in rows]


def _stiffness(design) -> str:
    try:
        from ..stiffness import predict
    except ImportError:
        return "not available (no stiffness model installed)"
    try:
        pred = predict(design)
    except SpecError as exc:
        return f"not predicted: {exc}"
    text = f"{pred.stiffness:.0f} N/m ({pred.model}"
    if len(pred.layers) > 1:
        text += "; " + " + ".join(f"{name} {k:.0f}" for name, k in pred.layers)
    text += ")"
    if pred.flags:
        text += "; less certain: " + "; ".join(pred.flags)
    return text


def _crease_rows(pat: CreasePattern) -> list[list[str]]:
    length = pat.edge_lengths()
    rows = []
    for name, angles in pat.fold_angles_by_class().items():
        sel = pat.edges_class == CLASSES.index(name)
        kinds = sorted({"mountain" if a < 0 else "valley" for a in angles})
        rows.append([CLASS_TEXT.get(name, name), " / ".join(kinds),
                     ", ".join(f"{a:+.1f}" for a in angles), str(int(sel.sum())), f"{length[sel].sum():.0f}"])
    return rows


def _folding(title: str, count: int, parts, design, clearance: float | None) -> list[str]:
    """Crease tables and folding order of one spring design (its parts: one per layer)."""
    pats = [(p.name, p.source) for p in parts if isinstance(p.source, CreasePattern)]
    double = len(pats) > 1
    lines = [f"### {title} x {count}", "",
             f"- design: {'; '.join(pat.spec.describe() + f' ({name})' for name, pat in pats)}",
             f"- predicted stiffness: {_stiffness(design)}", ""]
    for name, pat in pats:
        lines += [f"Creases of {name} (fold angle at rest, deg, valley positive, seen from the printed side):", ""]
        lines += _table(["crease", "fold", "angle", "count", "length mm"], _crease_rows(pat)) + [""]
    tabs = any(p.info.get("mount_tabs") for p in parts)
    steps = [
        "Lay each part printed side up. A mountain rises toward you (printed side on the outside of the fold); "
        "a valley sinks away from you.",
        "Pre-crease every scored line on the flat sheet, one at a time, fold it fully and open it again: "
        "the vertical fin folds and the glue-tab hinge first, then the horizontal layer boundaries and waists, "
        "then the diagonals.",
        "Fold every fin fold flat (180 deg, mountain): each corner becomes a double-ply fin standing outward "
        "in the plane of its face.",
        "Collapse the tube from one end, one layer at a time: layer boundaries fold as mountains and long "
        "waists as valleys while the diagonals become the frustum's corner edges; work each layer to the angles "
        "in the table.",
        "Close the seam: put transfer tape on the glue area (printed side of the tab), fold the tab along its "
        "hinge under face 0 and press; the printed side ends up outside.",
    ]
    if double:
        steps.append("Slide the inner tube into the outer one, corners aligned and layer boundaries level"
                     + (f" (clearance {clearance:.2f} mm)." if clearance is not None else "."))
    steps.append("Mount: fold the mounting tabs along their hinges and pass them through the plate slots."
                 if tabs else "Mount: this pattern has no mounting tabs (the project option mount_tabs = true "
                 "adds them); the paper secures each REBO to its plates with tabs.")
    lines += ["Folding order:", ""] + [f"{i}. {s}" for i, s in enumerate(steps, 1)] + [""]
    return lines


def _plates(title: str, count: int, parts, materials) -> list[str]:
    names = ", ".join(p.name for p in parts if p.info.get("kind") == "plate")
    thick = {f"{materials[p.material].thickness:g} mm {p.material}" for p in parts if p.info.get("kind") == "plate"}
    return [f"### {title}: plates x {count}", "",
            f"1. Cut {names} from {', '.join(sorted(thick))}, top face up as drawn: the file engraves first "
            "(labels, the sensor's locating ring), then cuts the holes and slots, every outline last.",
            "2. Check a slot against a folded tab before cutting the rest; remove the protective film.", ""]


def _group_notes(group, materials) -> list[str]:
    if group.kind == "spring":
        return _folding(group.name, group.count, group.parts, group.design, group.info.get("nesting_clearance_mm"))
    if group.kind == "robot":
        per = group.info.get("springs_per_robot", 3)
        lines = _folding(f"{group.name} springs", per * group.count, group.parts, group.design.spring,
                         group.info.get("nesting_clearance_mm"))
        lines += _plates(group.name, group.count, group.parts, materials)
        lines += [f"Assemble each robot ({group.count} in all): stand {per} springs on the bottom plate with their "
                  "tabs through its slots, folded flat underneath; put the top plate on their upper tabs the same "
                  "way. Motors, pulleys, tendons and the force sensor: `rebo robot` (docs/robot-build.md) writes "
                  "them with the bill of materials.", ""]
        return lines
    if group.kind == "plate":
        return _plates(group.name, group.count, group.parts, materials)
    return [f"### {group.name} x {group.count}", "", f"- {group.kind}: see its own assembly notes.", ""]


def _mass(material, area: float) -> str:
    mass = material.mass_g(area)
    return "-" if mass is None else f"{mass:.1f}"


def jobsheet_markdown(build) -> str:
    p = build.project
    prof = get_profile(p.machine.profile)
    m = p.machine
    lines = [f"# Job sheet: {p.name}", "",
             f"rebo_fold {__version__}. Units: mm, g, N/m. {PRINTED_SIDE_NOTE[0].upper() + PRINTED_SIDE_NOTE[1:]}.",
             "", "## Materials", ""]
    rows = []
    for name, layout in build.layouts.items():
        mat = p.materials[name]
        mine = [s for s in build.sheets if s.material == name]
        area = sum(s.parts_area for s in mine)
        use = 100 * area / (layout.sheet_count * layout.sheet.width * layout.sheet.height)
        rows.append([name, f"{mat.thickness:g}", f"{layout.sheet.width:g} x {layout.sheet.height:g}",
                     str(layout.sheet_count), f"{use:.1f} %", _mass(mat, area)])
    lines += _table(["material", "thickness mm", "sheet mm", "sheets", "use", "parts mass g"], rows) + [""]
    lines += ["## Parts", ""]
    rows = []
    masses = any(mat.grams_per_m2 is not None for mat in p.materials.values())
    for g in build.groups:
        for part in g.parts:
            x0, y0, x1, y1 = part.footprint
            mass = [_mass(p.materials[part.material], part.area)] if masses else []
            rows.append([part.name, g.name, str(part.count), f"{x1 - x0:.1f} x {y1 - y0:.1f}", part.material,
                         *mass, "yes" if part.rotate else "no"])
    header = ["part", "group", "copies", "size mm", "material"] + (["mass g each"] if masses else []) + ["may turn"]
    lines += _table(header, rows) + [""]
    lines += ["## Sheets", "", f"Machine: bed {m.bed}, profile {prof.name}, kerf {m.kerf:g} mm"
              + (f", perforated scores {m.perforation[0]:g}/{m.perforation[1]:g} mm (cut/bridge)" if m.perforation
                 else "") + f", margin {m.margin:g} mm, gap {m.gap:g} mm. Lay every sheet printed side up"
              + (" (plates: top face up)." if any(g.kind in ("plate", "robot") for g in build.groups) else "."), ""]
    rows = []
    for s in build.sheets:
        names: dict[str, int] = {}
        for a in s.layout.on_sheet(s.index):
            names[a.part] = names.get(a.part, 0) + 1
        rows.append([f"{s.material} {s.index + 1}/{s.count}", ", ".join(f"{k} x{v}" for k, v in names.items()),
                     f"{100 * s.use:.1f} %", " ".join(s.files.get(f, "") for f in ("svg", "dxf")).strip() or "-"])
    lines += _table(["sheet", "parts", "use", "files"], rows) + [""]
    lines += ["## Machine operations, in file order", ""]
    for material in build.layouts:
        sheets = [s for s in build.sheets if s.material == material]
        if len(build.layouts) > 1:
            lines += [f"### {material} ({p.materials[material].thickness:g} mm)", ""]
        lines += _table(["order", "layer", "colour", "operation", "paths", "length mm"],
                        _operations(sheets, prof)) + [""]
    lines += ["Test score power on a scrap of the same material first: a score must fold cleanly without "
              "cutting through.", "", "## Folding", ""]
    for g in build.groups:
        lines += _group_notes(g, p.materials)
    return "\n".join(lines) + "\n"


def _operations(sheets, prof) -> list[list[str]]:
    """The layers these sheets use, in cut order: paths and circles, texts, line length."""
    rows: list[list[str]] = []
    for op in CUT_ORDER:
        if not prof.has(op):
            continue
        items = [q for s in sheets for q in (*s.drawing.paths, *s.drawing.circles) if q.op is op]
        texts = sum(1 for s in sheets for t in s.drawing.texts if t.op is op)
        if not items and not texts:
            continue                        # acrylic plates: no scores, no glue marks
        style = prof.styles[op]
        count = f"{len(items)}" + (f" + {texts} texts" if texts else "")
        rows.append([str(len(rows) + 1), op.value.upper(), style.colour, OPERATION_TEXT[op], count,
                     f"{sum(q.length for q in items):.0f}"])
    return rows


def jobsheet_pdf(markdown: str, paper) -> bytes:
    """The job sheet as plain monospaced PDF pages on ``paper``."""
    from .pdf import PT, RC, _mm_axes, _mpl, figures_to_pdf

    matplotlib, Figure = _mpl()
    w, h = paper.width, paper.height
    fs_mm, margin = 2.5, 15.0
    width_chars = int((w - 2 * margin) / (0.6 * fs_mm))
    lines: list[str] = []
    for raw in _aligned_tables(markdown.splitlines()):
        lines += textwrap.wrap(raw, width_chars, subsequent_indent="   ") or [""]
    per_page = int((h - 2 * margin) / (1.25 * fs_mm))     # measured line pitch of DejaVu Sans Mono at 1.2
    pages = [lines[i:i + per_page] for i in range(0, len(lines), per_page)] or [[]]
    figs = []
    with matplotlib.rc_context(RC):
        for k, chunk in enumerate(pages, 1):
            fig = Figure(figsize=(w / 25.4, h / 25.4))
            ax = _mm_axes(fig, (0, 0, w, h), w, h, (0, 0, w, h))
            ax.text(margin, h - margin, "\n".join(chunk), family="DejaVu Sans Mono", fontsize=fs_mm * PT,
                    va="top", linespacing=1.2)
            ax.text(w - margin, margin * 0.5, f"page {k} of {len(pages)}", fontsize=2.2 * PT, ha="right")
            figs.append(fig)
    return figures_to_pdf(figs)


def _aligned_tables(lines: list[str]) -> list[str]:
    """Markdown tables as padded columns, for a monospaced page."""
    out: list[str] = []
    block: list[list[str]] = []

    def flush() -> None:
        if not block:
            return
        rows = [r for r in block if not all(set(c) <= {"-"} for c in r)]
        widths = [max(len(r[i]) for r in rows if i < len(r)) for i in range(max(map(len, rows)))]
        for k, r in enumerate(rows):
            out.append("  ".join(c.ljust(widths[i]) for i, c in enumerate(r)).rstrip())
            if k == 0:
                out.append("  ".join("-" * w for w in widths))
        block.clear()

    for line in lines:
        if line.startswith("|") and line.endswith("|"):
            block.append([c.strip() for c in line[1:-1].split("|")])
        else:
            flush()
            out.append(line)
    flush()
    return out
