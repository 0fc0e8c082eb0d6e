"""The paper's two qualitative statements, predicted by calibration v2 (worked creases), not fitted.

    python examples/worked_trends.py        # table on stdout, docs/data/calibration_v2_trends.json
    python examples/worked_trends.py --workers 2     # the virtual tests in 2 processes

With the sheet ``examples/fit_worked_calibration.py`` fitted (read from
``examples/sheets/synthetic-paper-worked-v2.toml``), the second loading of the
paper's virtual test (``cycle=2``) of 8-layer springs at beta 35 deg:

* "increasing b_o decreases the stiffness a little": tucks 4, 6 and 8 mm at a 20;
* "a larger side length and height reduce the effective modulus": E_eff = K L0 / A
  (A = 3 sqrt(3) (a - b)^2, the paper's area) at a 20 and 30 (tuck 0.3 a) and at
  layer heights 10 and 14 mm.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rebo_fold.outputs import atomic_write

ROOT = Path(__file__).resolve().parent.parent
SHEET = ROOT / "examples" / "sheets" / "synthetic-paper-worked-v2.toml"
CASES = {"tuck 4": dict(tuck=4.0), "tuck 6 (the specimen)": {}, "tuck 8": dict(tuck=8.0),
         "side 30, tuck 9": dict(base_side=30.0, tuck=9.0), "layer height 14": dict(layer_height=14.0)}


def main() -> None:
    import argparse

    from fit_worked_calibration import run

    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import specimen
    from rebo_fold.stiffness.physics.sheets.presets import load_sheet
    from rebo_fold.stiffness.stress import effective_area

    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=1, help="processes for the virtual tests (each one test)")
    args = ap.parse_args()
    models = {"v2 worked, second loading": (load_sheet(SHEET), 2), "v1 elastic": (PhysicsModel().sheet, 1)}
    jobs = [(label, name, specimen(35.0, **changes), sheet, cycle)
            for label, (sheet, cycle) in models.items() for name, changes in CASES.items()]
    rows = []
    for (label, name, spec, _, _), (k, share) in zip(jobs, run([j[2:] for j in jobs], args.workers)):
        modulus = k * spec.geometry.rest_length / effective_area(spec)      # N/m * mm / mm^2 = kPa
        rows.append({"model": label, "case": name, "K_N_per_m": k, "effective_modulus_kPa": modulus,
                     "hookean_share": share})
        print(f"{label}, {name}: {k:.1f} N/m, E_eff {modulus:.1f} kPa", file=sys.stderr, flush=True)
    out = ROOT / "docs" / "data" / "calibration_v2_trends.json"
    atomic_write(out, json.dumps({"sheet": str(SHEET.relative_to(ROOT)), "beta_deg": 35.0, "rows": rows,
                                  "units": "N/m, kPa (E_eff = K L0 / A, A = 3 sqrt(3) (a - b)^2)"},
                                 indent=1).encode())
    print("| model | case | K (N/m) | E_eff (kPa) | Hookean share |")
    print("| --- | --- | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['model']} | {r['case']} | {r['K_N_per_m']:.1f} | {r['effective_modulus_kPa']:.1f} | "
              f"{r['hookean_share']:.0%} |")


if __name__ == "__main__":
    main()
