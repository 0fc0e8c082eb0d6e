"""A small design atlas with the physics model, run by `rebo sweep` on a local Dask cluster, and the
pictures docs/sweeps.md shows (drawn by the sweep itself).

Run:  python examples/sweep_study.py [OUT]      (needs the sweep extra: pip install ".[sweep]")
It solves 2-layer springs over cone angle x sides at the fast level (about a minute on 2 cores), writes
the study to OUT (default out/sweep-atlas) and copies its heat map and K plot to docs/img/.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from typer.testing import CliRunner

from rebo_fold.cli import app

ROOT = Path(__file__).resolve().parent.parent


def main(out: Path) -> None:
    args = ["sweep", "--model", "physics", "--spec", str(ROOT / "examples" / "sweep_base.toml"),
            "--grid", "cone_angle=25:45:5", "--grid", "n_sides=4,6,8", "--out", str(out), "--csv", "--force"]
    res = CliRunner().invoke(app, args)
    print(res.output)
    if res.exit_code != 0:
        raise SystemExit(res.exit_code)
    img = ROOT / "docs" / "img"
    shutil.copy(out / "k_heatmap.png", img / "sweep-heatmap.png")
    shutil.copy(out / "k_vs_cone_angle.png", img / "sweep-k-vs-cone-angle.png")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/sweep-atlas"))
