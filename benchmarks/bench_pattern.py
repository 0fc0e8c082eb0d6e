"""Pattern benchmarks: spec -> pattern -> SVG + DXF + FOLD, and CLI start-up.

Run:  python benchmarks/bench_pattern.py
Targets (issue "Core"): the juggler spring's three formats < 50 ms in-process
after import; `rebo --help` < 0.3 s; cost linear in n_sides x n_layers.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time

from timing import best_of

from rebo_fold.formats import render
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec


def three_formats(specs) -> None:
    for spec in specs:
        pat = build_pattern(spec)
        for fmt in ("svg", "dxf", "fold"):
            render(pat, fmt)


def main() -> None:
    three_formats([ReboSpec()])          # warm the imports
    juggler = list(preset("juggler").parts().values())
    cases = [("juggler (2 layers, 6x8 each)", juggler, 2 * 48),
             ("12 x 40", [ReboSpec(n_sides=12, n_layers=40, cone_angle=60, glue_tab=3)], 480),
             ("24 x 200", [ReboSpec(n_sides=24, n_layers=200, cone_angle=70, base_side=30, glue_tab=3)], 4800)]
    print(f"{'case':<30}{'cells':>7}{'pattern ms':>12}{'svg+dxf+fold ms':>17}{'us/cell':>9}")
    for name, specs, cells in cases:
        t_pat = best_of(lambda specs=specs: [build_pattern(s) for s in specs], 3)
        t_all = best_of(lambda specs=specs: three_formats(specs), 3)
        print(f"{name:<30}{cells:>7}{t_pat * 1e3:>12.1f}{t_all * 1e3:>17.1f}{t_all / cells * 1e6:>9.0f}")
    runs = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rebo_fold", "--help"], check=True, capture_output=True)
        runs.append(time.perf_counter() - t)
    print(f"\n`python -m rebo_fold --help`: median {statistics.median(runs) * 1e3:.0f} ms over 5 runs")


if __name__ == "__main__":
    main()
