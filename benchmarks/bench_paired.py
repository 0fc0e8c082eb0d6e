"""The same work timed in this checkout and in another one (the previous main), alternately, in one run.

    git worktree add /tmp/base <commit>          # the checkout to compare against
    python benchmarks/bench_paired.py --base /tmp/base [--repeat 5]

Each case runs in a fresh interpreter whose ``sys.path`` starts with the checkout's folder, so each side
imports its own rebo_fold (and the installed dependencies both share); the two sides alternate, and the
table shows the median of ``--repeat`` runs each and their ratio.  The cases use the public API only, so
they run on both sides of a change that moved modules: start-up of ``rebo --help``, one layer's K (a new
mesh each time), a nonlinear path with ply contact, two worked cycles, and a pattern job.  On a shared
machine, run it when it is quiet, or read the ratio rather than the seconds.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent

CASES = {
    "rebo --help (start-up)": "from rebo_fold.cli import app\nimport sys\nsys.argv=['rebo','--help']\n"
                              "try:\n    app(prog_name='rebo')\nexcept SystemExit:\n    pass\n",
    "K of one layer, level 2 (35 deg)": "from rebo_fold.pattern.spec import ReboSpec\n"
                                        "from rebo_fold.stiffness.physics import layer_stiffness\n"
                                        "layer_stiffness(ReboSpec(cone_angle=35, tuck=6), level=2)\n",
    "path with contact, 45 deg unit, 3 mm": "from rebo_fold.pattern.spec import ReboSpec\n"
                                            "from rebo_fold.stiffness.physics import path_solver, sheet_preset\n"
                                            "s = path_solver(ReboSpec(cone_angle=45, tuck=6, n_layers=1), 1, "
                                            "sheet_preset('synthetic-paper-8mil'), contact=True)\n"
                                            "s.solve(3.0, steps=6)\n",
    "two worked cycles, 45 deg unit": "from rebo_fold.pattern.spec import ReboSpec\n"
                                      "from rebo_fold.stiffness.physics import cycles, path_solver, sheet_preset\n"
                                      "w = sheet_preset('synthetic-paper-8mil').replace(crease_yield_deg=10.0, "
                                      "crease_softening=0.1)\n"
                                      "cycles(path_solver(ReboSpec(cone_angle=45, tuck=6, n_layers=1), 1, w, "
                                      "contact=True), 1.5, count=2, steps=5, first_step=0.01)\n",
    "pattern job, juggler, svg+dxf": "from rebo_fold import jobs, preset\n"
                                     "jobs.pattern(preset('juggler'), formats=('svg', 'dxf'))\n",
}


def timed(root: Path, code: str) -> float:
    """Seconds of one fresh interpreter running ``code`` with ``root`` first on its path."""
    script = f"import sys\nsys.path.insert(0, {str(root)!r})\n{code}"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, cwd=root)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, required=True, help="the other checkout (e.g. a worktree of main)")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print("| case | base (s) | this (s) | this / base |\n| --- | ---: | ---: | ---: |")
    for name, code in CASES.items():
        base, this = [], []
        for _ in range(args.repeat):
            base.append(timed(args.base.resolve(), code))
            this.append(timed(HERE, code))
        b, t = statistics.median(base), statistics.median(this)
        print(f"| {name} | {b:.2f} | {t:.2f} | {t / b:.2f} |", flush=True)


if __name__ == "__main__":
    main()
