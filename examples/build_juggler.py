"""Build the paper's juggler: every fabrication file, and the pictures of docs/robot-build.md.

Run from the repository root:  python examples/build_juggler.py [OUT_DIR]
It writes the same files as ``rebo robot --out OUT_DIR`` (default build/juggler),
then the docs' figures into docs/img/ and prints the bill of materials.
It also shows the Python API behind the command.
"""

from __future__ import annotations

import sys
from pathlib import Path

from rebo_fold import jobs
from rebo_fold.assembly.bom import build_bom
from rebo_fold.assembly.plates import plate_layout, tabbed_patterns
from rebo_fold.assembly.preview import assembly_parts
from rebo_fold.assembly.pulley import pulley_mesh
from rebo_fold.assembly.robot import RobotSpec
from rebo_fold.formats.bom import bom_markdown
from rebo_fold.formats.drawing import Drawing, build_drawing, plate_drawing
from rebo_fold.formats.png import render_png
from rebo_fold.formats.robot_preview import preview_png
from rebo_fold.outputs import atomic_write, write_result

ROOT = Path(__file__).resolve().parent.parent
IMG = ROOT / "docs" / "img"


def spring_png(pat, dpi: int = 90) -> bytes:
    """The tabbed pattern as drawn for the laser (mountain red, valley blue, cut black)."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure

    drawing = build_drawing(pat, "laser")
    colours = {"cut": "#000000", "mountain": "#d62728", "valley": "#1f5fd6", "glue": "#ff8c00"}
    scale = 7.0 / max(drawing.width, drawing.height)
    fig = Figure(figsize=(drawing.width * scale, drawing.height * scale))
    ax = fig.add_axes([0, 0, 1, 1])
    for op, colour in colours.items():
        segs = [list(p.points) + ([p.points[0]] if p.closed else []) for p in drawing.paths if p.op.value == op]
        ax.add_collection(LineCollection(segs, colors=colour, linewidths=0.7,
                                         linestyles="dotted" if op == "glue" else "solid"))
    ax.set_xlim(0, drawing.width)
    ax.set_ylim(0, drawing.height)
    ax.set_aspect("equal")
    ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def side_by_side(drawings: list[Drawing]) -> Drawing:
    """One picture of several drawings, left to right (each moved, never turned)."""
    from dataclasses import replace

    paths, circles, texts, x = [], [], [], 0.0
    for d in drawings:
        paths += [replace(p, points=p.points + (x, 0.0)) for p in d.paths]
        circles += [replace(c, centre=(c.centre[0] + x, c.centre[1])) for c in d.circles]
        texts += [replace(t, x=t.x + x) for t in d.texts]
        x += d.width
    return Drawing(x, max(d.height for d in drawings), paths, texts, "plates", "plates", circles=circles)


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "juggler"
    robot = RobotSpec()                                  # d = 35 mm, r_p = 10 mm, the juggler preset
    manifest = write_result(jobs.robot(robot), out, force=True)
    print(f"wrote {manifest}")

    patterns = tabbed_patterns(robot)                    # outer and inner layer, with mounting tabs
    plates = {n: plate_layout(robot, n, patterns) for n in ("bottom", "top")}
    pulley = pulley_mesh(robot.params.pulley_radius, robot.pulley)
    atomic_write(IMG / "robot-assembly.png", preview_png(assembly_parts(robot, patterns, plates, pulley)))
    atomic_write(IMG / "robot-plates.png", render_png(side_by_side([plate_drawing(p) for p in plates.values()]),
                                                      dpi=90))
    atomic_write(IMG / "robot-spring-outer-tabs.png", spring_png(patterns["outer"]))
    atomic_write(IMG / "robot-spring-inner-tabs.png", spring_png(patterns["inner"]))
    print(f"wrote figures to {IMG}\n")
    print(bom_markdown(build_bom(robot, patterns, plates, float(pulley.volume))))


if __name__ == "__main__":
    main()
