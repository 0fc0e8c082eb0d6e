"""CSV tables of the juggler: motor commands, bounces, the return map, boundary tests (mm, s, deg)."""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

TRAJECTORY_HEADER = ("t_s", "x_mm", "y_mm", "z_mm", "l1_mm", "l2_mm", "l3_mm",
                     "theta1_deg", "theta2_deg", "theta3_deg")


def trajectory_csv(traj: Any, decimals: int = 6) -> str:
    """One row per command sample: time, position, actuator lengths, motor angles."""
    table = np.column_stack([traj.t, traj.points, traj.lengths, traj.motor_angles])
    buf = io.StringIO()
    buf.write(",".join(TRAJECTORY_HEADER) + "\n")
    np.savetxt(buf, table, delimiter=",", fmt=f"%.{decimals}f")
    return buf.getvalue()


def bounces_csv(run: Any) -> str:
    """One row per bounce; flags as 0/1, nan where a captured ball has no value."""
    from ..assembly.juggling import BOUNCE_COLUMNS

    head = "bounce," + ",".join(name + suffix for name, suffix in BOUNCE_COLUMNS) + "\n"
    rows = []
    for i, b in enumerate(run.bounces, 1):
        cells = [f"{int(v)}" if isinstance(v, bool) else f"{v:.6f}" for v in b.as_dict().values()]
        rows.append(f"{i}," + ",".join(cells) + "\n")
    return head + "".join(rows)


def return_map_csv(heights: np.ndarray, next_heights: np.ndarray) -> str:
    return "apex_mm,next_apex_mm\n" + "".join(f"{h:.6f},{q:.6f}\n" for h, q in zip(heights, next_heights))


def apex_csv(precompressions: np.ndarray, apexes: Mapping[str, np.ndarray],
             beyond: Mapping[str, np.ndarray]) -> str:
    """Steady apex per ball against pre-compression, with a flag where the hit leaves the Hookean range."""
    head = "precompression_mm," + ",".join(f"{n}_apex_mm,{n}_beyond_hookean" for n in apexes) + "\n"
    return head + "".join(f"{p:.6f}," + ",".join(f"{apexes[n][i]:.6f},{int(beyond[n][i])}" for n in apexes)
                          + "\n" for i, p in enumerate(precompressions))


def boundary_csv(edges: Sequence[Mapping[str, Any]], motor_angles: Sequence[np.ndarray]) -> str:
    """The workspace's 12 boundary edges: lengths, points and motor angles per sample."""
    lines = ["edge,moving_leg,l1_mm,l2_mm,l3_mm,x_mm,y_mm,z_mm,theta1_deg,theta2_deg,theta3_deg"]
    for i, (e, angles) in enumerate(zip(edges, motor_angles), 1):
        for row in np.column_stack([e["lengths"], e["points"], angles]):
            lines.append(f"{i},{e['moving']}," + ",".join(f"{v:.6f}" for v in row))
    return "\n".join(lines) + "\n"


def force_stroke_csv(curve: Any, about: Mapping[str, str], points: int = 201) -> str:
    """The force-stroke curve sampled to 2 % past solid: stroke, force, tangent stiffness, energy, region;
    ``#`` lines first name the model, its calibration and discretisation (mm, N, N/m, J)."""
    head = "".join(f"# {key}: {value}\n" for key, value in about.items())
    x, f = curve.sample(points)
    k = curve.tangent_stiffness(x)
    e = curve.energy(x)
    region = np.where(x <= curve.usable_stroke, "hookean", np.where(x <= curve.solid_stroke, "lock-up", "solid"))
    rows = "".join(f"{a:.6f},{b:.6f},{c:.6f},{d:.9f},{r}\n" for a, b, c, d, r in zip(x, f, k, e, region))
    return head + "stroke_mm,force_N,tangent_stiffness_N_per_m,energy_J,region\n" + rows


def path_csv(path: Any, about: Mapping[str, str]) -> str:
    """The nonlinear force-stroke path point by point: stroke, force, tangent, negative pivots of the tangent
    (a bifurcation when > 0) and active contacts; ``#`` lines name its source and where it stopped."""
    d = path.to_dict()
    head = "".join(f"# {key}: {value}\n" for key, value in about.items())
    head += (f"# curve: nonlinear path (corotational shell, ply contact), level {d['mesh']['level']}, "
             f"{d['mesh']['dofs']} DOFs; reached {d['reached_stroke_mm']:.6g} of {d['target_stroke_mm']:.6g} mm\n")
    if d["stopped"]:
        head += f"# stopped: {d['stopped']}\n"
    rows = "".join(f"{s:.6f},{f:.6f},{k:.6f},{n},{c}\n" for s, f, k, n, c in
                   zip(d["stroke_mm"], d["force_N"], d["tangent_N_per_m"], d["negative_pivots"], d["contacts"]))
    return head + "stroke_mm,force_N,tangent_stiffness_N_per_m,negative_pivots,contacts\n" + rows


def protocol_csv(test: Any, about: Mapping[str, str]) -> str:
    """The virtual test's record point by point (stroke, force); ``#`` lines give its fit and how it ended."""
    d = test.to_dict()
    head = "".join(f"# {key}: {value}\n" for key, value in about.items())
    head += (f"# protocol: the paper's compression test, done virtually (a chain of {d['chain']['unit_layers']}-"
             f"layer paths, level {d['chain']['level']}, strength spread {d['chain']['strength_spread']:g})\n"
             f"# fit: K = {d['stiffness_N_per_m']:.6g} N/m over {d['hookean_end_stroke_mm']:.6g} mm "
             f"({d['hookean_fraction_of_travel']:.4f} of {d['travel_mm']:.6g} mm travel), R^2 {d['r_squared']:.6f}\n"
             f"# rule: {d['rule']}\n# tangent at rest: {d['tangent_at_rest_N_per_m']:.6g} N/m\n"
             f"# stopped: {d['stopped']}\n")
    rows = "".join(f"{s:.6f},{f:.6f}\n" for s, f in zip(d["curve"]["stroke_mm"], d["curve"]["force_N"]))
    return head + "stroke_mm,force_N\n" + rows
