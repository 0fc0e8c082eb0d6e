"""Time the folded mesh and the printable solid (prints a table; never a test).

    python benchmarks/bench_fold3d.py [--repeat N]

Rows: the juggler double spring (both layers), and single layers of
12 sides x 40 layers and 24 sides x 200 layers.  "mesh" is ``fold`` (rest
state + trimesh), "solid" is ``solidify`` (prisms + manifold3d union),
"export mesh" the float32-safe triangle mesh the STL/3MF writers use.
"""

from __future__ import annotations

import argparse

from timing import timed

from rebo_fold.fold3d import fold, solidify
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec


def _designs():
    yield "juggler (double)", preset("juggler")
    yield "12 x 40", ReboSpec(n_sides=12, n_layers=40, cone_angle=45, base_side=20, tuck=4)
    yield "24 x 200", ReboSpec(n_sides=24, n_layers=200, cone_angle=45, base_side=20, tuck=4)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    _ = solidify(fold(ReboSpec(n_layers=1)).layers).mesh      # warm up imports
    print(f"{'design':<18}{'faces':>8}{'mesh s':>9}{'solid s':>9}{'export s':>10}{'total s':>9}"
          f"{'us/face':>9}{'vol/(A t)':>11}")
    for name, design in _designs():
        repeat = args.repeat if "200" not in name else 1
        t_mesh, folded = timed(lambda design=design: fold(design), repeat)
        _ = folded.mesh
        faces = sum(len(layer.pattern.faces_vertices) for layer in folded.layers)
        # a fresh fold each time: solids are cached per folded layer
        t_solid, solid = timed(lambda design=design: solidify(fold(design).layers), repeat)
        t_solid = max(t_solid - t_mesh, 0.0)
        t_export, _ = timed(lambda design=design: solidify(fold(design).layers).mesh, 1)
        t_export = max(t_export - t_solid - t_mesh, 0.0)
        total = t_mesh + t_solid
        print(f"{name:<18}{faces:>8}{t_mesh:>9.3f}{t_solid:>9.3f}{t_export:>10.3f}{total:>9.3f}"
              f"{1e6 * total / faces:>9.1f}{solid.volume / solid.expected_volume:>11.4f}")


if __name__ == "__main__":
    main()
