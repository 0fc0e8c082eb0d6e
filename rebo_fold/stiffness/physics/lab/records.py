"""A lab's force-stroke records: CSV exports read, their units and columns found, cleaned to a record.

What a testing machine's PC writes is read as it is: UTF-8 (with or without a byte-order mark) or UTF-16
(little or big endian, with its mark), commas, semicolons or tabs between cells, decimal commas where the
cells are split by semicolons or tabs (as a lab PC set to much of Europe's locale writes), a preamble of the
test's own lines (``Test Method: ...``) before the header, and a units row after it.  Every number is
finite and within the bounds a bench test has (``MAX_STROKE_MM``, ``MAX_FORCE_N``).
"""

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
# what a column's name contains (English, and the German, French and Spanish of testing software)
STROKE_NAMES = ("extension", "displacement", "position", "stroke", "deflection", "weg", "déplacement",
                "desplazamiento")
FORCE_NAMES = ("load", "force", "kraft", "fuerza")
MAX_STROKE_MM = 1e4               # 10 m: no bench-top test moves further
MAX_FORCE_N = 1e6                 # 1 MN: a REBO has gone solid long before
MIN_TRAVEL_MM = 1e-3              # a record's stroke after contact: below it there is no slope to fit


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


def _number(cell: str, decimal_comma: bool = False) -> float | None:
    """The cell's number if it is one (finite), else None: the one parser of a record's cells."""
    text = cell.strip().strip('"').strip()
    if decimal_comma and text.count(",") == 1 and "." not in text:
        text = text.replace(",", ".")
    if len(text) > 64:                        # no number is this long: a corrupt or hostile cell
        return None
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _text(path: Path, data: bytes) -> str:
    """The file's text: UTF-16 by its byte-order mark (or the NUL bytes every other byte has), else UTF-8."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        encoding = "utf-16"
    elif len(data) >= 4 and data[1:4:2] == b"\0\0" and data[0:4:2] != b"\0\0":
        encoding = "utf-16-le"
    elif len(data) >= 4 and data[0:4:2] == b"\0\0" and data[1:4:2] != b"\0\0":
        encoding = "utf-16-be"
    else:
        encoding = "utf-8-sig"
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as exc:
        raise SpecError("data", f"{path} is not {encoding.upper().replace('-SIG', '')} text ({exc.reason} at "
                        f"byte {exc.start})", "a CSV export in UTF-8 or UTF-16") from None
    if "\0" in text:
        raise SpecError("data", f"{path} holds NUL characters: it is not a text export",
                        "a CSV export in UTF-8 or UTF-16")
    return text


def _cells(path: Path, lines: list[str]) -> tuple[list[list[str]], str]:
    """The rows of cells and the delimiter: a semicolon or a tab where every one of the last lines (the data,
    not a preamble) has one, else a comma (so a decimal comma is never taken for a delimiter)."""
    sample = lines[-20:]
    delimiter = next((d for d in (";", "\t") if sample and all(d in ln for ln in sample)), ",")
    try:
        return list(csv.reader(io.StringIO("\n".join(lines)), delimiter=delimiter)), delimiter
    except csv.Error as exc:                   # a cell past the csv module's field limit, and the like
        raise SpecError("data", f"{path} is not a CSV the toolkit reads ({exc})",
                        "a CSV export of stroke and force") from None


def read_curve(path: str | Path) -> Curve:
    """The cleaned record of one test file (see module doc for the formats)."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise SpecError("data", f"file {path} not found", "a CSV of stroke mm, force N") from None
    if not path.is_file() or size > MAX_BYTES:
        raise SpecError("data", f"{path} is not a regular file of at most {MAX_BYTES} bytes", "a CSV export")
    text = _text(path, path.read_bytes())
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    rows, delimiter = _cells(path, lines)
    decimal_comma = delimiter != ","
    head: list[list[str]] = []
    data: list[list[float | None]] = []
    for row in rows:
        values = [_number(c, decimal_comma) for c in row]
        if values and sum(v is not None for v in values) >= 2:
            data.append(values)
        elif not data:
            head.append(row)
    if len(data) < 8:
        raise SpecError("data", f"{path} has {len(data)} rows of numbers; a test needs many more",
                        "a CSV of stroke mm, force N, one row per sample")

    def named(row: list[str]) -> list[str]:
        return [c.strip().strip('"').lower() for c in row]

    def has(names: list[str], keys: tuple[str, ...]) -> bool:
        return any(any(k in n for k in keys) for n in names)

    # the header is the last row before the data that names a stroke and a force (a preamble may come first);
    # a units row may follow it
    at = next((i for i in range(len(head) - 1, -1, -1)
               if has(named(head[i]), STROKE_NAMES) and has(named(head[i]), FORCE_NAMES)), 0)
    names = named(head[at]) if head else []
    units = [c.strip().strip('"') for c in head[at + 1]] if len(head) > at + 1 else [""] * len(names)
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
        fmt = (f"testing-machine CSV (columns '{head[at][i_s].strip()}', '{head[at][i_f].strip()}')"
               if len(names) > 2 or len(head) > at + 1 or at > 0 else "plain CSV (stroke mm, force N)")
    elif len(data[0]) == 2 and len(names) in (0, 2):
        i_s, i_f, k_s, k_f, fmt = 0, 1, 1.0, 1.0, "plain CSV (stroke mm, force N)"
    else:
        raise SpecError("data", f"{path}: no stroke and force columns found",
                        "two columns stroke mm, force N, or a header naming Extension and Load")
    pairs = [(r[i_s], r[i_f]) for r in data if len(r) > max(i_s, i_f)]
    arr = np.array([(s, f) for s, f in pairs if s is not None and f is not None], dtype=float)
    if len(arr) < 8:
        raise SpecError("data", f"{path} has fewer than 8 complete stroke/force rows", "a full test record")
    for column, k, bound, what in ((0, k_s, MAX_STROKE_MM, "stroke"), (1, k_f, MAX_FORCE_N, "force")):
        raw = float(np.abs(arr[:, column]).max())
        if raw > bound / k:                                # compared before scaling: nothing overflows
            unit = "mm" if what == "stroke" else "N"
            raise SpecError("data", f"{path}: a {what} of {raw:.3g} in its column's unit ({k:g} {unit} each) is "
                            f"beyond the {bound:g} {unit} a bench test has", f"the {what} column in its own units")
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
    if not s[-1] >= MIN_TRAVEL_MM:
        raise SpecError("data", f"{name}: the stroke advances {s[-1]:.3g} mm after contact, less than "
                        f"{MIN_TRAVEL_MM:g} mm", "a compression record in mm (or a unit the header names)")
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
