"""Numbers and pictures of docs/physics.md, all computed by the toolkit.

    python examples/physics_figures.py [--out docs/img] [--quick]

Prints the convergence study, the calibration residuals, the OpenSees agreement,
the scaling exponents, the energy split and the hinged roof's path against Sze et al. (2004) as markdown
tables, and draws physics-convergence.png, physics-calibration.png, physics-scaling.png, physics-energy.png
and physics-roof.png.  About ten minutes on two cores (``--quick``: fewer levels and meshes).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from rebo_fold.fe.linear import linear_stiffness
from rebo_fold.outputs import save_figure
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.design import scaling
from rebo_fold.stiffness.physics.layer.assemble import System
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.layer.solve import energy_fractions, layer_stiffness
from rebo_fold.stiffness.physics.sheets import calibration

SPECS = {f"specimen {b:g} deg": calibration.specimen(b) for b in calibration.BETAS}
SPECS["juggler outer (45, a20 b5)"] = calibration.specimen(45.0, base_side=20.0, tuck=5.0)
SPECS["juggler inner (25, a19 b0)"] = calibration.specimen(25.0, base_side=19.0, tuck=0.0)


def convergence(levels):
    rows = {}
    for name, spec in SPECS.items():
        ks = {lv: layer_stiffness(spec, level=lv) for lv in levels}
        rows[name] = (ks, layer_stiffness(spec))
        print(f"  {name}: " + ", ".join(f"L{lv} {r.stiffness:.1f}" for lv, r in ks.items()), flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="docs/img")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=("convergence", "calibration", "scaling", "fe", "roof"), action="append",
                    help="run only these parts (repeatable)")
    args = ap.parse_args()
    parts = set(args.only or ("convergence", "calibration", "scaling", "fe", "roof"))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t0 = time.perf_counter()
    if "convergence" in parts:
        _convergence_part(args, out, plt)
    if "calibration" in parts:
        _calibration_part(out, plt)
    if "scaling" in parts:
        _scaling_part(out, plt)
    if "fe" in parts:
        _fe_part()
    if "roof" in parts:
        _roof_part(out, plt, (8,) if args.quick else (8, 16))
    print(f"\n(done in {time.perf_counter() - t0:.0f} s)")


def _convergence_part(args, out, plt) -> None:
    levels = (2, 3, 4, 6) if args.quick else (2, 3, 4, 6, 8)
    conv = convergence(levels)
    fine, prev = levels[-1], levels[-2]
    head = " | ".join(f"level {lv}" for lv in levels)
    print(f"\n| spring | {head} | change {prev}->{fine} | fast | fast vs {fine} | elements/DOFs at {fine} |")
    print("|" + "---|" * (len(levels) + 5))
    for name, (ks, fast) in conv.items():
        kf, kp = ks[fine].stiffness, ks[prev].stiffness
        lv = ks[fine].finest
        print(f"| {name} | " + " | ".join(f"{ks[l].stiffness:.1f}" for l in levels)
              + f" | {100 * (kp / kf - 1):+.2f} % | {fast.stiffness:.1f} | {100 * (fast.stiffness / kf - 1):+.2f} % "
              f"| {lv.elements} / {lv.dofs} |")
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for name, (ks, _fast) in conv.items():
        h = [1 / lv for lv in levels]
        ax.plot(h, [ks[lv].stiffness / ks[fine].stiffness for lv in levels], "o-", ms=3, label=name)
    ax.set_xlabel("element size / slant edge (1 / level)")
    ax.set_ylabel(f"K / K(level {fine})")
    ax.axhspan(0.97, 1.03, color="0.9")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    ax.set_title("Convergence of K (8 layers)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, out / "physics-convergence.png")
    plt.close(fig)


def _calibration_part(out, plt) -> None:
    fit = calibration.load_fit()
    d = fit.to_dict()
    print("\n| beta | law N/m | model N/m | residual |\n|---|---|---|---|")
    for p in d["law_points"]:
        print(f"| {p['beta_deg']:g} | {p['law_N_per_m']:.1f} | {p['model_N_per_m']:.1f} | "
              f"{100 * p['residual']:+.1f} % |")
    for p in d["predictions"]["singles"]:
        print(f"| single {p['beta_deg']:g} (reported) | {p['reported_N_per_m']:.0f} | {p['model_N_per_m']:.1f} | "
              f"{100 * p['residual']:+.1f} % |")
    jp = d["predictions"]["juggler_pair"]
    print(f"| juggler pair (reported) | {jp['reported_N_per_m']:.0f} | {jp['model_N_per_m']:.1f} | "
          f"{100 * jp['residual']:+.1f} % |")
    betas = np.arange(20, 61, 5.0)
    kb = [layer_stiffness(calibration.specimen(b)) for b in betas]
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    ax.plot(betas, calibration.law(betas), "k--", label="paper law (20-45 deg)")
    ax.plot(betas, [r.stiffness for r in kb], "o-", label=f"shell model, calibration v{fit.version}")
    ax.plot([b for b, _ in calibration.SINGLES], [k for _, k in calibration.SINGLES], "s", label="reported singles")
    ax.set_xlabel("cone angle (deg)")
    ax.set_ylabel("K (N/m), 8 layers")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "physics-calibration.png")
    plt.close(fig)

    # energy split along beta
    print("\n| beta | stretching | panel/fin bending | creases |\n|---|---|---|---|")
    fr = [energy_fractions(r.finest.energy) for r in kb]
    for b, f in zip(betas, fr):
        print(f"| {b:g} | {100 * f['stretching']:.0f} % | {100 * f['bending']:.0f} % | {100 * f['creases']:.0f} % |")
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=120)
    bottom = np.zeros(len(betas))
    for key in ("stretching", "bending", "creases"):
        v = np.array([f[key] for f in fr])
        ax.bar(betas, v, 3.5, bottom=bottom, label=key)
        bottom += v
    ax.set_xlabel("cone angle (deg)")
    ax.set_ylabel("share of strain energy")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / "physics-energy.png")
    plt.close(fig)


def _scaling_part(out, plt) -> None:
    sheet = calibration.load_fit().sheet
    base = scaling.reference_spec(sheet)
    sweeps = {
        "thickness": ((0.1, 0.15, 0.2, 0.3, 0.4), "sheet thickness t (mm)"),
        "base_side": ((15.0, 20.0, 25.0, 30.0, 40.0), "side length a (mm), tuck 0.3 a"),
        "layer_height": ((6.0, 8.0, 10.0, 12.0, 15.0), "layer height dz (mm)"),
        "n_sides": ((4, 5, 6, 8, 10, 12), "sides n"),
        "n_layers": ((2, 4, 8, 16), "layers"),
        "tuck": ((0.5, 2.0, 4.0, 6.0, 8.0), "tuck b (mm)"),
        "cone_angle": ((20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0), "cone angle (deg)"),
    }
    fig, axes = plt.subplots(2, 4, figsize=(11, 5.2), dpi=110)
    print("\n| parameter | range | exponent p (K ~ x^p) | R^2 |\n|---|---|---|---|")
    for ax, (param, (values, label)) in zip(axes.ravel(), sweeps.items()):
        k = scaling.sweep(param, values, sheet, base=base)
        law = scaling.power_law(values, k)
        print(f"| {param} | {law.range[0]:g}-{law.range[1]:g} | {law.exponent:.2f} | {law.r_squared:.3f} |", flush=True)
        ax.plot(values, k, "o-", label="shell model")
        xs = np.linspace(min(values), max(values), 60)
        ax.plot(xs, law(xs), "k:", lw=0.8, label="fitted power law")
        ax.set_title(f"{label}: K ~ x^{law.exponent:.2f}", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, which="both")
    axes.ravel()[0].legend(fontsize=6)
    axes.ravel()[-1].axis("off")
    fig.suptitle(f"Scaling of K (N/m) around the reference spring ({sheet.name})", fontsize=10)
    fig.tight_layout()
    save_figure(fig, out / "physics-scaling.png")
    plt.close(fig)


def _fe_part() -> None:
    sheet = calibration.load_fit().sheet
    from rebo_fold.stiffness.physics.layer.reference_fe import reference_stiffness

    print("\n| beta | a mm | t mm | fast model N/m | ShellDKGT same mesh | ASDShellT3 | level |")
    print("|---|---|---|---|---|---|---|")
    for b in (20.0, 45.0):
        for a in (20.0, 30.0):
            for t in (0.2, 0.3):
                spec = ReboSpec(cone_angle=b, base_side=a, tuck=0.3 * a, thickness=t, n_layers=2)
                s = System(build_mesh(spec, 6), sheet.replace(thickness=t, crease_width=sheet.crease_width * t / 0.2))
                k = linear_stiffness(s).stiffness
                r1, r2 = reference_stiffness(s, "ShellDKGT"), reference_stiffness(s, "ASDShellT3")
                print(f"| {b:g} | {a:g} | {t:g} | {k:.2f} | {100 * (r1.stiffness / k - 1):+.1e} % | "
                      f"{100 * (r2.stiffness / k - 1):+.2f} % | 6 |", flush=True)


def _roof_part(out, plt, meshes) -> None:
    """The hinged cylindrical roof traced by arc length against Sze, Liu & Lo (2004), Tables 9a and 9d."""
    from rebo_fold.fe.roof import P_MAX, SZE_2004, distance_to_path, roof_path

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    print("\n| roof | quarter mesh | first limit load N (Sze) | lowest load past it N (Sze) | C turns back "
          "mm (Sze) | farthest table point | seconds |")
    print("|---|---|---|---|---|---|---|")
    for ax, t in zip(axes, (12.7, 6.35)):
        ref = SZE_2004[t]
        ref_top = int(np.argmax(np.diff(ref[:, 0]) < 0))
        for n, style in zip(meshes, ("-", "--")):
            t0 = time.perf_counter()
            path = roof_path(t, n=n, steps=20 if t == 12.7 else 30)
            seconds = time.perf_counter() - t0
            top = int(np.argmax(np.diff(path.load) < 0))
            back = np.diff(path.deflection) < 0
            turn = (f"{path.deflection[:int(np.argmax(back)) + 1].max():.2f} to "
                    f"{path.deflection[int(np.argmax(back)):].min():.2f} (17.01 to 14.45)" if back.any() else
                    "no (no)")
            far = distance_to_path(path, ref[ref[:, 1] <= 30.0]).max()
            print(f"| {t:g} mm | {n} x {n} squares, {path.elements} triangles | {path.load[top]:.0f} "
                  f"({ref[ref_top, 0] * P_MAX:.0f}) | {path.load[top:].min():.0f} "
                  f"({ref[ref_top:, 0].min() * P_MAX:.0f}) | {turn} | {100 * far:.2f} % of the ranges | "
                  f"{seconds:.0f} |", flush=True)
            ax.plot(path.deflection, path.load, style, color="C0", label=f"this shell, {n} x {n} quarter")
        shown = ref[ref[:, 1] <= 30.0]
        ax.plot(shown[:, 1], shown[:, 0] * P_MAX, "o", ms=4, mfc="none", color="k", label="Sze et al. 2004")
        ax.set(title=f"hinged roof, t = {t:g} mm", xlabel="deflection of the centre W_C (mm)",
               ylabel="central load P (N)", xlim=(0, 30))
        ax.axhline(0, color="0.8", lw=0.8)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / "physics-roof.png")
    plt.close(fig)


if __name__ == "__main__":
    main()
