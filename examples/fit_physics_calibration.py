"""Fit the physics model's two crease constants to the paper's law and write the versioned file.

    python examples/fit_physics_calibration.py    # writes rebo_fold/stiffness/physics/sheets/calibration_v1.json
    python examples/fit_physics_calibration.py --start 0.6 0.04 --evals 30     # refine from a point
    python examples/fit_physics_calibration.py --uncertainty   # the packaged fit's covariance (a minute or two)

Takes a few minutes on two cores (each evaluation solves the six specimens).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from rebo_fold.outputs import atomic_write
from rebo_fold.stiffness.physics.lab import law_fit
from rebo_fold.stiffness.physics.sheets import calibration


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--start", nargs=2, type=float, metavar=("CREASE_WIDTH", "CREASE_FACTOR"),
                    help="skip the grid and refine from this point")
    ap.add_argument("--evals", type=int, default=24, help="Nelder-Mead evaluations after the grid")
    ap.add_argument("--uncertainty", action="store_true",
                    help="only write the packaged fit's uncertainty (calibration_v1_uncertainty.json)")
    args = ap.parse_args()
    if args.uncertainty:
        import json

        u = law_fit.uncertainty(calibration.load_fit(), log=lambda s: print(s, file=sys.stderr, flush=True))
        path = Path(calibration.__file__).with_name(calibration.UNCERTAINTY_FILE)
        atomic_write(path, (json.dumps(u, indent=2) + "\n").encode())
        print(f"wrote {path}: relative 1-sigma of K {u['relative_sigma']:.1%} at worst")
        return
    t0 = time.perf_counter()
    kwargs = {"refine": args.evals}
    if args.start:
        kwargs.update(grid_w=(args.start[0],), grid_f=(args.start[1],))
    fit = law_fit.fit(log=lambda s: print(s, file=sys.stderr, flush=True), **kwargs)
    out = Path(calibration.__file__).with_name(calibration.FILE)
    calibration.save_fit(fit, out)
    d = fit.to_dict()
    print(f"wrote {out} in {time.perf_counter() - t0:.0f} s")
    print(f"fitted: {d['fitted']}, rms {d['rms_N_per_m']:.1f} N/m")
    for p in d["law_points"]:
        print(f"  beta {p['beta_deg']:4.0f}: law {p['law_N_per_m']:6.1f}  model {p['model_N_per_m']:6.1f}  "
              f"{100 * p['residual']:+5.1f} %")
    print("predictions:", d["predictions"])


if __name__ == "__main__":
    main()
