"""What each work bound costs at its limit (jobs/bounds.py), and how fast a refusal is.

Run:  python benchmarks/bench_bounds.py
Each row runs the job at (about) its bound with ``allow_large=False`` -- so it
is accepted -- and prints the wall time and the bytes it made; the last column
times the refusal one step beyond the bound (an estimate, no work).
"""

from __future__ import annotations

import time

from timing import timed

from rebo_fold import jobs
from rebo_fold.errors import SpecError
from rebo_fold.fabrication.project import project_for_design
from rebo_fold.formats.drawing import DrawOptions
from rebo_fold.jobs import bounds
from rebo_fold.jobs.juggler import juggler_params
from rebo_fold.pattern.presets import preset
from rebo_fold.pattern.spec import ReboSpec


def refusal_ms(fn) -> float:
    t = time.perf_counter()
    try:
        fn()
    except SpecError:
        return (time.perf_counter() - t) * 1e3
    raise AssertionError("the step beyond the bound was accepted")


PERFORATED = DrawOptions(perforation=(0.1, 0.1))


def dash_layers() -> int:
    """The most layers of the default spring whose 0.1/0.1 mm perforation stays within the bound."""
    one = bounds.perforation_dashes(ReboSpec(n_layers=1), PERFORATED.perforation)
    return int(bounds.PERFORATION_DASHES.limit // one)


def big(layers: int) -> ReboSpec:
    return ReboSpec(n_sides=20, n_layers=layers, cone_angle=70, base_side=30, glue_tab=3)


def main() -> None:
    p = juggler_params()
    rows = [
        ("PATTERN_CELLS", "20 sides x 1000 layers", lambda: jobs.pattern(big(1000)),
         lambda: jobs.pattern(ReboSpec(n_sides=21, n_layers=1000, cone_angle=70, base_side=30, glue_tab=3))),
        ("PERFORATION_DASHES", f"6 sides x {dash_layers()} layers, 0.1/0.1 mm",
         lambda: jobs.pattern(ReboSpec(n_layers=dash_layers()), options=PERFORATED),
         lambda: jobs.pattern(ReboSpec(n_layers=dash_layers() + 1), options=PERFORATED)),
        ("FOLD_CELLS", "20 sides x 250 layers", lambda: jobs.fold(big(250), preview=False),
         lambda: jobs.fold(big(251), preview=False)),
        ("TILED_PAGES", "a 2800 x 2200 mm bed, 143 A4 pages", lambda: jobs.build(project_with(bed="2800x2200")),
         lambda: jobs.build(project_with(bed="3000x2400"))),
        ("BUILD_PARTS", "1,000 juggler outer sheets", lambda: jobs.build(copies(1000)),
         lambda: jobs.build(copies(1001))),
        ("JUGGLE_BOUNCES", "10,000 bounces", lambda: jobs.juggle(p, bounces=10000),
         lambda: jobs.juggle(p, bounces=10001)),
        ("WORKSPACE_CELLS", "resolution 200", lambda: jobs.workspace(p, mesh_resolution=200, bundle=True),
         lambda: jobs.workspace(p, mesh_resolution=201)),
        ("TRAJECTORY_SAMPLES", "200,000 samples", lambda: jobs.trajectory(p, "circle", period=2000, rate=100,
                                                                           csv=True),
         lambda: jobs.trajectory(p, "circle", period=2001, rate=100)),
    ]
    print(f"{'bound':<20}{'case':<32}{'limit':>10}{'run s':>8}{'MB':>7}{'refusal ms':>12}")
    for name, case, run, beyond in rows:
        t, result = timed(run, 1)
        mb = sum(len(f.data) for f in result.files) / 1e6
        print(f"{name:<20}{case:<32}{getattr(bounds, name).limit:>10,}{t:>8.1f}{mb:>7.1f}{refusal_ms(beyond):>12.1f}")


def copies(n: int):
    from dataclasses import replace

    project = project_for_design(preset("juggler-outer"), "bench", n)
    return replace(project, output=replace(project.output, formats=("svg",), jobsheet=False))


def project_with(bed: str):
    from dataclasses import replace

    project = project_for_design(preset("juggler-outer"), "bench", 1)
    machine = replace(project.machine, bed=bed)
    return replace(project, machine=machine, output=replace(project.output, formats=("tiled",), jobsheet=False))


if __name__ == "__main__":
    main()
