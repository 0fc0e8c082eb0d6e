"""Juggler hardware benchmarks: each stage of `rebo robot`, and the whole command.

Run:  python benchmarks/bench_robot.py
Prints a table (best of 3, milliseconds); never asserts on time.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time

from timing import best_of


def main() -> None:
    from rebo_fold.assembly.bom import build_bom
    from rebo_fold.assembly.checks import robot_checks
    from rebo_fold.assembly.plates import plate_layout, tabbed_patterns
    from rebo_fold.assembly.preview import assembly_parts
    from rebo_fold.assembly.pulley import pulley_mesh
    from rebo_fold.assembly.robot import RobotSpec
    from rebo_fold.formats.drawing import plate_drawing
    from rebo_fold.formats.dxf import drawing_to_dxf
    from rebo_fold.formats.layers import PROFILES
    from rebo_fold.formats.robot_preview import glb_bytes, preview_png
    from rebo_fold.formats.svg import drawing_to_svg
    from rebo_fold.jobs import robot as robot_job

    robot = RobotSpec()
    patterns = tabbed_patterns(robot)
    plates = {n: plate_layout(robot, n, patterns) for n in ("bottom", "top")}
    pulley = pulley_mesh(robot.params.pulley_radius, robot.pulley)
    parts = assembly_parts(robot, patterns, plates, pulley)
    stages = [
        ("tabbed patterns (2 layers)", lambda: tabbed_patterns(robot)),
        ("plate layouts (2)", lambda: [plate_layout(robot, n, patterns) for n in ("bottom", "top")]),
        ("plate SVG + DXF (2)", lambda: [(drawing_to_svg(plate_drawing(p), PROFILES["laser"]),
                                          drawing_to_dxf(plate_drawing(p), PROFILES["laser"]))
                                         for p in plates.values()]),
        ("consistency checks", lambda: robot_checks(robot, plates, patterns)),
        ("pulley solid (manifold3d)", lambda: pulley_mesh(robot.params.pulley_radius, robot.pulley)),
        ("bill of materials", lambda: build_bom(robot, patterns, plates, float(pulley.volume))),
        ("assembly parts", lambda: assembly_parts(robot, patterns, plates, pulley)),
        ("assembly GLB", lambda: glb_bytes(parts)),
        ("assembly PNG", lambda: preview_png(parts)),
        ("all files in memory", lambda: robot_job(robot)),
    ]
    print(f"{'stage':<32}{'ms':>9}")
    for name, fn in stages:
        print(f"{name:<32}{best_of(fn) * 1e3:>9.1f}")
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rebo_fold", "robot", "--out", tmp, "--force"], check=True,
                       capture_output=True)
        print(f"{'rebo robot (fresh process)':<32}{(time.perf_counter() - t) * 1e3:>9.1f}")
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rebo_fold", "--help"], check=True, capture_output=True)
        print(f"{'rebo --help (fresh process)':<32}{(time.perf_counter() - t) * 1e3:>9.1f}")


if __name__ == "__main__":
    main()
