"""The ``sweep`` job: a study over spec and sheet parameters, solved on Dask, as one tidy table."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..outputs import JobResult, OutputSet
from . import bounds

# seconds per design, for the work bound: the law answers in about half a millisecond per design
# (benchmarks/bench_sweep.py); a physics solve costs about 4.7e-5 s per DOF (the 8-layer specimen at
# level 6: 158,472 DOFs in 7.5 s, benchmarks/bench_physics.py)
LAW_SECONDS = 1e-3
PHYSICS_SECONDS_PER_DOF = 4.7e-5
AGAIN = ("timeout:", "internal error:")     # rows a rerun tries again (not a property of the design)


@dataclass(frozen=True)
class SweepValues:
    table: Any                  # pyarrow.Table, one row per design in point order
    computed: int               # designs solved by this run
    reused: int                 # designs found in the store from an earlier (perhaps killed) run


MAX_SAMPLE = 10 ** 8          # a sample even --allow-large does not draw (its table alone would be ~20 GB)


def _points(axes: Sequence[str], sample: int | None, seed: int,
            allow_large: bool = False) -> tuple[list[Any], list[dict[str, Any]]]:
    from ..sweeps.grid import grid_points, parse_axis, sample_points
    from ..validate import whole

    if not axes:
        raise SpecError("grid", "names no parameter to vary", "--grid cone_angle=20:45:5")
    if sample is not None:
        sample = whole(sample, "sample", 1, MAX_SAMPLE, example=100)
        bounds.SWEEP_POINTS.check(sample, allow_large)
        parsed = [parse_axis(a, sampled=True) for a in axes]
        return parsed, sample_points(parsed, sample, whole(seed, "seed", 0, 2**32 - 1, example=0))
    parsed = [parse_axis(a) for a in axes]
    bounds.SWEEP_POINTS.check(math.prod(len(a.values) for a in parsed), allow_large)
    return parsed, grid_points(parsed)


def study_id(design: Any, axes: Sequence[str], sample: int | None, seed: int, model: Any) -> str:
    """What names a study in its manifest (the base design, the axes, the sample and the model), so a rerun
    of the same study may replace its own table."""
    import hashlib
    import json

    from ..stiffness.model import PAPER_LAW

    text = json.dumps({"base": design.to_dict(), "axes": list(axes), "sample": sample, "seed": seed,
                       "model": (PAPER_LAW if model is None else model).describe()}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def estimated_seconds(study: Any, points: Sequence[dict[str, Any]]) -> float:
    """CPU seconds the designs are expected to take: the law's constant cost, or each physics design's
    DOFs (estimated from the mesh layout of up to 200 evenly spread points, scaled to all of them)."""
    from ..sweeps.task import design_of, model_of

    if study.kind == "law":
        return len(points) * LAW_SECONDS
    step = max(1, len(points) // 200)
    dofs = 0.0
    for p in points[::step]:
        try:
            dofs += bounds.physics_dofs(design_of(study, p), model_of(study, p))
        except SpecError:
            continue                      # refused before it is solved: it costs nothing
    return dofs * step * PHYSICS_SECONDS_PER_DOF


TASK_SECONDS = 0.25          # a task's work at least (Dask costs a few ms per task here: bench_sweep.py)


def chunk_size(seconds_per_design: float, designs: int, cores: int) -> int:
    """Designs per Dask task: enough for ``TASK_SECONDS`` of work, but at least 4 tasks per core."""
    want = math.ceil(TASK_SECONDS / max(seconds_per_design, 1e-6))
    return max(1, min(want, designs // (4 * cores)))


def sweep(design: Any, axes: Sequence[str], *, sample: int | None = None, seed: int = 0, model: Any = None,
          store: str | Path | None = None, force: bool = False, scheduler: str | None = None,
          workers: int | None = None, threads: int = 1, timeout: float | None = None, csv: bool = False,
          plots: bool = True, allow_large: bool = False,
          progress: Callable[..., None] | None = None) -> JobResult[SweepValues]:
    """Every design of the study on ``design`` that ``axes`` (``NAME=A:B:STEP``, ``NAME=V1,V2``; with
    ``sample``, ``NAME=A:B`` ranges of a seeded Latin hypercube) describe, solved with ``model`` (default:
    the paper's law) on a local Dask cluster (``workers`` processes of ``threads`` BLAS threads) or on the
    cluster at ``scheduler``.  ``store`` keeps each row as it finishes, so a killed study resumes;
    ``force`` starts over.  The table (Parquet; CSV with ``csv``) and, with ``plots``, K against each
    parameter (and a heat map for a grid of two) are the bundle; the job writes only the store."""
    from ..formats.sweep_plots import sweep_pictures
    from ..formats.sweep_table import arrow_table, csv_bytes, parquet_bytes
    from ..stiffness.model import PAPER_LAW
    from ..sweeps import engine
    from ..sweeps.grid import SHEET_FIELDS
    from ..sweeps.store import RowStore
    from ..sweeps.task import Study, check_layer_axis, key_of, solve_point
    from ..validate import number, whole

    say = progress or (lambda *_a, **_k: None)
    if scheduler is not None:
        engine.check_scheduler(scheduler)      # before any work: a malformed address is not a dependency's fault
    parsed, points = _points(axes, sample, seed, allow_large)
    names = [a.name for a in parsed]
    double = "outer" in design.to_dict()
    for name in names:                 # a one-layer axis on a single base: every row would be refused
        check_layer_axis(name, double)
    if scheduler is not None and (workers is not None or threads != 1):
        raise SpecError("workers" if workers is not None else "threads",
                        "sets the local cluster's workers; a cluster at scheduler keeps its own", "leaving it out")
    import os

    cpus = os.cpu_count() or 1
    if workers is not None:            # more processes than cores only slows the study (and once fooled its bound)
        workers = whole(workers, "workers", 1, cpus, example=min(2, cpus))
    threads = whole(threads, "threads", 1, 256, example=1)
    if timeout is not None:
        timeout = number(timeout, "timeout", 0.1, 7 * 86400.0, unit="s", example=600)
    from .inputs import design_from_dict
    from .spring import stiffness

    study = Study(base=design, model=PAPER_LAW if model is None else model, solve=stiffness,
                  read_design=design_from_dict, timeout=timeout)
    if study.kind == "law" and any(n == "sheet" or n in SHEET_FIELDS for n in names):
        raise SpecError("grid", "varies the sheet, which only the physics model has", "model = physics")
    rows = RowStore(store)
    keys = [key_of(study, p) for p in points]
    done = set() if force else {k for k in keys if rows.get(k) is not None}
    todo = [(i, p) for i, (p, k) in enumerate(zip(points, keys)) if k not in done]
    reused = len(points) - len(todo)
    if todo:
        cost = estimated_seconds(study, [p for _, p in todo])
        if scheduler is None:          # refused before a cluster starts; a user's cluster is asked its size
            bounds.SWEEP_SECONDS.check(cost / (workers or cpus), allow_large)
        if force:
            rows.clear()
        with engine.client(scheduler, workers, threads) as client:
            cores = engine.cores(client)
            if scheduler is not None:
                bounds.SWEEP_SECONDS.check(cost / cores, allow_large)
            start, finished, failed = time.perf_counter(), 0, 0

            def keep(row: dict[str, Any]) -> None:
                nonlocal finished, failed
                row["key"] = keys[row["index"]]          # hashed once, here, not again by the worker
                rows.put(row, keep=not str(row["reason"]).startswith(AGAIN))
                finished += 1
                failed += not row["feasible"]
                left = (time.perf_counter() - start) / finished * (len(todo) - finished)
                say(f"{reused + finished}/{len(points)} designs, {failed} refused, about {left:.0f} s left",
                    (reused + finished) / len(points))

            say(f"{reused}/{len(points)} designs done before, {len(todo)} to solve on {cores} cores",
                reused / len(points))
            engine.run(client, solve_point, study, todo, keep, chunk_size(cost / len(todo), len(todo), cores))
    kept = [rows.get(k) for k in keys]
    table = arrow_table([r for r in kept if r is not None], names)
    out = OutputSet("sweep", extra={"study": study_id(design, axes, sample, seed, study.model),
                                    "axes": list(axes), "sample": sample, "seed": seed})
    out.add("sweep.parquet", parquet_bytes(table), format="parquet", rows=table.num_rows)
    if csv:
        out.add("sweep.csv", csv_bytes(table), format="csv", rows=table.num_rows)
    if plots:
        title = f"{study.model.name}: {table.num_rows} designs"
        for name, png in sweep_pictures(table, names, sample is None, title).items():
            out.add(name, png, format="png")
    feasible = sum(1 for v in table.column("feasible").to_pylist() if v)
    report = {"designs": table.num_rows, "feasible": feasible, "refused": table.num_rows - feasible,
              "computed": len(todo), "reused": reused, "parameters": names, "model": study.model.name,
              "validation": study.validation, "columns": table.column_names,
              "where": "local Dask cluster" if scheduler is None else f"Dask scheduler {scheduler}"}
    return out.result(report, SweepValues(table, len(todo), reused))
