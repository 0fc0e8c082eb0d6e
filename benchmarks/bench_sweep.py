"""What a sweep costs on Dask against the serial loop it replaces, side by side in one run.

Run:  python benchmarks/bench_sweep.py   (needs the sweep extra: pip install ".[sweep]")

1. Overhead per task: thousands of law-model designs (half a millisecond each), serial against a
   local cluster of 1 and 2 worker processes; the cluster's start-up is timed apart.
2. Speedup on the physics model (single layers at the fast level, seconds each): serial against
   1 and 2 workers (one BLAS thread each), and serial with the solver's own threads.
"""

from __future__ import annotations

import os
import time

from rebo_fold import jobs
from rebo_fold.jobs.inputs import stiffness_model
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.sweeps import engine
from rebo_fold.sweeps.grid import grid_points, parse_axis


def serial(design, axes, model=None) -> float:
    """The hand-written loop a sweep replaces: jobs.stiffness on every point, one after another."""
    from rebo_fold.errors import SpecError
    from rebo_fold.stiffness.model import PAPER_LAW
    from rebo_fold.sweeps.task import Study, design_of, model_of

    study = Study(design, PAPER_LAW if model is None else model)
    t = time.perf_counter()
    for p in grid_points([parse_axis(a) for a in axes]):
        try:
            jobs.stiffness(design_of(study, p), model=model_of(study, p))
        except SpecError:
            pass
    return time.perf_counter() - t


def on_cluster(design, axes, workers: int, model=None) -> float:
    t = time.perf_counter()
    jobs.sweep(design, axes, model=model, workers=workers, plots=False)
    return time.perf_counter() - t


def startup(workers: int) -> float:
    t = time.perf_counter()
    with engine.client(None, workers) as c:
        c.submit(int, 1).result()
    return time.perf_counter() - t


def main() -> None:
    print(f"machine: {os.cpu_count()} cores")
    law_axes = ["cone_angle=15:45:0.015"]                     # 2,001 designs
    n = len(grid_points([parse_axis(a) for a in law_axes]))
    base = ReboSpec()
    s = serial(base, law_axes)
    print(f"\n1. law model, {n} designs (tasks)")
    print("| run | wall s | tasks/s | overhead per task ms |")
    print("| --- | ---: | ---: | ---: |")
    print(f"| serial loop | {s:.2f} | {n / s:,.0f} | - |")
    for w in (1, 2):
        up = startup(w)
        wall = on_cluster(base, law_axes, w)
        print(f"| local cluster, {w} worker(s) (start-up {up:.1f} s) | {wall:.2f} | {n / wall:,.0f} | "
              f"{((wall - up) * w - s) / n * 1e3:.2f} |")

    model = stiffness_model("physics")
    phys_axes = ["cone_angle=20:45:5", "n_layers=1,2"]         # 12 designs, about 1-3 s each
    m = len(grid_points([parse_axis(a) for a in phys_axes]))
    spec = ReboSpec(n_layers=1)
    s = serial(spec, phys_axes, model)
    print(f"\n2. physics model (fast level), {m} designs")
    print("| run | wall s | speedup vs serial |")
    print("| --- | ---: | ---: |")
    print(f"| serial loop (the solver's own threads) | {s:.1f} | 1.00 |")
    for w in (1, 2):
        wall = on_cluster(spec, phys_axes, w, model)
        print(f"| local cluster, {w} worker(s) x 1 thread | {wall:.1f} | {s / wall:.2f} |")


if __name__ == "__main__":
    main()
