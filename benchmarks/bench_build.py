"""Fabrication benchmarks: nesting and the whole `rebo build`.

Run:  python benchmarks/bench_build.py
Targets (issue "Fabrication bundle"): nesting 50 spring patterns on 600 x 400 mm
sheets < 2 s; `rebo build --preset juggler` (a fresh process, imports included) < 5 s.
The juggler kit rows nest each material apart (springs on paper, plates on acrylic).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time

from timing import best_of

from rebo_fold.fabrication.beds import BEDS
from rebo_fold.fabrication.bundle import _items, build_bundle
from rebo_fold.fabrication.kinds import resolve_groups
from rebo_fold.fabrication.nesting import lower_bound, nest
from rebo_fold.fabrication.project import juggler_project, project_from_dict
from rebo_fold.fabrication.sheet import LABEL_BAND


def main() -> None:
    sheet = BEDS["laser-600x400"]
    cases = [("25 juggler pairs (50 parts)", project_from_dict({"parts": [{"preset": "juggler", "count": 25}]})),
             ("50 specimens, 6 kinds", project_from_dict({"parts": [
                 {"name": f"s{b}", "preset": f"specimen-{b}", "count": 8 + (b >= 40)}
                 for b in (20, 25, 30, 35, 40, 45)]})),
             ("200 juggler outers", project_from_dict({"parts": [{"preset": "juggler-outer", "count": 200}]})),
             ("5 juggler kits", juggler_project(count=5))]
    print(f"{'nesting on 600 x 400 mm':<32}{'parts':>6}{'sheets':>7}{'bound':>6}{'use %':>7}{'ms':>8}")
    for name, project in cases:
        groups = resolve_groups(project)
        for material in project.materials:
            mine = [p for g in groups for p in g.parts if p.material == material]
            items = _items(mine)
            layout = nest(items, sheet, 10, 3, LABEL_BAND)
            t = best_of(lambda items=items: nest(items, sheet, 10, 3, LABEL_BAND))
            area = sum(p.area * p.count for p in mine)
            use = 100 * area / (layout.sheet_count * sheet.width * sheet.height)
            bound = lower_bound(items, sheet, 10, 3, LABEL_BAND)
            label = name if len(project.materials) == 1 else f"{name}: {material}"
            print(f"{label:<32}{len(items):>6}{layout.sheet_count:>7}{bound:>6}{use:>7.1f}{t * 1e3:>8.1f}")

    project = project_from_dict({"parts": [{"preset": "juggler", "count": 25}]})
    t = best_of(lambda: build_bundle(project), 2)
    print(f"\nin-process build_bundle, 25 juggler pairs, all formats: {t:.2f} s")
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(3):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "rebo_fold", "build", "--preset", "juggler", "--out", tmp,
                            "--force", "--zip"], check=True, capture_output=True)
            runs.append(time.perf_counter() - t0)
    print(f"`python -m rebo_fold build --preset juggler --zip` (fresh process): median "
          f"{statistics.median(runs):.2f} s over 3 runs")


if __name__ == "__main__":
    main()
