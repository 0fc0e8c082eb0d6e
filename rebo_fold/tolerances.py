"""One place for every numeric tolerance in the toolkit (lengths in mm)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Tolerances:
    merge: float = 1e-9            # vertices closer than this (mm) are one vertex
    precision: int = 6             # decimals written to files (1e-6 mm)
    isometry: float = 1e-9         # relative edge-length error of an exact fold
    planarity: float = 1e-9        # out-of-plane distance / face size
    bound: float = 1e-9            # slack when a value may sit exactly on the bound it was computed to meet
    tiny: float = 1e-12            # floor that keeps a division (or a ratio) away from zero
    collinear: float = 1e-9        # |cross| / (|a| |b|) below this: a point on a straight run
    bulge: float = 1e-12           # |bulge| below this: a straight segment, not an arc
    bulge_precision: int = 12      # decimals of a bulge written to files
    flatten: float = 0.01          # mm: largest gap between an arc and the polyline drawn for it (pictures)


TOL = Tolerances()
