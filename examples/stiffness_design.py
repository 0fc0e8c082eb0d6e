"""Draw the pictures of docs/stiffness.md with the toolkit, and show the stiffness API.

Run from the repository root:  python examples/stiffness_design.py

It predicts the paper's specimens and the juggler spring, designs a
1000 N/m spring, and writes three figures to docs/img/:

* stiffness-law.png      the fitted law, its domain and the paper's reported springs
* stiffness-curves.png   force-stroke curves: specimens and the juggler pair
* stiffness-design.png   the (outer, inner) cone-angle plane: predicted K, where pairs
                         nest, the 1000 and 1035 N/m targets and the designs found
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from rebo_fold.formats.stiffness_plot import plot_png
from rebo_fold.outputs import atomic_write
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness import PAPER_LAW, design, force_stroke, predict, robot_stiffness
from rebo_fold.stiffness.design import FIT_ALLOWANCE, largest_nesting_inner

ROOT = Path(__file__).resolve().parent.parent
IMG = ROOT / "docs" / "img"
TRUTH = json.loads((ROOT / "tests" / "data" / "paper_stiffness.json").read_text())


def specimen(beta: float) -> ReboSpec:
    return ReboSpec.from_paper(20, 6, cone_angle=beta)


def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


def law_figure() -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    beta = np.linspace(15, 45, 100)
    ax.plot(beta, PAPER_LAW.stiffness({"cone_angle": beta}), label="fitted law K = 16.0571 beta - 43.7143 (R² 0.955)")
    b_min = 16.42     # smallest foldable cone angle of the specimen as an exact frustum
    ax.axvspan(15, b_min, color="tab:red", alpha=0.12, lw=0, label="not foldable as an exact frustum")
    ax.axvspan(45, 50, color="tab:gray", alpha=0.15, lw=0, label="refused: above 45° (buckling, no data)")
    for s in TRUTH["singles"]:
        second = "note" in s
        ax.plot(s["cone_angle"], s["stiffness"], "s" if second else "o", color="k" if not second else "tab:purple",
                label=("reported single, second size" if second else None))
    ax.plot([], [], "o", color="k", label="reported single (specimen size)")
    lo, hi = TRUTH["fitted_law"]["measured_range_N_per_m"]
    ax.axhspan(lo, hi, color="tab:green", alpha=0.06, lw=0, label="measured range 210–730 N/m")
    ax.set_xlim(14, 50)
    ax.set_xlabel("cone angle β (deg)")
    ax.set_ylabel("axial stiffness K (N/m)")
    ax.set_title("Single-layer REBO: a = 20, b = 6, Δz = 10 mm, n = 6, 8 layers, 0.2 mm sheet", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    return _png(fig)


def design_space_figure(results: dict[float, list]) -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outer_b = np.arange(17, 45.01, 0.5)
    inner_b = np.arange(18, 45.01, 0.5)
    nests = np.zeros((len(inner_b), len(outer_b)), dtype=bool)
    for j, bo in enumerate(outer_b):
        outer = ReboSpec(cone_angle=bo, base_side=20, tuck=6)
        for i, bi in enumerate(inner_b):
            if bi > bo + 1:          # a steeper inner layer never nests (its waist is wider)
                continue
            inner = ReboSpec(cone_angle=bi, base_side=19, tuck=0)
            nests[i, j] = largest_nesting_inner(outer, inner, 18.0, FIT_ALLOWANCE) is not None
    BO, BI = np.meshgrid(outer_b, inner_b)
    K = PAPER_LAW.stiffness({"cone_angle": BO}) + PAPER_LAW.stiffness({"cone_angle": BI})
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=110)
    mesh = ax.pcolormesh(BO, BI, np.where(nests, K, np.nan), shading="nearest", cmap="viridis")
    ax.contourf(BO, BI, (~nests).astype(float), levels=[0.5, 1.5], colors=["#dddddd"])
    fig.colorbar(mesh, ax=ax, label="predicted K of the pair (N/m)")
    cs = ax.contour(BO, BI, np.where(nests, K, np.nan), levels=sorted(results), colors=["w", "orange"], linewidths=1.2)
    ax.clabel(cs, fmt="%d N/m", fontsize=7)
    for target, designs in results.items():
        for rank, d in enumerate(designs, 1):
            ax.plot(*d.cone_angles, "o", ms=5, mfc="none", mec="w" if target == 1000 else "orange")
            if rank == 1:
                ax.annotate(f"#1 for {target:g}", d.cone_angles, xytext=(4, -10), textcoords="offset points",
                            fontsize=7, color="w" if target == 1000 else "orange")
    j = TRUTH["juggler"]
    ax.plot(j["outer"]["cone_angle"], j["inner"]["cone_angle"], "*", ms=11, color="red",
            label="paper's juggler pair (45°, 25°)")
    ax.set_xlabel("outer cone angle (deg): a = 20, b = 6 mm")
    ax.set_ylabel("inner cone angle (deg): b = 0, largest a that nests")
    ax.set_title("Concentric pairs: grey = cannot nest (inner base side >= 18 mm, 0.8 mm gap)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    return _png(fig)


def main() -> None:
    print("paper specimens (a = 20, b = 6 mm):")
    for beta in (20, 25, 30, 35, 40, 45):
        print(f"  beta {beta:2d} deg: K = {predict(specimen(beta)).stiffness:6.1f} N/m")
    juggler = preset("juggler")
    pred = predict(juggler)
    print(f"juggler pair: K = {pred.stiffness:.1f} N/m (measured 1035), K_es on 3 springs = "
          f"{robot_stiffness(pred.stiffness, 3):.0f} N/m; flags: {len(pred.flags)}")

    results = {}
    for target in (1000.0, 1035.0):
        res = design(target, top=5)
        results[target] = list(res.designs)
        best = res.best
        print(f"design for {target:g} N/m: best {best.kind} "
              + "/".join(f"{b:g}" for b in best.cone_angles)
              + f" deg, K = {best.stiffness:.1f} N/m, clearance {best.clearance:.2f} mm, "
              f"usable stroke {best.usable_stroke:.1f} mm, energy {best.stored_energy:.2f} J")

    curves = [(f"specimen {b} deg", force_stroke(specimen(b))) for b in (25, 35, 45)]
    curves.append(("juggler pair", force_stroke(juggler)))
    atomic_write(IMG / "stiffness-curves.png", plot_png(curves, title="Force-stroke: Hookean, then the stack locks"))
    atomic_write(IMG / "stiffness-law.png", law_figure())
    atomic_write(IMG / "stiffness-design.png", design_space_figure(results))
    print(f"wrote stiffness figures to {IMG}")


if __name__ == "__main__":
    main()
