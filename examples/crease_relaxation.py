"""The rest state as folded: how far relaxed creases move the specimens' rest length and stiffness.

    python examples/crease_relaxation.py                  # table on stdout, JSON and figure under docs/
    python examples/crease_relaxation.py --level 2        # the one-layer unit on a finer mesh (slower)

For each of the law's specimens (a20 b6 dz10 n6, 8 layers, beta 20..45 deg) and
each crease relaxation r (the share of its fold a crease's natural angle has
opened toward flat, ``Sheet.crease_relaxation``), it solves the self-stressed
rest state of one layer with ply contact (``stiffness.physics.layer.relaxation``) and
reports the 8-layer spring's rest length, the layer's tangent at that state
over its stress-free tangent on the same mesh, the packaged model's converged
K times that factor, and K(45)/K(25) for each r.  The paper reports only that
its hand-folded rest lengths "decrease as beta increases"; r is not measured
for its sheet, so these are what-ifs, not fits.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

from rebo_fold.outputs import atomic_write, save_figure

ROOT = Path(__file__).resolve().parent.parent
RELAXATIONS = (0.25, 0.5)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", type=int, default=1, help="mesh level of the one-layer unit [1]")
    ap.add_argument("--json", type=Path, default=ROOT / "docs" / "data" / "crease_relaxation.json")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "img" / "crease-relaxation.png")
    args = ap.parse_args()

    from rebo_fold.stiffness.physics.layer.path import path_solver
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import BETAS, law, specimen

    model = PhysicsModel()
    rows = []
    for beta in BETAS:
        spec = specimen(beta)
        k_model = model.solve(spec).stiffness
        for r in RELAXATIONS:
            t0 = time.perf_counter()
            solver = path_solver(replace(spec, n_layers=1), args.level, model.sheet.replace(crease_relaxation=r),
                                 contact=True)
            first = solver.solve(0.01, steps=1)          # one small step: the tangents at rest and as folded
            change = first.rest_change
            factor = first.initial_stiffness / first.designed_stiffness
            rows.append({"beta_deg": beta, "crease_relaxation": r, "law_N_per_m": float(law(beta)),
                         "rest_length_mm": spec.geometry.rest_length + spec.n_layers * change,
                         "designed_rest_length_mm": spec.geometry.rest_length,
                         "stiffening": factor, "model_K_N_per_m": k_model, "relaxed_K_N_per_m": k_model * factor,
                         "seconds": time.perf_counter() - t0})
            row = rows[-1]
            print(f"beta {beta:4.1f} r {r:.2f}: rest length {row['rest_length_mm']:6.2f} mm "
                  f"(designed {row['designed_rest_length_mm']:.0f}), K x {factor:.3f} -> {k_model * factor:6.1f} "
                  f"N/m  {row['seconds']:.0f} s", file=sys.stderr, flush=True)
    ratios = {}
    for r in (0.0, *RELAXATIONS):
        k = {row["beta_deg"]: row["model_K_N_per_m"] if r == 0 else row["relaxed_K_N_per_m"]
             for row in rows if r == 0 or row["crease_relaxation"] == r}
        ratios[str(r)] = k[45.0] / k[25.0]
    summary = {"level": args.level, "rows": rows, "ratio_K45_over_K25": {"law": float(law(45) / law(25)), **ratios},
               "units": "mm, N/m; crease_relaxation: share of the fold; stiffening: relaxed over stress-free "
                        "tangent of one layer on the unit's mesh"}
    atomic_write(args.json, json.dumps(summary, indent=1).encode())
    _figure(summary, args.figure)
    print("| beta (deg) | r | rest length (mm, designed 80) | K relaxed / as folded | K (N/m) | law K |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: |")
    for row in rows:
        print(f"| {row['beta_deg']:g} | {row['crease_relaxation']:g} | {row['rest_length_mm']:.2f} | "
              f"{row['stiffening']:.3f} | {row['relaxed_K_N_per_m']:.0f} | {row['law_N_per_m']:.0f} |")
    print("K(45)/K(25): " + ", ".join(f"{k} {v:.2f}" for k, v in summary["ratio_K45_over_K25"].items()))


def _figure(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for r in RELAXATIONS:
        rows = [row for row in summary["rows"] if row["crease_relaxation"] == r]
        beta = [row["beta_deg"] for row in rows]
        ax1.plot(beta, [row["rest_length_mm"] for row in rows], "o-", label=f"r = {r:g}")
        ax2.plot(beta, [row["stiffening"] for row in rows], "o-", label=f"r = {r:g}")
    ax1.axhline(80.0, color="k", lw=0.8, ls="--", label="designed")
    ax1.set(xlabel="cone angle beta (deg)", ylabel="rest length (mm)", title="8-layer specimen, relaxed creases")
    ax2.axhline(1.0, color="k", lw=0.8, ls="--")
    ax2.set(xlabel="cone angle beta (deg)", ylabel="K relaxed / K as folded", title="stiffening by the self-stress")
    for ax in (ax1, ax2):
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"crease relaxation r: share of its fold a crease's natural angle opened (unit level "
                 f"{summary['level']})", fontsize=9)
    save_figure(fig, path, dpi=110)


if __name__ == "__main__":
    main()
