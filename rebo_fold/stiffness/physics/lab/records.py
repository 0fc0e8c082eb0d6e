"""A lab's force-stroke records: CSV exports read, their units and columns found, cleaned to a record."""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ....errors import SpecError

MAX_BYTES = 64 * 2 ** 20          # a test export of a few hundred thousand rows
CONTACT_SHARE = 0.01              # contact: the force first above 1 % of its maximum
RECORD_POINTS = 300               # stroke bins of the cleaned record
MIN_SPREAD = 1.5                  # largest / smallest K_b needed to tell the modulus from the ends
FITS = ("modulus", "ends", "yield")
YIELDS = (10.0, 20.0, 30.0, 40.0)     # deg: the crease yield rotations searched (calibration v2 chose 20)
LENGTH_UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "inch": 25.4, "um": 1e-3, "µm": 1e-3}
FORCE_UNITS = {"n": 1.0, "kn": 1000.0, "mn": 1e-3, "lbf": 4.4482216152605, "kgf": 9.80665}
STROKE_NAMES = ("extension", "displacement", "position", "stroke", "deflection")
FORCE_NAMES = ("load", "force")


@dataclass(frozen=True)
class Curve:
    """A cleaned compression record: strokes mm from contact, forces N."""

    strokes: np.ndarray
    forces: np.ndarray
    format: str
    rows: int                     # data rows read


def _unit(text: str, table: dict[str, float]) -> float | None:
    m = re.search(r"[\(\[]\s*([^\)\]]+?)\s*[\)\]]", text)
    if m:
        return table.get(m.group(1).strip().lower())
    words = [w for w in re.split(r"[\s_/,;:]+", text.strip().lower()) if w]     # "Load N", "stroke_mm"
    return table.get(words[-1]) if words else None


