"""Draw the pictures of docs/pattern.md with the toolkit itself.

Run from the repository root:  python examples/pattern_figures.py
It also shows the Python API: a preset, a spec, a pattern and its exports.
"""

from __future__ import annotations

from pathlib import Path

from rebo_fold.formats import render
from rebo_fold.formats.figures import parameter_figure
from rebo_fold.outputs import atomic_write
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec

IMG = Path(__file__).resolve().parent.parent / "docs" / "img"


def main() -> None:
    juggler = preset("juggler")
    atomic_write(IMG / "parameters.png", parameter_figure(juggler.outer))
    for name, spec in juggler.parts().items():
        atomic_write(IMG / f"pattern-juggler-{name}.png", render(build_pattern(spec), "png", dpi=90))
    paper_35 = ReboSpec.from_paper(20, 6, cone_angle=35)
    atomic_write(IMG / "pattern-specimen-35.png", render(build_pattern(paper_35), "png", dpi=90))
    print(f"wrote figures to {IMG}")


if __name__ == "__main__":
    main()
