"""Pattern benchmarks: the pattern job (spec -> SVG + DXF + FOLD in memory), `rebo pattern` end to end,
and CLI start-up.

Run:  python benchmarks/bench_pattern.py
Targets: the juggler spring's three formats < 50 ms in-process after import; `rebo --help` < 0.3 s;
cost linear in n_sides x n_layers.  The job builds each part's 2D drawing once for SVG and DXF.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time

from timing import best_of

from rebo_fold import jobs
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec

BIG = ["--sides", "24", "--layers", "200", "--cone-angle", "70", "--base-side", "30", "--glue-tab", "3"]


def cli_seconds(args: list[str], runs: int = 3) -> float:
    """Best wall time of `rebo pattern ARGS` in a fresh process (imports included)."""
    best = float("inf")
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            t = time.perf_counter()
            subprocess.run([sys.executable, "-m", "rebo_fold", "pattern", *args, "--out", f"{tmp}/o"], check=True,
                           capture_output=True)
            best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    jobs.pattern(ReboSpec())                                    # warm the imports
    cases = [("juggler (2 layers, 6x8 each)", preset("juggler"), 2 * 48),
             ("6 x 8", ReboSpec(), 48),
             ("12 x 40", ReboSpec(n_sides=12, n_layers=40, cone_angle=60, glue_tab=3), 480),
             ("24 x 200", ReboSpec(n_sides=24, n_layers=200, cone_angle=70, base_side=30, glue_tab=3), 4800)]
    print(f"{'case':<30}{'cells':>7}{'pattern ms':>12}{'job svg+dxf+fold ms':>21}{'us/cell':>9}")
    for name, design, cells in cases:
        specs = list(design.parts().values()) if hasattr(design, "parts") else [design]
        t_pat = best_of(lambda specs=specs: [build_pattern(s) for s in specs], 3)
        t_all = best_of(lambda design=design: jobs.pattern(design), 3)
        print(f"{name:<30}{cells:>7}{t_pat * 1e3:>12.1f}{t_all * 1e3:>21.1f}{t_all / cells * 1e6:>9.0f}")
    print(f"\n`rebo pattern` end to end (fresh process, best of 3): 6 x 8 {cli_seconds([]):.2f} s, "
          f"24 x 200 {cli_seconds(BIG):.2f} s")
    runs = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rebo_fold", "--help"], check=True, capture_output=True)
        runs.append(time.perf_counter() - t)
    print(f"`python -m rebo_fold --help`: median {statistics.median(runs) * 1e3:.0f} ms over 5 runs")


if __name__ == "__main__":
    main()
