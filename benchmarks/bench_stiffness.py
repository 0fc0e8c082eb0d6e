"""Stiffness benchmarks: print a table; never asserts on time.

Run: python benchmarks/bench_stiffness.py
Goals (issue "stiffness-targeted design"): a sweep of one million candidate
specs through the fitted law in under 1 s; `rebo design --stiffness 1000`
end to end in under 1 s.
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import time

import numpy as np
from timing import best_of

from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import design, predict, sweep


def million_candidates(n: int = 1_000_000) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    return {"cone_angle": rng.uniform(10, 50, n), "n_sides": np.full(n, 6), "n_layers": rng.integers(4, 17, n),
            "layer_height": rng.uniform(8.5, 11.5, n), "base_side": rng.uniform(17, 23, n),
            "tuck": rng.uniform(0, 9, n), "thickness": rng.uniform(0.17, 0.23, n)}


def main() -> None:
    rows = []
    params = million_candidates()
    t = best_of(lambda: sweep(params))
    ok = int(np.isfinite(sweep(params)["stiffness"]).sum())
    rows.append(("sweep 1,000,000 candidate specs (fitted law, vectorised)", t, 1.0, f"{ok} usable"))
    spec = ReboSpec(cone_angle=35, base_side=20, tuck=6)
    t = best_of(lambda: [predict(spec) for _ in range(1000)]) / 1000
    rows.append(("predict(spec), one call", t, None, ""))
    t = best_of(lambda: design(1000.0))
    rows.append(("design(1000 N/m) in process", t, None, f"{len(design(1000.0).designs)} designs"))
    t = best_of(lambda: design(1035.0))
    rows.append(("design(1035 N/m) in process", t, None, ""))
    rebo = shutil.which("rebo")
    cmd = [rebo] if rebo else [sys.executable, "-m", "rebo_fold"]
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run(cmd + ["design", "--stiffness", "1000"], check=True, capture_output=True)
        runs.append(time.perf_counter() - t0)
    rows.append(("`rebo design --stiffness 1000` end to end (median of 5)", statistics.median(runs), 1.0, ""))
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run(cmd + ["--help"], check=True, capture_output=True)
        runs.append(time.perf_counter() - t0)
    rows.append(("`rebo --help` (median of 5)", statistics.median(runs), 0.3, ""))

    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'time':>10}  {'goal':>7}  note")
    for name, secs, goal, note in rows:
        t_txt = f"{secs * 1e3:8.2f} ms" if secs < 1 else f"{secs:8.3f} s "
        g_txt = f"< {goal:g} s" if goal else ""
        print(f"{name:<{width}}  {t_txt:>10}  {g_txt:>7}  {note}")


if __name__ == "__main__":
    main()
