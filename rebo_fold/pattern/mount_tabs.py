"""Mounting tabs: rectangular flaps at the spring's ends that pass through plate slots.

The paper secures each REBO to the robot's plates "using tabs".  This
extension splits the bottom and top outline edge of chosen panels and hangs
a rectangular tab from the middle of the panel's polygon side (the part of
the panel edge between its two corners, never the fin ply).  At the rest
state the tab hangs from that edge straight along the tube axis, away from
the spring (down at the bottom end, up at the top end), so it passes
through a slot in the plate lying against the spring's end; the tendon runs
along the axis inside the tube.

The result is a new ``CreasePattern`` (``dataclasses.replace``): the REBO's
vertices keep their indices and labels; the tab corners are appended with
row label -1 and their rest positions in ``extra_rest``; the hinge between
panel and tab is class ``mount_hinge`` and its fold angle, like every other,
is computed from the rest state (its size is 90 deg - beta).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..tolerances import TOL
from ..validate import number, whole
from .layout import CLASSES, CreasePattern

ENDS = ("bottom", "top")


MIN_TAB = 1.0        # mm


@dataclass(frozen=True)
class MountTabs:
    """Where the tabs go: ``count`` panels per end, every ``n / count``-th one
    starting at ``first_panel``; each tab ``width`` along the panel's side and
    ``length`` along the axis (mm)."""

    count: int = 3
    width: float = 10.0
    length: float = 8.0
    first_panel: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "count", whole(self.count, "tabs.count", 1, 64, example=3))
        for name in ("width", "length"):
            # narrower or shorter than a millimetre a tab neither goes through a slot nor holds
            value = number(getattr(self, name), f"tabs.{name}", MIN_TAB, 1000.0, unit="mm",
                           example=getattr(MountTabs, name))
            object.__setattr__(self, name, value)
        if isinstance(self.first_panel, bool) or not isinstance(self.first_panel, int) or self.first_panel < 0:
            raise SpecError("tabs.first_panel", f"= {self.first_panel!r} must be a panel number >= 0",
                            "tabs.first_panel = 0")

    def check(self, pat: CreasePattern) -> None:
        """Refuse tabs that do not fit this pattern's panels."""
        spec = pat.spec
        n = spec.n_sides
        if self.count > n:
            raise SpecError("tabs.count", f"= {self.count} exceeds the {n} panels of each end",
                            f"tabs.count <= {n}")
        # the split points must stay clear of the corners: the side minus a margin
        limit = spec.base_side - 2.0 * spec.thickness
        if self.width > limit:
            raise SpecError("tabs.width", f"= {self.width:g} mm is wider than the panel's end edge "
                            f"({spec.base_side:g} mm side less {2 * spec.thickness:g} mm at the corners)",
                            f"tabs.width <= {math.floor(limit * 100) / 100:g}")
        if self.length < spec.thickness:
            raise SpecError("tabs.length", f"= {self.length:g} mm is shorter than the sheet thickness",
                            f"tabs.length >= {spec.thickness:g}")

    def panels(self, n_sides: int) -> list[int]:
        """Panel numbers carrying a tab, spread evenly round the tube."""
        step = n_sides / self.count          # half-up rounding: round() would bunch them (banker's rounding)
        return sorted({(self.first_panel + math.floor(i * step + 0.5)) % n_sides for i in range(self.count)})


def _end_row(pat: CreasePattern, end: str) -> int:
    return 0 if end == "bottom" else 2 * pat.spec.n_layers


def side_interval(pat: CreasePattern, panel: int) -> tuple[float, float]:
    """Flat x-range of panel ``panel``'s polygon side (between its two corners)."""
    geo = pat.spec.geometry
    x0 = float(pat.vertices_coords[:, 0][pat.vertices_rows == 0].min())   # fin fold of corner 0
    start = x0 + panel * geo.column_width + geo.fin                          # corner k
    return start, start + geo.base_side


def _edge_under(pat: CreasePattern, edges: np.ndarray, row: int, lo: float, hi: float) -> int:
    """Index of the outline edge on ``row`` whose x-span contains [lo, hi]."""
    outline = CLASSES.index("outline")
    rows, x = pat.vertices_rows, pat.vertices_coords[:, 0]
    n_v = len(rows)
    for i, (a, b) in enumerate(edges.tolist()):
        # edges already split by another tab hold appended vertices: skip them
        if a >= n_v or b >= n_v or pat.edges_class[i] != outline or rows[a] != row or rows[b] != row:
            continue
        if min(x[a], x[b]) <= lo + TOL.merge and max(x[a], x[b]) >= hi - TOL.merge:
            return i
    raise RuntimeError(f"no outline edge on row {row} spans [{lo}, {hi}]")


def _insert(loop: tuple[int, ...], a: int, b: int, inner: list[int]) -> tuple[int, ...]:
    """Insert ``inner`` (ordered from a to b) into the face loop between a and b,
    and rotate the loop to start two vertices after the split edge, so a fan
    triangulation from the first vertex has no zero-area triangles."""
    m = len(loop)
    for i in range(m):
        u, v = loop[i], loop[(i + 1) % m]
        if (u, v) == (a, b) or (u, v) == (b, a):
            mids = inner if u == a else inner[::-1]
            new = list(loop[: i + 1]) + mids + list(loop[i + 1:])
            start = (i + 1 + len(mids) + 1) % len(new)
            return tuple(new[start:] + new[:start])
    raise RuntimeError(f"edge {a}-{b} is not on the face {loop}")


