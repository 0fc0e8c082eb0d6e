"""From a crease pattern to a 2D drawing: the one model SVG, DXF and PNG render.

The drawing is in sheet millimetres with y up, the sheet's lower-left corner
at the origin.  It holds polylines tagged with an operation (cut, mountain,
valley, glue, label) and texts; perforation, kerf and collinear merging are
applied here, so every format gets the same geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecError
from ..pattern.layout import PRINTED_SIDE_NOTE, CreasePattern
from .layers import CUT_ORDER, Operation, Profile, profile as get_profile


@dataclass(frozen=True)
class DrawOptions:
    """Fabrication options for 2D output (mm)."""

    margin: float = 5.0                              # blank border around the pattern
    kerf: float = 0.0                                # laser kerf; cuts are offset by kerf / 2
    perforation: tuple[float, float] | None = None   # (cut length, bridge length) for score lines
    label: bool = True                               # spec label on the label layer, below the pattern
    glue_marks: bool = True                          # outline of the glue area on the tab
    label_height: float = 3.0                        # text height of the label

    def __post_init__(self) -> None:
        for name in ("margin", "kerf", "label_height"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise SpecError(name, f"= {v!r} must be a finite number >= 0 mm", f"{name} = 0")
        if self.kerf > 1.0:
            raise SpecError("kerf", f"= {self.kerf:g} mm is more than 1 mm; a laser kerf is about 0.1-0.3 mm",
                            "kerf = 0.15")
        if self.perforation is not None:
            cut, bridge = self.perforation
            if not (math.isfinite(cut) and math.isfinite(bridge) and cut > 0 and bridge > 0):
                raise SpecError("perforation", f"= {cut:g}/{bridge:g} mm needs positive cut and bridge lengths",
                                "perforation = 2/1")


@dataclass
class Path2D:
    op: Operation
    points: np.ndarray          # (k, 2) sheet mm
    closed: bool = False
    fold_angle: float = 0.0     # degrees, valley positive (creases only)
    role: str = "crease"        # crease, outline, inner, glue


@dataclass
class Text:
    op: Operation
    x: float
    y: float
    height: float
    text: str


@dataclass
class Drawing:
    width: float
    height: float
    paths: list[Path2D]
    texts: list[Text]
    title: str
    description: str
    metadata: dict[str, Any] = field(default_factory=dict)

    def ordered(self) -> list[Path2D]:
        """Paths in cut order: label, scores, glue marks, inner cuts, outline last."""
        rank = {op: i for i, op in enumerate(CUT_ORDER)}
        return sorted(self.paths, key=lambda p: (rank[p.op], p.role == "outline"))


def chain_edges(edges: np.ndarray, coords: np.ndarray) -> list[np.ndarray]:
    """Join edges of one operation into polylines through vertices where exactly
    two of them meet, so a cutter traces each chain in one pass; points in the
    middle of a straight run are dropped."""
    incident: dict[int, list[int]] = {}
    for i, (a, b) in enumerate(edges.tolist()):
        incident.setdefault(a, []).append(i)
        incident.setdefault(b, []).append(i)
    seen = np.zeros(len(edges), dtype=bool)
    out = []
    for start in range(len(edges)):
        if seen[start]:
            continue
        seen[start] = True
        halves = []
        for v in edges[start].tolist():          # walk away from the edge in both directions
            e, cur, walk = start, v, [v]
            while len(incident[cur]) == 2:
                nxt = incident[cur][0] if incident[cur][1] == e else incident[cur][1]
                if seen[nxt]:
                    break
                seen[nxt] = True
                a, b = edges[nxt].tolist()
                e, cur = nxt, (b if a == cur else a)
                walk.append(cur)
            halves.append(walk)
        chain = halves[0][::-1] + halves[1]
        out.append(_drop_straight(coords[chain]))
    return out


def _bends(prev: np.ndarray, points: np.ndarray, nxt: np.ndarray) -> np.ndarray:
    """True where the path turns at ``points`` (not on a straight run from prev to nxt)."""
    a, b = points - prev, nxt - points
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    scale = np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1)
    return np.abs(cross) > 1e-9 * np.maximum(scale, 1e-30)


def _drop_straight(points: np.ndarray) -> np.ndarray:
    """Remove interior points of an open polyline that lie on a straight run."""
    if len(points) < 3:
        return points
    keep = np.concatenate([[True], _bends(points[:-2], points[1:-1], points[2:]), [True]])
    return points[keep]


def perforate(segment: np.ndarray, cut: float, bridge: float) -> list[np.ndarray]:
    """Split one straight segment into real cut dashes, centred, with bridges between."""
    p, q = segment[0], segment[-1]
    length = float(np.linalg.norm(q - p))
    if length <= 0:
        return []
    k = max(1, int((length + bridge) // (cut + bridge)))
    dash = min(cut, length * cut / (cut + bridge)) if k == 1 else cut
    used = k * dash + (k - 1) * bridge
    start = (length - used) / 2.0
    d = (q - p) / length
    return [np.stack([p + d * (start + i * (dash + bridge)), p + d * (start + i * (dash + bridge) + dash)])
            for i in range(k)]


def _simplify_loop(points: np.ndarray) -> np.ndarray:
    """Drop vertices of a closed loop that lie on the straight line through their neighbours."""
    return points[_bends(np.roll(points, 1, axis=0), points, np.roll(points, -1, axis=0))]


def _offset_loop(points: np.ndarray, distance: float) -> np.ndarray:
    """Offset a closed CCW loop outward by ``distance`` (mitred corners), via shapely."""
    if distance == 0:
        return points
    from shapely.geometry import Polygon

    poly = Polygon(points).buffer(distance, join_style="mitre", mitre_limit=10.0)
    ring = np.asarray(poly.exterior.coords)[:-1]
    return _simplify_loop(ring)


CHAR_WIDTH = 0.6   # average glyph advance / text height, for fitting the label


def spec_label(pat: CreasePattern) -> str:
    s = pat.spec
    return (f"REBO n={s.n_sides} L={s.n_layers} dz={s.layer_height:g} beta={s.cone_angle:g} "
            f"a={s.base_side:g} b={s.tuck:g} {s.theta_rule.value} | printed side out | mm")


def build_drawing(pat: CreasePattern, profile: str | Profile = "laser",
                  options: DrawOptions | None = None) -> Drawing:
    """Lay out a crease pattern as a drawing for one profile."""
    prof = get_profile(profile) if isinstance(profile, str) else profile
    opt = options or DrawOptions()
    coords = pat.vertices_coords
    lo = coords.min(axis=0)
    label_on = opt.label and prof.has(Operation.LABEL)
    band = 2.0 * opt.label_height if label_on else 0.0
    shift = np.array([opt.margin, opt.margin + band]) - lo
    xy = coords + shift
    paths: list[Path2D] = []

    creases = ~pat.mask("outline")
    assignment = pat.edges_assignment
    for op, letter in ((Operation.MOUNTAIN, "M"), (Operation.VALLEY, "V")):
        sel = creases & (assignment == letter)
        angles = np.round(pat.edges_foldAngle[sel], 6)
        edges = pat.edges_vertices[sel]
        for angle in np.unique(angles):
            group = edges[angles == angle]
            segs = chain_edges(group, xy) if prof.merge_collinear else [xy[e] for e in group]
            if opt.perforation:
                segs = [d for s in segs for a, b in zip(s[:-1], s[1:])
                        for d in perforate(np.stack([a, b]), *opt.perforation)]
            paths.extend(Path2D(op, s, fold_angle=float(angle)) for s in segs)

    loop = xy[pat.outline()]
    if prof.merge_collinear:
        loop = _simplify_loop(loop)
    paths.append(Path2D(Operation.CUT, _offset_loop(loop, opt.kerf / 2.0), closed=True, role="outline"))

    if opt.glue_marks and prof.has(Operation.GLUE):
        tab = pat.mask("tab_hinge")
        x0 = float(xy[pat.edges_vertices[tab]][:, :, 0].min())
        own = xy[pat.vertices_rows >= 0, 1]          # the REBO's rows, not extensions such as mount tabs
        x1, y0, y1 = x0 + pat.spec.glue_tab, float(own.min()), float(own.max())
        inset = min(0.5, pat.spec.glue_tab / 4.0)
        rect = np.array([[x0 + inset, y0 + inset], [x1 - inset, y0 + inset],
                         [x1 - inset, y1 - inset], [x0 + inset, y1 - inset]])
        paths.append(Path2D(Operation.GLUE, rect, closed=True, role="glue"))

    texts = []
    size = coords.max(axis=0) - lo
    if label_on:
        text = spec_label(pat)
        height = min(opt.label_height, float(size[0]) / (CHAR_WIDTH * len(text)))
        texts.append(Text(Operation.LABEL, opt.margin, opt.margin + 0.4 * opt.label_height, height, text))
    return Drawing(
        width=float(size[0] + 2 * opt.margin), height=float(size[1] + 2 * opt.margin + band),
        paths=paths, texts=texts,
        title=f"REBO crease pattern ({prof.name} profile)",
        description=f"{pat.spec.describe()}. Units: mm (1 user unit = {prof.user_unit:g} mm). "
                    f"{PRINTED_SIDE_NOTE}. Profile: {prof.description}.",
        metadata={"spec": pat.spec.to_dict(), "profile": prof.name, "printed_side": pat.printed_side},
    )
