"""Worked creases: does crease yielding set the Hookean range, the beta trend, or the first cycle?

    python examples/worked_creases.py                  # table on stdout, JSON and figure under docs/
    python examples/worked_creases.py --share 0.2      # cycle to 20 % of the travel instead of 25 %

For the law's 25 and 45 deg specimens (a20 b6 dz10 n6) and each crease yield
rotation (``Sheet.crease_yield_deg``; softening 0.1: a tenth of the stiffness
left past yield, ``stiffness.physics.layer.worked``), it cycles one layer with ply
contact (level 1) twice from rest to a share of the travel and back under
displacement control, and reports for the first and the second loading the
Hookean K by the virtual test's rule and its share of the travel, and
K(45)/K(25).  Then the paper's virtual test of the 8-layer specimens
(``protocol.virtual_test``) on the same sheets: the first loading, and the
second after one cycle to solid (``cycle=2``).  The paper's sheet has
no measured yield rotation, so these are what-ifs, not fits.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from rebo_fold.outputs import atomic_write, save_figure

ROOT = Path(__file__).resolve().parent.parent
BETAS = (25.0, 45.0)
YIELDS = (0.0, 30.0, 10.0, 3.0)        # deg; 0: elastic
SOFTENING = 0.1
TESTS = ((0.0, 1), (10.0, 1), (10.0, 2), (30.0, 2))     # (yield deg, cycle) of the 8-layer virtual tests


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--share", type=float, default=0.25, help="cycled stroke as a share of the travel [0.25]")
    ap.add_argument("--json", type=Path, default=ROOT / "docs" / "data" / "worked_creases.json")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "img" / "worked-creases.png")
    args = ap.parse_args()

    from rebo_fold.errors import SpecError
    from rebo_fold.fe.cycles import cycles
    from rebo_fold.stiffness.physics.lab import protocol
    from rebo_fold.stiffness.physics.layer.path import path_solver
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import law, specimen

    base = PhysicsModel().sheet
    rows, curves = [], {}
    for y in YIELDS:
        sheet = base.replace(crease_yield_deg=y, crease_softening=SOFTENING)
        for beta in BETAS:
            unit = protocol.unit_spec(specimen(beta), 1)
            stroke = args.share * protocol.travel(unit)
            t0 = time.perf_counter()
            legs = cycles(path_solver(unit, 1, sheet, contact=True), stroke, count=2, steps=24,
                          first_step=stroke * 2e-3)
            row = {"beta_deg": beta, "yield_deg": y, "softening": SOFTENING, "stroke_mm": stroke}
            for leg in legs:
                if not leg.name.startswith("load"):
                    continue
                key = leg.name.replace(" ", "")
                s, f = leg.strokes - leg.strokes[0], leg.forces - leg.forces[0]
                row[f"{key}_tangent_N_per_m"] = float((f[1] - f[0]) / (s[1] - s[0]) * 1000.0)
                row[f"{key}_secant_N_per_m"] = leg.secant()
                try:
                    fit = protocol.hookean_fit(s, f, protocol.travel(unit))
                    row[f"{key}_hookean_N_per_m"], row[f"{key}_hookean_share"] = fit.slope, fit.fraction
                except SpecError:
                    row[f"{key}_hookean_N_per_m"], row[f"{key}_hookean_share"] = math.nan, 0.0
            row["seconds"] = time.perf_counter() - t0
            rows.append(row)
            curves[f"{beta:g}/{y:g}"] = [{"leg": leg.name, "stroke_mm": leg.strokes.tolist(),
                                          "force_N": leg.forces.tolist()} for leg in legs]
            print(f"beta {beta:g} yield {y:g}: load 1 {row['load1_hookean_N_per_m']:.0f} N/m over "
                  f"{row['load1_hookean_share']:.0%}, load 2 {row['load2_hookean_N_per_m']:.0f} N/m over "
                  f"{row['load2_hookean_share']:.0%}  {row['seconds']:.0f} s", file=sys.stderr, flush=True)
    tests = []
    for y, cycle in TESTS:
        model = PhysicsModel(sheet=base.replace(crease_yield_deg=y, crease_softening=SOFTENING))
        for beta in BETAS:
            t = protocol.virtual_test(specimen(beta), model, cycle=cycle)
            tests.append({"beta_deg": beta, "yield_deg": y, "cycle": cycle, "K_N_per_m": t.fit.slope,
                          "hookean_share": t.fit.fraction, "tangent_N_per_m": t.model_stiffness,
                          "law_N_per_m": float(law(beta)), "seconds": t.seconds})
            print(f"virtual test beta {beta:g} yield {y:g} cycle {cycle}: K {t.fit.slope:.0f} N/m over "
                  f"{t.fit.fraction:.0%}", file=sys.stderr, flush=True)

    def ratio(items, key, **match):
        k = {r["beta_deg"]: r[key] for r in items if all(r[m] == v for m, v in match.items())}
        return k[45.0] / k[25.0]

    summary = {"share_of_travel": args.share, "softening": SOFTENING, "rows": rows, "virtual_tests": tests,
               "law_ratio": float(law(45) / law(25)),
               "ratios": {f"{y:g}": {"load1": ratio(rows, "load1_hookean_N_per_m", yield_deg=y),
                                     "load2": ratio(rows, "load2_hookean_N_per_m", yield_deg=y)} for y in YIELDS},
               "virtual_test_ratios": {f"{y:g}/{c}": ratio(tests, "K_N_per_m", yield_deg=y, cycle=c) for y, c in TESTS},
               "curves": curves,
               "units": "mm, N, N/m; yield in deg of the crease's bending demand; Hookean shares of the "
                        "rest-to-solid travel (one layer in the rows, the spring in the virtual tests)"}
    atomic_write(args.json, json.dumps(summary, indent=1).encode())
    _figure(summary, args.figure)
    print("| beta (deg) | yield (deg) | load 1: K (N/m), Hookean share | load 2: K (N/m), Hookean share | "
          "load 2 / load 1 |")
    print("| ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['beta_deg']:g} | {'elastic' if r['yield_deg'] == 0 else format(r['yield_deg'], 'g')} | "
              f"{r['load1_hookean_N_per_m']:.0f}, {r['load1_hookean_share']:.0%} | "
              f"{r['load2_hookean_N_per_m']:.0f}, {r['load2_hookean_share']:.0%} | "
              f"{r['load2_hookean_N_per_m'] / r['load1_hookean_N_per_m']:.2f} |")
    print("K(45)/K(25), law {:.2f}: ".format(summary["law_ratio"]) + ", ".join(
        f"yield {y}: {v['load1']:.2f} / {v['load2']:.2f}" for y, v in summary["ratios"].items()))
    for t in tests:
        print(f"virtual test {t['beta_deg']:g} deg, yield {t['yield_deg']:g}, cycle {t['cycle']}: "
              f"{t['K_N_per_m']:.0f} N/m over {t['hookean_share']:.0%} of the travel, tangent "
              f"{t['tangent_N_per_m']:.0f} (law {t['law_N_per_m']:.0f})")
    print("virtual test K(45)/K(25): " + ", ".join(f"yield {k}: {v:.2f}"
                                                   for k, v in summary["virtual_test_ratios"].items()))


def _figure(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, beta in zip(axes, BETAS):
        for y, colour in zip(YIELDS, ("k", "tab:blue", "tab:orange", "tab:red")):
            for leg in summary["curves"][f"{beta:g}/{y:g}"][:3]:
                style = {"load 1": "-", "unload 1": ":", "load 2": "--"}[leg["leg"]]
                label = (("elastic" if y == 0 else f"yield {y:g} deg") + (", first load" if leg["leg"] == "load 1"
                         else ", second load" if leg["leg"] == "load 2" else ", unload")) if y in (0, 10) else (
                         None if leg["leg"] != "load 1" else f"yield {y:g} deg")
                ax.plot(leg["stroke_mm"], leg["force_N"], style, color=colour, lw=1.2, label=label)
        ax.set(xlabel="stroke (mm)", ylabel="force (N)", title=f"one layer, beta {beta:g} deg, two cycles")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"worked creases: bilinear yield, {summary['softening']:g} of the stiffness left, secant "
                 "reloading (level 1, ply contact)", fontsize=9)
    save_figure(fig, path, dpi=110)


if __name__ == "__main__":
    main()