def add_mount_tabs(pattern: CreasePattern, count: int = 3, width: float = 10.0, length: float = 8.0,
                   first_panel: int = 0, tabs: MountTabs | None = None) -> CreasePattern:
    """A new pattern with mounting tabs on both ends of the chosen panels."""
    tabs = tabs or MountTabs(count=count, width=width, length=length, first_panel=first_panel)
    tabs.check(pattern)
    edges = pattern.edges_vertices.copy()
    classes = pattern.edges_class.copy()
    faces = list(pattern.faces_vertices)
    rest_old = pattern.rest_coords()
    extra = [] if pattern.extra_rest is None else [np.asarray(pattern.extra_rest)]
    n_v = len(pattern.vertices_coords)
    new_edges: list[tuple[int, int, int]] = []
    outline, hinge = CLASSES.index("outline"), CLASSES.index("mount_hinge")
    flat_new, rest_new = [], []

    def add_vertex(xy: np.ndarray, xyz: np.ndarray) -> int:
        flat_new.append(xy)
        rest_new.append(xyz)
        return n_v + len(flat_new) - 1

    def position(i: int) -> tuple[np.ndarray, np.ndarray]:
        if i < n_v:
            return pattern.vertices_coords[i], rest_old[i]
        return flat_new[i - n_v], rest_new[i - n_v]

    for end in ENDS:
        row = _end_row(pattern, end)
        away = -1.0 if end == "bottom" else 1.0     # off the sheet in y, off the spring in z
        for panel in tabs.panels(pattern.spec.n_sides):
            lo, hi = side_interval(pattern, panel)
            mid = 0.5 * (lo + hi)
            x0, x1 = mid - tabs.width / 2.0, mid + tabs.width / 2.0
            ei = _edge_under(pattern, edges, row, x0, x1)
            a, b = (int(v) for v in edges[ei])
            (fa, ra), (fb, rb) = position(a), position(b)
            if fa[0] > fb[0]:
                a, b, fa, fb, ra, rb = b, a, fb, fa, rb, ra
            span = fb[0] - fa[0]
            hinge_pts = []
            for x in (x0, x1):
                t = (x - fa[0]) / span           # the edge is straight in both states
                hinge_pts.append(add_vertex(fa + t * (fb - fa), ra + t * (rb - ra)))
            p0, p1 = hinge_pts
            (f0, r0), (f1, r1) = position(p0), position(p1)
            q0 = add_vertex(f0 + [0.0, away * tabs.length], r0 + [0.0, 0.0, away * tabs.length])
            q1 = add_vertex(f1 + [0.0, away * tabs.length], r1 + [0.0, 0.0, away * tabs.length])
            edges[ei] = (a, p0)                  # the panel edge keeps its outline pieces
            new_edges += [(p1, b, outline), (p0, p1, hinge), (p0, q0, outline), (q0, q1, outline),
                          (q1, p1, outline)]
            fi = next(i for i, f in enumerate(faces) if _has_edge(f, a, b))
            faces[fi] = _insert(faces[fi], a, b, [p0, p1])
            # counter-clockwise seen from +z (the tab lies below the bottom row, above the top one)
            faces.append((q0, q1, p1, p0) if end == "bottom" else (p0, p1, q1, q0))

    k = len(flat_new)
    new = dataclasses.replace(
        pattern,
        vertices_coords=np.vstack([pattern.vertices_coords, np.asarray(flat_new)]),
        vertices_rows=np.concatenate([pattern.vertices_rows, np.full(k, -1)]),
        vertices_slots=np.concatenate([pattern.vertices_slots, np.full(k, -1)]),
        edges_vertices=np.vstack([edges, np.asarray([e[:2] for e in new_edges])]),
        edges_class=np.concatenate([classes, np.asarray([e[2] for e in new_edges])]),
        faces_vertices=tuple(faces),
        extra_rest=np.vstack(extra + [np.asarray(rest_new)]),
    )                                     # the fold angles are derived anew, tabs included
    return new


def _has_edge(loop: tuple[int, ...], a: int, b: int) -> bool:
    m = len(loop)
    return any({loop[i], loop[(i + 1) % m]} == {a, b} for i in range(m))


@dataclass(frozen=True)
class TabHinge:
    """One tab's hinge at the rest state (mm, spring frame: z = axis)."""

    end: str                 # bottom or top
    panel: int
    centre: np.ndarray       # (3,) midpoint of the hinge line
    direction: np.ndarray    # (3,) unit vector along the hinge line
    width: float             # hinge length = tab width


def tab_hinges(pat: CreasePattern) -> list[TabHinge]:
    """Every mounting tab's hinge line in 3D: where the plate slots must be."""
    rest = pat.rest_coords()
    out = []
    n = pat.spec.n_sides
    hinges = pat.edges_vertices[pat.mask("mount_hinge")]
    length = pat.spec.geometry.rest_length
    for a, b in hinges.tolist():
        p, q = rest[a], rest[b]
        centre = 0.5 * (p + q)
        d = (q - p) / np.linalg.norm(q - p)
        end = "bottom" if centre[2] < 0.5 * length else "top"
        panel = round(math.degrees(math.atan2(centre[1], centre[0])) / (360.0 / n)) % n
        out.append(TabHinge(end, panel, centre, d, float(np.linalg.norm(q - p))))
    return out
