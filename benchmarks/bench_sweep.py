"""What a sweep costs on Dask against the serial loop it replaces, side by side in one run.

Run:  python benchmarks/bench_sweep.py   (needs the sweep extra: pip install ".[sweep]")

1. Overhead per task: thousands of law-model designs (half a millisecond each), serial against a
   local cluster of 1 and 2 worker processes; the cluster's start-up is timed apart.
2. Speedup on the physics model (single layers at the fast level, seconds each): serial against
   1 and 2 workers (one BLAS thread each), and serial with the solver's own threads.
3. `rebo design --model physics`'s confirmation solves: in turn against a local cluster of 2 workers
   (the surrogate built once beforehand, so both time the confirmations and the ranking).
"""

from __future__ import annotations

import os
import time

from rebo_fold import jobs
from rebo_fold.jobs.inputs import stiffness_model
from rebo_fold.jobs.study import TASK_SECONDS
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.sweeps import engine
from rebo_fold.sweeps.grid import grid_points, parse_axis


def serial(design, axes, model=None) -> float:
    """The hand-written loop a sweep replaces: jobs.stiffness on every point, one after another."""
    from rebo_fold.errors import SpecError
    from rebo_fold.jobs.inputs import design_from_dict
    from rebo_fold.jobs.spring import stiffness
    from rebo_fold.stiffness.model import PAPER_LAW
    from rebo_fold.sweeps.task import Study, design_of, model_of

    study = Study(design, PAPER_LAW if model is None else model, solve=stiffness, read_design=design_from_dict)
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
    print(f"\n1. law model, {n} designs (chunked: about {TASK_SECONDS:g} s of work per Dask task)")
    print("| run | wall s | designs/s | overhead per design ms |")
    print("| --- | ---: | ---: | ---: |")
    print(f"| serial loop | {s:.2f} | {n / s:,.0f} | - |")
    for w in (1, 2):
        up = startup(w)
        wall = on_cluster(base, law_axes, w)
        print(f"| local cluster, {w} worker(s) (start-up {up:.1f} s, included) | {wall:.2f} | {n / wall:,.0f} | "
              f"{((wall - up) * w - s) / n * 1e3:.2f} |")
    with engine.client(None, 1) as c:
        t = time.perf_counter()
        c.gather(c.map(abs, range(2000), pure=False))
        print(f"| Dask's own cost per task (2,000 empty tasks, 1 worker) | {time.perf_counter() - t:.2f} | "
              f"{2000 / (time.perf_counter() - t):,.0f} tasks/s | {(time.perf_counter() - t) / 2:.2f} per task |")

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

    from rebo_fold.stiffness.physics.design.scaling import surrogate_for
    from rebo_fold.stiffness.physics.sheets.presets import resolve_sheet

    surrogate_for(resolve_sheet("synthetic-paper-8mil"), 2)
    options = {"model": model, "layers": 2, "sheets": ["synthetic-paper-8mil"]}
    t = time.perf_counter()
    jobs.design(4000, parallel=False, **options)
    s = time.perf_counter() - t
    t = time.perf_counter()
    res = jobs.design(4000, workers=2, **options)
    wall = time.perf_counter() - t
    print("\n3. rebo design --model physics --stiffness 4000 --layers 2 --sheet synthetic-paper-8mil")
    print("| confirmation solves | wall s | speedup |")
    print("| --- | ---: | ---: |")
    print(f"| in turn | {s:.1f} | 1.00 |")
    print(f"| {res.report['confirmation_solves_ran']} | {wall:.1f} | {s / wall:.2f} |")


if __name__ == "__main__":
    main()
