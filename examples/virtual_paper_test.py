"""The paper's compression test, done virtually, on the specimens its law was fitted to and on the juggler pair.

    python examples/virtual_paper_test.py                 # table on stdout, JSON beside it, the figure in docs/img
    python examples/virtual_paper_test.py --level 2       # a finer mesh for the unit paths (slower)

For each specimen (a20 b6 dz10 n6, 8 layers, 0.2 mm, beta 20..45 deg) it runs
``stiffness.physics.lab.protocol.virtual_test`` with the packaged calibration and
prints the law's K, the model's tangent K, the fitted K of the virtual test,
its Hookean share of the travel and why the record ended; then the ratio
K(45)/K(25) both ways.  Takes several minutes on two cores (one unit path per
specimen).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from rebo_fold.outputs import atomic_write, save_figure

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", type=int, default=1, help="mesh level of the unit paths [1]")
    ap.add_argument("--json", type=Path, default=ROOT / "docs" / "data" / "virtual_paper_test.json")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "img" / "virtual-paper-test.png")
    args = ap.parse_args()

    from rebo_fold.pattern.presets import preset
    from rebo_fold.stiffness.physics.lab.protocol import virtual_test
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import BETAS, law, specimen

    model = PhysicsModel()
    rows, curves = [], {}
    for beta in BETAS:
        t0 = time.perf_counter()
        t = virtual_test(specimen(beta), model, level=args.level)
        rows.append({"beta_deg": beta, "law_N_per_m": float(law(beta)), "tangent_N_per_m": t.model_stiffness,
                     "virtual_test_N_per_m": t.fit.slope, "hookean_fraction": t.fit.fraction,
                     "r_squared": t.fit.r_squared, "stopped": t.stopped, "seconds": time.perf_counter() - t0})
        curves[beta] = (t.strokes, t.forces)
        print(f"beta {beta:4.1f}: law {rows[-1]['law_N_per_m']:6.1f}  tangent {t.model_stiffness:6.1f}  "
              f"virtual test {t.fit.slope:6.1f} N/m over {t.fit.fraction:5.1%} of travel "
              f"(R^2 {t.fit.r_squared:.4f}; {t.stopped}) {rows[-1]['seconds']:.0f} s", file=sys.stderr, flush=True)
    pair = virtual_test(preset("juggler"), model, level=args.level)
    by = {r["beta_deg"]: r for r in rows}
    summary = {
        "level": args.level, "specimens": rows,
        "ratio_K45_over_K25": {"law": by[45.0]["law_N_per_m"] / by[25.0]["law_N_per_m"],
                               "tangent": by[45.0]["tangent_N_per_m"] / by[25.0]["tangent_N_per_m"],
                               "virtual_test": by[45.0]["virtual_test_N_per_m"] / by[25.0]["virtual_test_N_per_m"]},
        "juggler_pair": {"reported_N_per_m": 1035.0, "tangent_N_per_m": pair.model_stiffness,
                         "virtual_test_N_per_m": pair.fit.slope, "hookean_fraction": pair.fit.fraction,
                         "stopped": pair.stopped},
        "units": "N/m; hookean_fraction of the travel (rest length to solid)",
    }
    atomic_write(args.json, (json.dumps(summary, indent=2) + "\n").encode())
    if args.level == 1:          # the shares every physics K's caveat quotes (sheets/calibration_shape.json)
        from rebo_fold.stiffness.physics.sheets import calibration

        shape = calibration.shape_json("v1", [r["beta_deg"] for r in rows], [r["hookean_fraction"] for r in rows],
                                       "first loading, level 1",
                                       "examples/virtual_paper_test.py (docs/data/virtual_paper_test.json)")
        atomic_write(Path(calibration.__file__).with_name(calibration.SHAPE_FILE), shape)
    print("| beta (deg) | law K | model tangent K | virtual test K | Hookean share of travel | record ends |")
    print("| ---: | ---: | ---: | ---: | ---: | --- |")
    for r in rows:
        print(f"| {r['beta_deg']:g} | {r['law_N_per_m']:.0f} | {r['tangent_N_per_m']:.0f} | "
              f"{r['virtual_test_N_per_m']:.0f} | {r['hookean_fraction']:.0%} | {r['stopped']} |")
    ratio = summary["ratio_K45_over_K25"]
    print(f"\nK(45)/K(25): law {ratio['law']:.2f}, tangent {ratio['tangent']:.2f}, virtual test "
          f"{ratio['virtual_test']:.2f}")
    jp = summary["juggler_pair"]
    print(f"juggler pair: reported 1035, tangent {jp['tangent_N_per_m']:.0f}, virtual test "
          f"{jp['virtual_test_N_per_m']:.0f} N/m over {jp['hookean_fraction']:.0%} of travel")
    _figure(curves, rows, args.figure)


def _figure(curves, rows, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    for r in rows:
        s, f = curves[r["beta_deg"]]
        line, = ax.plot(s, f, lw=1.3, label=f"{r['beta_deg']:g} deg: {r['virtual_test_N_per_m']:.0f} N/m "
                                            f"over {r['hookean_fraction']:.0%}")
        end = float(s[-1])
        ax.plot([0, end], [0, r["law_N_per_m"] * end / 1000], color=line.get_color(), ls=":", lw=0.9)
    ax.set_xlabel("stroke (mm)")
    ax.set_ylabel("force (N)")
    ax.set_title("the paper's test, done virtually (solid) against the paper's law (dotted)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_figure(fig, path, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()
