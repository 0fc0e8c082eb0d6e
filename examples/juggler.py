"""The juggler robot end to end: kinematics, workspace, trajectories, juggling.

    python examples/juggler.py            # prints a summary, writes docs/img/*.png

Every picture in docs/robot.md is drawn by this script.  The "measured"
tracking data here is synthetic (the command delayed by 30 ms plus 0.05 mm
noise) so the tracking-error pipeline has something to chew on; replace it
with a real log (CSV t_s,x_mm,y_mm,z_mm) from the robot.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rebo_fold.assembly import juggling_map as jm
from rebo_fold.assembly import kinematics as kin
from rebo_fold.assembly import trajectory as tr
from rebo_fold.assembly.juggling import BALLS, JugglingModel, simulate
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.assembly.workspace import boundary_edges, boundary_mesh, summarize
from rebo_fold.formats import juggler_plots as plots
from rebo_fold.outputs import atomic_write

IMG = Path(__file__).resolve().parent.parent / "docs" / "img"


def main(img: Path = IMG) -> None:
    params = JugglerParams()                               # d 35 mm, l in [66, 88] mm, r_p 10 mm

    # Kinematics: a point, its motor angles, and back.
    target = [3.0, -2.0, 80.0]
    angles = kin.inverse(params, target)
    print("motor angles for", target, "mm:", np.round(angles, 3), "deg")
    print("forward of those angles:", np.round(kin.forward(params, angles), 9), "mm")

    # Workspace.
    ws = summarize(params)
    print(f"workspace volume {ws.volume:.4g} mm^3 (mesh {ws.mesh_volume:.4f}, hull {ws.hull_volume:.1f})")
    horizontal = tr.circle(params, 7.0, "horizontal")
    vertical = tr.circle(params, 6.0, "vertical")
    atomic_write(img / "workspace.png", plots.workspace_png(
        params, boundary_edges(params), boundary_mesh(params, 12),
        paths=[("horizontal circle r 7 mm", horizontal.points), ("vertical circle r 6 mm", vertical.points)]))

    # Trajectories with a synthetic "measurement".
    rng = np.random.default_rng(0)
    for name, path in (("horizontal", horizontal), ("vertical", vertical)):
        tr.require_feasible(path)
        t = path.t[path.t >= 0.03]
        measured = np.column_stack([np.interp(t - 0.03, path.t, path.points[:, k]) for k in range(3)])
        measured += rng.normal(0.0, 0.05, measured.shape)
        err = tr.tracking_error(path, t, measured)
        print(f"{name} circle: RMS tracking error {err.rms:.3f} mm = {err.rms_percent_radius:.1f} % of radius")
        atomic_write(img / f"tracking_{name}.png", plots.tracking_png(path, t, measured))

    # Juggling: steady apex, its stability, transients, the return map, apex vs pre-compression.
    model = JugglingModel(ball=BALLS["shot-1kg"], precompression=12.5)
    fp = jm.fixed_point(model)
    print(f"shot-1kg at 12.5 mm: steady apex {fp.apex:.2f} mm, slope {fp.slope:.3f}, "
          f"hit {fp.bounce.hit_duration * 1e3:.1f} ms, {fp.bounce.mean_power:.2f} W")
    runs = [simulate(model, h0, 20) for h0 in (0.0, 20.0, 100.0, 200.0)]
    title = "shot-1kg, p_com = 12.5 mm, B_s = 5 N·s/m"
    atomic_write(img / "transient.png", plots.transient_png(runs, fp.apex, title))
    heights = np.linspace(0.0, 200.0, 41)
    next_heights = jm.return_map_curve(model, heights)
    atomic_write(img / "return_map.png", plots.return_map_png(heights, next_heights, fp, runs[2].apexes, title))
    # the figure `rebo juggle --plot` draws
    atomic_write(img / "juggle.png", plots.juggle_png([runs[2], runs[0], runs[3]], heights, next_heights, fp, title))
    pre = np.linspace(2.0, params.stroke, 11)
    states = jm.steady_states(list(BALLS.values()), pre)
    curves = {n: np.array([fp.apex if fp else np.nan for fp in row]) for n, row in states.items()}
    beyond = {n: np.array([bool(fp and fp.bounce.beyond_hookean) for fp in row]) for n, row in states.items()}
    atomic_write(img / "apex_vs_precompression.png", plots.apex_vs_precompression_png(pre, curves, beyond))
    for name, apex in curves.items():
        print(f"  {name:<14} steady apex at p_com = {pre[-1]:g} mm: {apex[-1]:.1f} mm")

    # Calibration: recover B_s from (pre-compression, steady apex) pairs.
    truth = model.replace(damping=7.0)
    pairs = [(p, jm.fixed_point(truth.replace(precompression=p)).apex) for p in (8.0, 12.0, 16.0)]
    fit = jm.calibrate(pairs, model.ball, model)
    print(f"calibrated B_s = {fit.damping:.4f} N·s/m (truth 7), RMS residual {fit.rms_residual:.2e} mm")
    print(f"wrote pictures to {img}")


if __name__ == "__main__":
    main()
