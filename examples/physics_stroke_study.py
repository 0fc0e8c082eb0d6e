"""Secant or tangent? The nonlinear path of the paper's specimens against the small-strain K.

Run: python examples/physics_stroke_study.py [--level 2] [--layers 2] [--betas 25,35,45]

For each cone angle the corotational shell (``fe.path``)
is pushed through the stroke under the rig (displacement control, twist held;
``--contact`` adds penalty contact between half-layers): it prints the tangent at rest (the
linear K of the same mesh), the secant F(s)/s at 10, 20 and 25 % of the rest
length, the first force limit point and bifurcation, and how K(45)/K(25)
changes from tangent to secant.  A short spring of ``--layers`` layers with
the specimen's geometry keeps the runs to minutes; the ratios, not the
absolute K, are the point (docs/physics.md, "Through the stroke").
"""

from __future__ import annotations

import argparse
import json
import time

from rebo_fold.outputs import atomic_write
from rebo_fold.stiffness.physics.layer.path import path_solve
from rebo_fold.stiffness.physics.sheets import calibration

FRACTIONS = (0.10, 0.20, 0.25)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--level", type=int, default=2)
    ap.add_argument("--layers", type=int, default=2)
    ap.add_argument("--betas", default="25,35,45")
    ap.add_argument("--contact", action="store_true", help="penalty contact between the plies (it acts only "
                    "near the solid stroke, past the first limit point)")
    ap.add_argument("--json", default=None, help="also write the paths to this file")
    args = ap.parse_args()
    sheet = calibration.load_fit().sheet
    rows, paths = {}, {}
    for beta in (float(b) for b in args.betas.split(",")):
        spec = calibration.specimen(beta).replace(n_layers=args.layers)
        length = spec.geometry.rest_length
        t0 = time.perf_counter()
        curve = path_solve(spec, args.level, sheet, 0.5 * length, steps=20, contact=args.contact, strict=False)
        secants = {f: curve.secant(f * length) if f * length <= curve.reached_first else None for f in FRACTIONS}
        rows[beta] = (curve, secants, time.perf_counter() - t0)
        paths[beta] = curve.to_dict()
    print(f"{args.layers}-layer specimen springs (a 20, b 6, dz 10, 6 sides), level {args.level}, calibrated sheet, "
          f"clamped ends, twist held, {'ply contact' if args.contact else 'no contact'}")
    head = " | ".join(f"secant at {int(100 * f)} %" for f in FRACTIONS)
    print(f"| beta | tangent at rest (N/m) | {head} | first limit point | first bifurcation | reached | s |")
    print("|---|---|" + "---|" * len(FRACTIONS) + "---|---|---|---|")
    for beta, (c, sec, secs) in rows.items():
        cells = " | ".join(f"{v:.0f} ({v / c.initial_stiffness:.2f})" if v else "-" for v in sec.values())
        lim = f"{c.limit_point[0]:.2f} mm, {c.limit_point[1]:.2f} N" if c.limit_point else "none"
        bif = f"{c.first_bifurcation:.2f} mm" if c.first_bifurcation else "none"
        print(f"| {beta:g} | {c.initial_stiffness:.0f} | {cells} | {lim} | {bif} | {c.reached_first:.2f} mm "
              f"| {secs:.0f} |")
    betas = sorted(rows)
    if len(betas) >= 2:
        lo, hi = rows[betas[0]], rows[betas[-1]]
        ratio = hi[0].initial_stiffness / lo[0].initial_stiffness
        print(f"\nK({betas[-1]:g})/K({betas[0]:g}): tangent {ratio:.2f}", end="")
        for f in FRACTIONS:
            if lo[1][f] and hi[1][f]:
                print(f", secant at {int(100 * f)} % {hi[1][f] / lo[1][f]:.2f}", end="")
        print(f"; the paper's law: {calibration.law(45.0) / calibration.law(25.0):.2f}")
    if args.json:
        atomic_write(args.json, json.dumps(paths).encode())


if __name__ == "__main__":
    main()
