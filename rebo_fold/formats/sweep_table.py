"""A study's rows as a tidy table: one row per design, in a fixed column order, as Parquet and CSV.

The inputs come first (as the study named them), then what the model answered, then where it
came from; ``seconds`` and ``host`` (which machine and process solved the row) are the only
columns that differ between two runs of the same study.  The units go into the Parquet schema's
metadata and into the CSV's comment lines.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from typing import Any

ANSWER = ("feasible", "reason", "stiffness_N_per_m", "usable_stroke_mm", "first_bifurcation_stroke_mm",
          "energy_stretching", "energy_bending", "energy_creases")
SOURCE = ("model", "calibration", "validation", "key")
RUN = ("seconds", "host")                          # timing and host: what a rerun may change
UNITS = {"stiffness_N_per_m": "N/m", "usable_stroke_mm": "mm", "first_bifurcation_stroke_mm": "mm",
         "energy_*": "share of the strain energy", "seconds": "s", "lengths": "mm", "angles": "deg"}


def columns(inputs: Sequence[str]) -> list[str]:
    return ["index", *inputs, *ANSWER, *SOURCE, *RUN]


def arrow_table(rows: Sequence[dict[str, Any]], inputs: Sequence[str]) -> Any:
    """A pyarrow Table of ``rows`` (sorted by index) with every column, typed, nulls where a value is missing."""
    import pyarrow as pa

    ordered = sorted(rows, key=lambda r: r["index"])
    names = columns(inputs)
    data = {name: [r.get(name) for r in ordered] for name in names}
    schema_fields = []
    for name in names:
        values = [v for v in data[name] if v is not None]
        if name in ("index",) or (values and all(isinstance(v, int) and not isinstance(v, bool) for v in values)):
            kind = pa.int64()
        elif name == "feasible":
            kind = pa.bool_()
        elif values and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            kind = pa.float64()
        elif not values and name not in ("reason", *SOURCE, "host"):
            kind = pa.float64()
        else:
            kind = pa.string()
        schema_fields.append(pa.field(name, kind))
    schema = pa.schema(schema_fields, metadata={"units": json.dumps(UNITS), "tool": "rebo_fold sweep"})
    return pa.table({n: pa.array(data[n], type=f.type) for n, f in zip(names, schema_fields)}, schema=schema)


def parquet_bytes(table: Any) -> bytes:
    import pyarrow.parquet as pq

    sink = io.BytesIO()
    pq.write_table(table, sink)
    return sink.getvalue()


def csv_bytes(table: Any) -> bytes:
    """The table as CSV: comment lines with the units, a header, one line per design (empty = missing)."""
    out = io.StringIO()
    out.write(f"# rebo_fold sweep; units: {json.dumps(UNITS)}\n")
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(table.column_names)
    for row in table.to_pylist():
        writer.writerow(["" if v is None else repr(v) if isinstance(v, float) else v for v in row.values()])
    return out.getvalue().encode()
