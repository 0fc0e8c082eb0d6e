"""Fold the paper's springs in 3D, write their previews for docs/fold3d.md, and print their numbers.

    python examples/fold3d.py            # writes docs/img/fold3d-*.png

Everything shown in docs/fold3d.md comes from this script.
"""

from __future__ import annotations

from pathlib import Path

from rebo_fold.fold3d import check_self_contacts, fold, measurements, solidify
from rebo_fold.fold3d.mesh import strain_note
from rebo_fold.formats import render
from rebo_fold.formats.text import format_measurements
from rebo_fold.outputs import atomic_write
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec

IMG = Path(__file__).resolve().parent.parent / "docs" / "img"


def main() -> None:
    juggler = fold(preset("juggler"))
    images = {
        "fold3d-juggler.png": (juggler, {}),
        "fold3d-juggler-sections.png": (juggler, {"views": ("cut-away", "sections"), "size": 4.0}),
        "fold3d-specimen-30.png": (fold(preset("specimen-30")), {"views": ("isometric", "side", "top")}),
        "fold3d-square-tuck0.png": (fold(ReboSpec(n_sides=4, n_layers=4, cone_angle=55, base_side=20, tuck=0)),
                                    {"views": ("isometric", "top", "sections")}),
    }
    for name, (folded, options) in images.items():
        atomic_write(IMG / name, render(folded, "png3d", **options))
        print(f"wrote {IMG / name}")

    solid = solidify(juggler.layers)
    print(format_measurements(measurements(juggler, solid)))
    print(f"solid: {solid.bodies} bodies, volume {solid.volume:.0f} mm^3 = "
          f"{solid.volume / solid.expected_volume:.3f} x sheet area x thickness")
    for layer in juggler.layers:
        contacts = check_self_contacts(layer)
        print(f"{layer.part}: {strain_note(layer)}; {contacts.intended_plies} coincident ply pairs "
              f"(fins, tab), {len(contacts.crossings)} crossings")
    paper = fold(preset("specimen-30").replace(theta_rule="paper"))
    print(f"specimen-30 drawn with the paper's theta: {strain_note(paper)}")


if __name__ == "__main__":
    main()