def _number(cell: str) -> float | None:
    try:
        value = float(cell.strip().strip('"'))
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def read_curve(path: str | Path) -> Curve:
    """The cleaned record of one test file (see module doc for the formats)."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise SpecError("data", f"file {path} not found", "a CSV of stroke mm, force N") from None
    if not path.is_file() or size > MAX_BYTES:
        raise SpecError("data", f"{path} is not a regular file of at most {MAX_BYTES} bytes", "a CSV export")
    text = path.read_bytes().decode("utf-8-sig", errors="replace")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    try:
        dialect = csv.Sniffer().sniff("\n".join(lines[:20]), delimiters=",;\t")
        delimiter = dialect.delimiter
    except csv.Error:
        delimiter = ","
    rows = list(csv.reader(io.StringIO("\n".join(lines)), delimiter=delimiter))
    head: list[list[str]] = []
    data: list[list[float | None]] = []
    for row in rows:
        values = [_number(c) for c in row]
        if values and sum(v is not None for v in values) >= 2:
            data.append(values)
        elif not data:
            head.append(row)
    if len(data) < 8:
        raise SpecError("data", f"{path} has {len(data)} rows of numbers; a test needs many more",
                        "a CSV of stroke mm, force N, one row per sample")
    names = [c.strip().strip('"').lower() for c in head[0]] if head else []
    units = [c.strip().strip('"') for c in head[1]] if len(head) > 1 else [""] * len(names)
    found_s = next((i for i, n in enumerate(names) if any(k in n for k in STROKE_NAMES)), None)
    found_f = next((i for i, n in enumerate(names) if any(k in n for k in FORCE_NAMES)), None)
    if found_s is not None and found_f is not None:
        i_s, i_f = found_s, found_f
        k_s = _unit(units[i_s] if i_s < len(units) and units[i_s] else names[i_s], LENGTH_UNITS)
        k_f = _unit(units[i_f] if i_f < len(units) and units[i_f] else names[i_f], FORCE_UNITS)
        if (k_s is None or k_f is None) and len(names) == 2 and len(data[0]) == 2:
            k_s, k_f = k_s or 1.0, k_f or 1.0          # a plain file's header without units: mm and N
        if k_s is None or k_f is None:
            which = "stroke" if k_s is None else "force"
            raise SpecError("data", f"{path}: the {which} column's unit is not one of "
                            f"{', '.join(LENGTH_UNITS if k_s is None else FORCE_UNITS)}",
                            "a units row such as (mm),(N) or names such as Load (N)")
        fmt = (f"testing-machine CSV (columns '{head[0][i_s].strip()}', '{head[0][i_f].strip()}')"
               if len(names) > 2 or len(head) > 1 else "plain CSV (stroke mm, force N)")
    elif len(data[0]) == 2 and len(names) in (0, 2):
        i_s, i_f, k_s, k_f, fmt = 0, 1, 1.0, 1.0, "plain CSV (stroke mm, force N)"
    else:
        raise SpecError("data", f"{path}: no stroke and force columns found",
                        "two columns stroke mm, force N, or a header naming Extension and Load")
    pairs = [(r[i_s], r[i_f]) for r in data if len(r) > max(i_s, i_f)]
    arr = np.array([(s, f) for s, f in pairs if s is not None and f is not None], dtype=float)
    if len(arr) < 8:
        raise SpecError("data", f"{path} has fewer than 8 complete stroke/force rows", "a full test record")
    stroke, force = arr[:, 0] * k_s, arr[:, 1] * k_f
    return Curve(*clean(stroke, force, str(path)), format=fmt, rows=len(arr))


def clean(stroke: np.ndarray, force: np.ndarray, name: str = "curve") -> tuple[np.ndarray, np.ndarray]:
    """Loading part from contact, zeroed, in at most ``RECORD_POINTS`` stroke bins (see module doc)."""
    if abs(stroke.min()) > abs(stroke.max()):        # compression recorded as negative extension
        stroke = -stroke
    if abs(force.min()) > abs(force.max()):
        force = -force
    end = int(np.argmax(stroke))
    stroke, force = stroke[: end + 1], force[: end + 1]
    top = float(force.max()) if len(force) else 0.0
    if not top > 0:
        raise SpecError("data", f"{name}: the force never rises", "a compression record")
    start = int(np.flatnonzero(force > CONTACT_SHARE * top)[0])
    start = max(start - 1, 0)
    s = stroke[start:] - stroke[start]
    f = force[start:] - force[start]
    s = np.maximum.accumulate(s)                     # the crosshead never goes back within the loading part
    if not s[-1] > 0:
        raise SpecError("data", f"{name}: the stroke does not advance after contact", "a compression record")
    edges = np.linspace(0.0, s[-1], min(RECORD_POINTS, len(s)) + 1)
    which = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, len(edges) - 2)
    counts = np.bincount(which, minlength=len(edges) - 1)
    keep = counts > 0
    mean_s = np.bincount(which, weights=s, minlength=len(edges) - 1)[keep] / counts[keep]
    mean_f = np.bincount(which, weights=f, minlength=len(edges) - 1)[keep] / counts[keep]
    mean_s[0], mean_f[0] = 0.0, 0.0                  # the record starts at contact
    order = np.concatenate([[True], np.diff(mean_s) > 0])
    return mean_s[order], mean_f[order]


@dataclass(frozen=True)
class LabTest:
    """One specimen: its file, spec, cleaned record and K by the virtual test's rule."""

    path: Path
    spec: Any
    curve: Curve
    stiffness: float              # N/m, hookean_fit of the record
    hookean_fraction: float


def load_tests(specimens: list[tuple[Path, Any]]) -> list[LabTest]:
    """Each (test file, its ReboSpec) read, cleaned and fitted by the virtual test's rule."""
    from .protocol import hookean_fit, travel

    tests = []
    for path, spec in specimens:
        path = Path(path)
        curve = read_curve(path)
        fit = hookean_fit(curve.strokes, curve.forces, travel(spec))
        tests.append(LabTest(path=path, spec=spec, curve=curve, stiffness=fit.slope,
                             hookean_fraction=fit.fraction))
    return tests
