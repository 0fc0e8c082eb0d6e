"""Calibration v2 (worked creases): two constants fitted to the paper's law through the virtual test.

    python examples/fit_worked_calibration.py                   # table on stdout, docs/data JSON
    python examples/fit_worked_calibration.py --yields 20 30    # the yield rotations tried (deg)
    python examples/fit_worked_calibration.py --yields 15 20 25 30 40 --reuse docs/data/calibration_v2_worked.json
                                                                # yields fitted before are not solved again
    python examples/fit_worked_calibration.py --workers 2       # the virtual tests in 2 processes

The law is a fitted line, two numbers, so two constants are fitted and no
more: the crease yield rotation (``Sheet.crease_yield_deg``, by a search over
``--yields``) and a modulus factor ``f`` (every stiffness of the sheet times
f: K scales with it exactly until the plies touch).  For each yield rotation
the six law specimens (8 layers, beta 20..45 deg) go through the paper's
virtual test on their second loading (``cycle=2``: after one cycle to solid,
the paper's curves repeated from the second cycle on); f is the least-squares
factor on the relative residuals, and the yield rotation with the smallest
rms residual wins.  The softening past yield stays 0.1: the law's two numbers
cannot identify a third constant, and the docs say so.

It writes the data file and the fitted sheet (``examples/sheets/synthetic-paper-worked-v2.toml``,
for ``--sheet``) and the fit's uncertainty, packaged for the interval every K of that sheet carries
(``rebo_fold/stiffness/physics/sheets/calibration_v2_worked_uncertainty.json``).  Not fitted, and reported as
predictions: the Hookean share of the travel, the
singles beside the pairs (25, 35, 45 deg: 320, 540, 725 N/m; the 700 N/m 35 deg single is of a second size,
not modelled here), the
juggler pair (1035 N/m), and the first loading against the second.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rebo_fold.outputs import atomic_write

ROOT = Path(__file__).resolve().parent.parent
SOFTENING = 0.1


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--yields", type=float, nargs="+", default=[20.0, 30.0, 40.0], help="yield rotations (deg)")
    ap.add_argument("--json", type=Path, default=ROOT / "docs" / "data" / "calibration_v2_worked.json")
    ap.add_argument("--sheet", type=Path, default=ROOT / "examples" / "sheets" / "synthetic-paper-worked-v2.toml")
    ap.add_argument("--reuse", type=Path, help="an earlier run's JSON: its fits at the same softening are kept")
    ap.add_argument("--workers", type=int, default=1, help="processes for the virtual tests (each one test)")
    ap.add_argument("--uncertainty", type=Path, default=ROOT / "rebo_fold" / "stiffness" / "physics"
                    / "sheets" / "calibration_v2_worked_uncertainty.json")
    args = ap.parse_args()

    import numpy as np

    from rebo_fold.pattern.presets import preset
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets import calibration
    from rebo_fold.stiffness.physics.sheets.calibration import BETAS, law, specimen, worked_uncertainty

    base = PhysicsModel().sheet
    target = np.array([law(b) for b in BETAS])
    earlier = json.loads(args.reuse.read_text()) if args.reuse else {"fits": []}
    same_base = earlier.get("base_sheet") == json.loads(json.dumps(base.to_dict()))      # as the JSON holds it
    if args.reuse and (earlier.get("softening") != SOFTENING or not same_base):
        raise SystemExit(f"--reuse {args.reuse}: its fits are of another softening or base sheet; fit again")
    kept = {r["yield_deg"]: r for r in earlier["fits"]}
    fits = []
    t0 = time.perf_counter()
    todo = [y for y in args.yields if y not in kept]
    worked = [base.replace(crease_yield_deg=y, crease_softening=SOFTENING) for y in todo]
    tests = run([(specimen(b), w, 2) for w in worked for b in BETAS], args.workers)
    for y in args.yields:
        if y in kept:
            fits.append(kept[y])
            continue
        i = todo.index(y) * len(BETAS)
        k = np.array([t[0] for t in tests[i:i + len(BETAS)]])
        f = float(np.sum(k / target) / np.sum((k / target) ** 2))        # min sum ((f k - L) / L)^2
        res = f * k / target - 1.0
        fits.append({"yield_deg": y, "modulus_factor": f, "K_model_N_per_m": k.tolist(),
                     "K_fitted_N_per_m": (f * k).tolist(), "residuals": res.tolist(),
                     "rms_residual": float(np.sqrt(np.mean(res ** 2))),
                     "hookean_share": [t[1] for t in tests[i:i + len(BETAS)]],
                     "ratio_K45_over_K25": float(k[-1] / k[1])})
        print(f"yield {y:g} deg: factor {f:.3f}, rms {fits[-1]['rms_residual']:.1%}, K45/K25 "
              f"{fits[-1]['ratio_K45_over_K25']:.2f}  ({time.perf_counter() - t0:.0f} s)", file=sys.stderr, flush=True)
    best = min(fits, key=lambda r: r["rms_residual"])
    f, y = best["modulus_factor"], best["yield_deg"]
    sheet = base.replace(crease_yield_deg=y, crease_softening=SOFTENING, E_MPa=base.E_MPa * f)
    singles = {"25": (25.0, [320.0]), "35": (35.0, [540.0]), "45": (45.0, [725.0])}
    later = run([(specimen(b), sheet, 1) for b in BETAS] + [(specimen(b), sheet, 2) for b, _ in singles.values()]
                + [(preset("juggler"), sheet, 2)], args.workers)
    first = [t[0] for t in later[:len(BETAS)]]
    predictions = {}
    for (name, (_, measured)), t in zip(singles.items(), later[len(BETAS):]):
        predictions[f"single {name} deg"] = {"predicted_N_per_m": t[0], "measured_N_per_m": measured}
    predictions["juggler pair"] = {"predicted_N_per_m": later[-1][0], "measured_N_per_m": [1035.0],
                                   "hookean_share": later[-1][1]}
    summary = {"version": "v2-worked", "softening": SOFTENING, "base_sheet": base.to_dict(), "fits": fits,
               "chosen": {"yield_deg": y,
               "modulus_factor": f, "E_MPa": sheet.E_MPa, "rms_residual": best["rms_residual"]},
               "betas_deg": list(BETAS), "law_N_per_m": target.tolist(),
               "first_loading_N_per_m": first, "predictions": predictions,
               "script": "examples/fit_worked_calibration.py", "seconds": time.perf_counter() - t0,
               "units": "N/m, deg; residuals relative to the law; Hookean shares of the rest-to-solid travel"}
    atomic_write(args.json, json.dumps(summary, indent=1).encode())
    write_sheet(summary, args.sheet)
    atomic_write(args.uncertainty, json.dumps(worked_uncertainty(summary), indent=1).encode())
    shares = next(r["hookean_share"] for r in fits if r["yield_deg"] == y)      # what every v2 K's caveat quotes
    atomic_write(args.uncertainty.with_name(calibration.SHAPE_FILE),
                 calibration.shape_json("v2-worked", list(BETAS), shares, f"second loading, level 1, crease yield "
                                        f"{y:g} deg", "examples/fit_worked_calibration.py "
                                        "(docs/data/calibration_v2_worked.json)"))
    print("| beta (deg) | law K | fitted K (cycle 2) | residual | Hookean share | first loading |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: |")
    for i, b in enumerate(BETAS):
        print(f"| {b:g} | {target[i]:.0f} | {best['K_fitted_N_per_m'][i]:.0f} | {best['residuals'][i]:+.1%} | "
              f"{best['hookean_share'][i]:.0%} | {first[i]:.0f} |")
    print(f"chosen: yield {y:g} deg, modulus factor {f:.3f} (E {sheet.E_MPa:.0f} MPa), rms {best['rms_residual']:.1%}, "
          f"K(45)/K(25) {best['ratio_K45_over_K25']:.2f} (law {target[-1] / target[1]:.2f})")
    for name, p in predictions.items():
        print(f"{name}: predicted {p['predicted_N_per_m']:.0f} N/m, measured "
              + ", ".join(f"{m:.0f}" for m in p["measured_N_per_m"]))
    if not math.isfinite(f):
        raise SystemExit("the fit failed")


def virtual_k(job) -> tuple[float, float]:
    """One virtual test, (design, sheet, cycle) -> (K N/m, Hookean share)."""
    from rebo_fold.stiffness.physics.lab import protocol
    from rebo_fold.stiffness.physics.model import PhysicsModel

    design, sheet, cycle = job
    test = protocol.virtual_test(design, PhysicsModel(sheet=sheet), cycle=cycle)
    return test.fit.slope, test.fit.fraction


def run(jobs: list, workers: int) -> list[tuple[float, float]]:
    """The virtual tests of ``jobs`` (design, sheet, cycle), in ``workers`` processes, in order."""
    if workers <= 1:
        return [virtual_k(j) for j in jobs]
    with ProcessPoolExecutor(workers) as pool:
        return list(pool.map(virtual_k, jobs))


def write_sheet(summary: dict, path: Path) -> None:
    """The fitted sheet as a TOML file that ``--sheet`` takes."""
    from rebo_fold.stiffness.physics.model import PhysicsModel

    base, chosen = PhysicsModel().sheet, summary["chosen"]
    lines = [f"# calibration {summary['version']}: {summary['script']} (docs/physics.md, calibration v2)",
             f"# fitted to the paper's law through the virtual test's second loading: rms residual "
             f"{chosen['rms_residual']:.1%}", "[sheet]", f'name = "synthetic paper 8 mil, worked creases '
             f'({summary["version"]})"', f"E_MPa = {chosen['E_MPa']:.6g}", f"nu = {base.nu!r}",
             f"thickness = {base.thickness!r}", f"crease_width = {base.crease_width!r}",
             f"crease_factor = {base.crease_factor!r}", f"density = {base.density!r}",
             f"crease_yield_deg = {chosen['yield_deg']!r}", f"crease_softening = {summary['softening']!r}"]
    atomic_write(path, ("\n".join(lines) + "\n").encode())


if __name__ == "__main__":
    main()
