"""Arcs written as bulges, the DXF LWPOLYLINE convention every 2D writer shares.

A bulge ``b`` on the segment from ``p`` to ``q`` bends it into a circular arc
of sweep ``4 atan(b)``: positive turns counter-clockwise (y up), ``|b| = 1``
is a half circle, ``b = 0`` a straight line.  A proper motion (a shift, or a
turn such as the sheet's 90 degrees) keeps every bulge as it is; a mirror
flips its sign.  Units: mm, radians.
"""

from __future__ import annotations

import math

import numpy as np

from ..tolerances import TOL


def is_straight(bulge: float) -> bool:
    return abs(bulge) < TOL.bulge


def sweep(bulge: float) -> float:
    """Signed angle the arc turns through (radians, counter-clockwise positive)."""
    return 4.0 * math.atan(bulge)


def radius(p: np.ndarray, q: np.ndarray, bulge: float) -> float:
    chord = math.dist(p, q)
    return chord * (1.0 + bulge * bulge) / (4.0 * abs(bulge))


def centre(p: np.ndarray, q: np.ndarray, bulge: float) -> np.ndarray:
    """Centre of the arc: from the chord's midpoint along its left normal by c (1 - b^2) / (4 b)."""
    d = np.asarray(q, float) - np.asarray(p, float)
    left = np.array([-d[1], d[0]])
    return (np.asarray(p, float) + np.asarray(q, float)) / 2.0 + left * (1.0 - bulge * bulge) / (4.0 * bulge)


def length(p: np.ndarray, q: np.ndarray, bulge: float) -> float:
    if is_straight(bulge):
        return math.dist(p, q)
    return radius(p, q, bulge) * abs(sweep(bulge))


def segment_area(p: np.ndarray, q: np.ndarray, bulge: float) -> float:
    """Signed area between the chord and the arc: add it to the shoelace area of a ring
    traversed p -> q (a counter-clockwise ring grows where its arcs turn counter-clockwise)."""
    if is_straight(bulge):
        return 0.0
    r, theta = radius(p, q, bulge), sweep(bulge)
    return 0.5 * r * r * (theta - math.sin(theta))


def _angles(p: np.ndarray, q: np.ndarray, bulge: float) -> tuple[np.ndarray, float, float, float]:
    c = centre(p, q, bulge)
    start = math.atan2(p[1] - c[1], p[0] - c[0])
    return c, radius(p, q, bulge), start, sweep(bulge)


def sample(p: np.ndarray, q: np.ndarray, bulge: float, tolerance: float = TOL.flatten) -> np.ndarray:
    """Points along the arc from p (excluded) to q (included), no farther than ``tolerance``
    from it; just ``q`` for a straight segment."""
    q = np.asarray(q, float)
    if is_straight(bulge):
        return q[None, :]
    c, r, start, theta = _angles(p, q, bulge)
    n = steps(r, abs(theta), tolerance)
    t = start + theta * np.arange(1, n) / n
    return np.vstack([c + r * np.column_stack([np.cos(t), np.sin(t)]), q[None, :]])


def steps(r: float, angle: float, tolerance: float) -> int:
    """Chords needed so that none strays more than ``tolerance`` from an arc of ``angle``."""
    if tolerance >= r:
        return max(1, math.ceil(angle / (math.pi / 2)))
    return max(1, math.ceil(angle / (2.0 * math.acos(1.0 - tolerance / r))))


def bounds(p: np.ndarray, q: np.ndarray, bulge: float) -> tuple[np.ndarray, np.ndarray]:
    """Lower-left and upper-right corner of the arc's bounding box (endpoints and the
    axis-extreme points the arc passes)."""
    pts = [np.asarray(p, float), np.asarray(q, float)]
    if not is_straight(bulge):
        c, r, start, theta = _angles(p, q, bulge)
        lo, hi = sorted((start, start + theta))
        k = math.ceil(lo / (math.pi / 2))
        while k * math.pi / 2 <= hi:
            a = k * math.pi / 2
            pts.append(c + r * np.array([math.cos(a), math.sin(a)]))
            k += 1
    arr = np.vstack(pts)
    return arr.min(axis=0), arr.max(axis=0)


def svg_flags(bulge: float) -> tuple[int, int]:
    """SVG arc flags (large-arc, sweep) of a bulged segment.  SVG's y axis points down,
    so an arc that turns counter-clockwise on the sheet has sweep flag 0."""
    return int(abs(bulge) > 1.0), int(bulge < 0)


def circle_points(c: tuple[float, float], r: float, tolerance: float = TOL.flatten) -> np.ndarray:
    """A closed polyline round a circle (first point repeated at the end), for pictures."""
    n = max(8, steps(r, 2.0 * math.pi, tolerance))
    t = 2.0 * math.pi * np.arange(n + 1) / n
    return np.asarray(c, float) + r * np.column_stack([np.cos(t), np.sin(t)])
