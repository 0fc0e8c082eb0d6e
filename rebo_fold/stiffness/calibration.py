"""User calibrations: measured K per cone angle for one's own sheet, fitted like the paper.

A calibration is a small table of (beta_deg, K N/m) measured on springs of one
geometry and one sheet.  It is fitted by least squares to K = m*beta + c, the
same form as the paper's law, with R^2 reported, and becomes a
``LinearBetaLaw`` whose domain is centred on that geometry and limited to the
measured beta range.

Files (units: degrees, N/m, mm):

CSV -- a header ``beta_deg,stiffness_N_per_m`` and one row per spring;
``# key = value`` comment lines give the geometry and material, e.g.
``# thickness = 0.25`` or ``# material = 10 mil polypropylene``.

TOML -- ``material = "..."``, an optional ``[geometry]`` table and
``points = [[20, 300], [30, 420], ...]`` (or ``[[points]]`` tables with
``beta`` and ``stiffness``).

Geometry keys not given default to the paper's specimen.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SpecError
from .model import SPECIMEN, Domain, LinearBetaLaw, bands_around

MIN_POINTS = 3        # two points always give R^2 = 1: no evidence of a linear law
GEOMETRY_KEYS = tuple(SPECIMEN)
MAX_BYTES = 1024 * 1024      # as every TOML the toolkit reads (tomlfile)
MAX_STIFFNESS = 1e7          # N/m: no REBO spring comes near it (the paper's are hundreds)


def fit_calibration(points: Iterable[tuple[float, float]], *, geometry: Mapping[str, float] | None = None,
                    material: str = "user sheet", name: str = "calibration",
                    source: str = "user measurements") -> LinearBetaLaw:
    """Least-squares K = m*beta + c through measured (beta_deg, K N/m) points."""
    pts = np.asarray([(float(b), float(k)) for b, k in points], dtype=float).reshape(-1, 2)
    if len(pts) < MIN_POINTS:
        raise SpecError("calibration", f"has {len(pts)} point(s); a fit needs >= {MIN_POINTS}",
                        "three or more springs at different cone angles")
    if not np.all(np.isfinite(pts)):
        raise SpecError("calibration", "contains a non-finite value", "numbers only")
    beta, k = pts[:, 0], pts[:, 1]
    if not np.all((beta > 0) & (beta < 90)):
        raise SpecError("calibration", "cone angles must lie in (0, 90) deg", "beta_deg = 30")
    if not np.all((k > 0) & (k <= MAX_STIFFNESS)):
        raise SpecError("calibration", f"stiffness values must be > 0 and <= {MAX_STIFFNESS:g} N/m",
                        "stiffness_N_per_m = 400")
    if len(np.unique(beta)) < 2:
        raise SpecError("calibration", "all points share one cone angle; the slope is undefined",
                        "springs at two or more cone angles")
    slope, intercept = np.polyfit(beta, k, 1)
    resid = k - (slope * beta + intercept)
    ss_tot = float(np.sum((k - k.mean()) ** 2))
    r2 = 1.0 - float(np.sum(resid ** 2)) / ss_tot if ss_tot > 0 else 1.0
    if slope <= 0:
        raise SpecError("calibration", f"fits a slope of {slope:.3g} N/m/deg; stiffness must rise with the "
                        "cone angle for a design to be solvable", "check the measured values")
    ref = dict(SPECIMEN)
    for key, value in (geometry or {}).items():
        if key not in GEOMETRY_KEYS:
            raise SpecError(f"calibration.{key}", "unknown geometry key", "one of " + ", ".join(GEOMETRY_KEYS))
        ref[key] = float(value)
    domain = Domain(bands_around(ref), (float(beta.min()), float(beta.max())), material)
    return LinearBetaLaw(name=name, slope=float(slope), intercept=float(intercept), r_squared=r2,
                         domain=domain, source=source,
                         points=tuple((float(b), float(v)) for b, v in pts))


def _parse_csv(text: str) -> tuple[list[tuple[float, float]], dict[str, Any]]:
    meta: dict[str, Any] = {}
    rows = []
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            body = stripped.lstrip("#").strip()
            if "=" in body:
                key, value = (s.strip() for s in body.split("=", 1))
                meta[key] = value
            continue
        if stripped:
            rows.append(line)
    try:
        table = list(csv.reader(io.StringIO("\n".join(rows))))
    except csv.Error as exc:                  # a cell past the csv module's field limit, a NUL byte
        raise SpecError("calibration", f"is not a CSV the toolkit reads ({exc})",
                        "beta_deg,stiffness_N_per_m") from None
    points = []
    for i, row in enumerate(table):
        if len(row) < 2:
            raise SpecError("calibration", f"row {i + 1} has {len(row)} column(s)", "beta_deg,stiffness_N_per_m")
        try:
            points.append((float(row[0]), float(row[1])))
        except ValueError:
            if i == 0:
                continue          # the header
            raise SpecError("calibration", f"row {i + 1} is not numeric: {','.join(row)}", "30,420") from None
    return points, meta


def _parse_toml(data: dict[str, Any]) -> tuple[list[tuple[float, float]], dict[str, Any]]:
    from ..tomlfile import table

    geometry = dict(table(data.get("geometry", {}), "calibration.geometry", "[geometry] with base_side = 20"))
    # `points = ...` written after the [geometry] header lands inside that table in TOML: accept it there too
    raw = data["points"] if "points" in data else geometry.pop("points", [])
    if not isinstance(raw, list):
        raise SpecError("calibration.points", "must be an array of [beta, stiffness] pairs",
                        "points = [[20, 300], [30, 420], [40, 580]]")
    points = []
    for p in raw:
        pair = ((p.get("beta", p.get("beta_deg")), p.get("stiffness", p.get("stiffness_N_per_m")))
                if isinstance(p, dict) else tuple(p) if isinstance(p, (list, tuple)) else ())
        if len(pair) != 2 or not all(isinstance(v, (int, float)) for v in pair):
            raise SpecError("calibration.points", f"entry {p!r} needs a beta and a stiffness",
                            "points = [[20, 300], [30, 420], [40, 580]]")
        points.append(pair)
    meta = {k: v for k, v in data.items() if k not in ("points", "geometry")}
    meta.update(geometry)
    return points, meta


def load_calibration(path: str | Path) -> LinearBetaLaw:
    """A calibration from a .csv or .toml file (see module doc)."""
    from ..tomlfile import read_toml

    path = Path(path)
    if path.suffix.lower() == ".toml":
        points, meta = _parse_toml(read_toml(path, "--calibration", "a .csv or .toml file"))
    else:
        if not path.is_file():
            raise SpecError("--calibration", f"file {path} not found", "a .csv or .toml file")
        if path.stat().st_size > MAX_BYTES:
            raise SpecError("--calibration", f"{path} is over {MAX_BYTES // 1024} KiB; a calibration is a few "
                            "measured springs", "a .csv of beta_deg,stiffness_N_per_m rows")
        try:
            points, meta = _parse_csv(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError:
            raise SpecError("--calibration", f"{path} is not UTF-8 text", "a .csv or .toml file") from None
    material = str(meta.pop("material", "user sheet"))
    name = str(meta.pop("name", f"calibration {path.name}"))
    geometry = {}
    for key, value in meta.items():
        try:
            geometry[key] = float(value)
        except (TypeError, ValueError):
            raise SpecError(f"calibration.{key}", f"= {value!r} is not a number", f"{key} = 1") from None
        if not math.isfinite(geometry[key]):
            raise SpecError(f"calibration.{key}", f"= {value!r} is not a finite number", f"{key} = 1")
    return fit_calibration(points, geometry=geometry, material=material, name=name, source=str(path))
