"""The job sheet: what to cut, score and fold, in which order, and what each spring should do.

Written as Markdown (readable as plain text) and as PDF pages.  Every number
comes from the build: sheet counts and use from the nesting, line lengths
from the sheet drawings, fold angles from the patterns' rest states,
stiffness from ``rebo_fold.stiffness.predict`` (with its validity flags).
"""

from __future__ import annotations

import textwrap

import numpy as np

from .. import __version__
from ..errors import SpecError
from ..formats.layers import CUT_ORDER, Operation, profile as get_profile
from ..pattern.layout import CLASSES, PRINTED_SIDE_NOTE, CreasePattern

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
    Operation.LABEL: "engrave or mark lightly (part names; never through)",
    Operation.MOUNTAIN: "score, from the printed side: mountain creases",
    Operation.VALLEY: "score, from the printed side: valley creases",
    Operation.GLUE: "mark only (glue area), or switch the layer off",
    Operation.CUT: "cut through: inner cuts, then every outline last",
}


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"] + \
        ["| " + " | ".join(r) + " |" for r in rows]


def _polyline_length(points: np.ndarray, closed: bool) -> float:
    pts = np.vstack([points, points[:1]]) if closed else points
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def _stiffness(group) -> str:
    try:
        from ..stiffness import predict
    except ImportError:
        return "not available (no stiffness model installed)"
    try:
        pred = predict(group.design)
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


def _folding(group) -> list[str]:
    pats = [(p.name, p.source) for p in group.parts if isinstance(p.source, CreasePattern)]
    double = len(pats) > 1
    lines = [f"### {group.name} x {group.count}", "",
             f"- design: {'; '.join(p.source.spec.describe() + f' ({p.name})' for p in group.parts)}",
             f"- predicted stiffness: {_stiffness(group)}", ""]
    for name, pat in pats:
        lines += [f"Creases of {name} (fold angle at rest, deg, valley positive, seen from the printed side):", ""]
        lines += _table(["crease", "fold", "angle", "count", "length mm"], _crease_rows(pat)) + [""]
    tabs = any(p.info.get("mount_tabs") for p in group.parts)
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
        clear = group.info.get("nesting_clearance_mm")
        steps.append("Slide the inner tube into the outer one, corners aligned and layer boundaries level"
                     + (f" (clearance {clear:.2f} mm)." if clear is not None else "."))
    steps.append("Mount: fold the mounting tabs along their hinges and pass them through the plate slots."
                 if tabs else "Mount: this pattern has no mounting tabs (the project option mount_tabs = true "
                 "adds them); the paper secures each REBO to its plates with tabs.")
    lines += ["Folding order:", ""] + [f"{i}. {s}" for i, s in enumerate(steps, 1)] + [""]
    return lines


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
        mass = f"{area * 1e-6 * mat.areal_density:.1f}" if mat.areal_density is not None else "-"
        rows.append([name, f"{mat.thickness:g}", f"{layout.sheet.width:g} x {layout.sheet.height:g}",
                     str(layout.sheet_count), f"{use:.1f} %", mass])
    lines += _table(["material", "thickness mm", "sheet mm", "sheets", "use", "parts mass g"], rows) + [""]
    lines += ["## Parts", ""]
    rows = []
    for g in build.groups:
        for part in g.parts:
            x0, y0, x1, y1 = part.footprint
            rows.append([part.name, g.name, str(part.count), f"{x1 - x0:.1f} x {y1 - y0:.1f}", part.material,
                         "yes" if part.rotate else "no"])
    lines += _table(["part", "group", "copies", "size mm", "material", "may turn"], rows) + [""]
    lines += ["## Sheets", "", f"Machine: bed {m.bed}, profile {prof.name}, kerf {m.kerf:g} mm"
              + (f", perforated scores {m.perforation[0]:g}/{m.perforation[1]:g} mm (cut/bridge)" if m.perforation
                 else "") + f", margin {m.margin:g} mm, gap {m.gap:g} mm. Lay every sheet printed side up.", ""]
    rows = []
    for s in build.sheets:
        names: dict[str, int] = {}
        for a in s.layout.on_sheet(s.index):
            names[a.part] = names.get(a.part, 0) + 1
        rows.append([f"{s.material} {s.index + 1}/{s.count}", ", ".join(f"{k} x{v}" for k, v in names.items()),
                     f"{100 * s.use:.1f} %", " ".join(s.files.get(f, "") for f in ("svg", "dxf")).strip() or "-"])
    lines += _table(["sheet", "parts", "use", "files"], rows) + [""]
    lines += ["## Machine operations, in file order", ""]
    rows = []
    for i, op in enumerate([o for o in CUT_ORDER if prof.has(o)], 1):
        paths = [q for s in build.sheets for q in s.drawing.paths if q.op is op]
        texts = sum(1 for s in build.sheets for t in s.drawing.texts if t.op is op)
        length = sum(_polyline_length(q.points, q.closed) for q in paths)
        style = prof.styles[op]
        count = f"{len(paths)}" + (f" + {texts} texts" if texts else "")
        rows.append([str(i), op.value.upper(), style.colour, OPERATION_TEXT[op], count, f"{length:.0f}"])
    lines += _table(["order", "layer", "colour", "operation", "paths", "length mm"], rows) + [""]
    lines += ["Test score power on a scrap of the same material first: a score must fold cleanly without "
              "cutting through.", "", "## Folding", ""]
    for g in build.groups:
        if g.kind == "spring":
            lines += _folding(g)
        else:
            lines += [f"### {g.name} x {g.count}", "", f"- {g.kind}: see its own assembly notes.", ""]
    return "\n".join(lines) + "\n"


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
