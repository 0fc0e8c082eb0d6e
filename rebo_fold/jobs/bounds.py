"""Work bounds: estimate a job's work before doing it, and refuse what would not finish on a laptop.

Each bound says what it counts, the limit, about how long the limit takes on a
2-core machine (benchmarks/), and which flag lowers the count.  ``allow_large``
(``--allow-large`` on the CLI; never on the server) lifts every bound.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import SpecError


class WorkTooLarge(SpecError):
    """A request whose estimated work is beyond its bound.  ``str()`` says it in the CLI's words (its
    flags and ``--allow-large``); ``field_message`` in the field names a TOML file or the server uses,
    where no bound is lifted."""

    def __init__(self, parameter: str, message: str, field_message: str, feasible: str | None = None):
        super().__init__(parameter, message, feasible)
        self.field_message = field_message


@dataclass(frozen=True)
class Bound:
    what: str            # what is counted, e.g. "pattern cells (sides x layers, all parts)"
    limit: int
    cost: str            # what the limit costs, e.g. "about 8 s and 35 MB"
    parameter: str       # the value to change (as a job names it; the CLI shows its flag)
    remedy: str          # what to change, in the CLI's words
    fields: str          # the same in field names (a TOML file, the server)

    def check(self, count: float, allow_large: bool = False, example: str | None = None) -> None:
        if allow_large or count <= self.limit:
            return
        asks = (f"asks for {count:,.0f} {self.what}, more than the {self.limit:,} this command does "
                f"({self.cost} at the limit)")
        raise WorkTooLarge(self.parameter, f"{asks}; {self.remedy}, or pass --allow-large to run it anyway",
                           f"{asks}; {self.fields}", example)


# Each cost is measured at the limit by benchmarks/bench_bounds.py on a 2-core machine.
# pattern cells: one grid cell is one face of a half-layer column
PATTERN_CELLS = Bound("pattern cells (sides x layers, summed over the parts)", 20000, "about 9 s and 34 MB",
                      "n_layers", "use fewer --layers or --sides", "use fewer n_layers or n_sides")
PERFORATION_DASHES = Bound("perforation dashes", 300000, "about 13 s and 41 MB", "perforation",
                           "use longer --perforate cuts and bridges", "use longer perforation_mm cuts and bridges")
FOLD_CELLS = Bound("folded cells (sides x layers, summed over the parts)", 5000, "about 15 s", "n_layers",
                   "use fewer --layers or --sides", "use fewer n_layers or n_sides")
# the cutter's sheets: a tiled page takes about 0.1 s; nesting thousands of copies takes long too
TILED_PAGES = Bound("tiled PDF pages (per sheet of each material)", 150, "about 16 s", "formats",
                    "use a smaller --bed or larger --paper, or leave tiled out of --format",
                    "use a smaller bed or larger paper, or leave tiled out of formats")
BUILD_PARTS = Bound("part copies to nest", 1000, "about 20 s", "count", "use a lower --count", "use a lower count")
# the juggler: bounces, the workspace mesh and trajectory samples (a CSV row is about 105 bytes)
JUGGLE_BOUNCES = Bound("bounces", 10000, "about 10 s", "bounces", "use fewer --bounces", "use fewer bounces")
WORKSPACE_CELLS = Bound("workspace mesh cells (6 faces x resolution^2)", 6 * 200 ** 2, "about 3 s and 34 MB",
                        "mesh_resolution", "use a lower --mesh-resolution", "use a lower mesh_resolution")
TRAJECTORY_SAMPLES = Bound("trajectory samples (duration x rate)", 200000, "about 1 s and 21 MB of CSV",
                           "rate", "use a lower --rate, --cycles or --period", "use a lower rate, cycles or period")


# the physics shell model: DOFs of every mesh a request solves (levels x layers of the design); the
# 8-layer specimen at level 6 is 158,472 DOFs, 7.5 s condensed and 15 s direct (benchmarks/bench_physics.py),
# so the cost at the limit is scaled from there, not measured
PHYSICS_DOFS = Bound("shell-model DOFs (mesh nodes x 6, summed over the levels and layers solved)", 400000,
                     "about 30 s", "level", "use a lower --level, fewer --layers or --sides",
                     "use a lower level, fewer n_layers or n_sides")


# the nonlinear path: each Newton iteration differentiates every element and factorises the tangent;
# one layer at level 2 (about 7,600 DOFs) takes about a minute to the solid
PATH_DOFS = Bound("path-following shell DOFs (mesh nodes x 6 of the layer spec)", 40000, "about 10 minutes",
                  "path_level", "use a lower --path-level or fewer --layers",
                  "use a lower path_level or fewer n_layers")


def path_dofs(design, level: int) -> int:
    from ..stiffness.physics.layer.mesh import estimate_nodes

    specs = design.parts().values() if hasattr(design, "parts") else [design]
    return sum(6 * estimate_nodes(s, level) for s in specs)


def physics_dofs(design, model) -> int:
    """DOFs the physics model solves for ``design`` (0 for another model), estimated from the mesh layout."""
    levels = getattr(model, "solve_levels", None)
    if levels is None:
        return 0
    from ..stiffness.physics.layer.mesh import estimate_nodes

    specs = design.parts().values() if hasattr(design, "parts") else [design]
    return sum(6 * estimate_nodes(s, level, seam=model.seam) for s in specs for level in levels())


def cells(design) -> int:
    """Grid cells of every layer of a design (``n_sides x n_layers`` each)."""
    specs = design.parts().values() if hasattr(design, "parts") else [design]
    return sum(s.n_sides * s.n_layers for s in specs)


def perforation_dashes(design, perforation: tuple[float, float] | None) -> float:
    """An upper estimate of the dashes a perforated score set makes (every crease length / period)."""
    if perforation is None:
        return 0.0
    cut, bridge = perforation
    total = 0.0
    for s in (design.parts().values() if hasattr(design, "parts") else [design]):
        g = s.geometry
        # per cell at most: two horizontal creases of a column width and two slanted ones of about l1
        per_cell = 2.0 * g.column_width + 4.0 * g.l1
        total += s.n_sides * s.n_layers * 2 * per_cell / (cut + bridge) + s.n_sides * s.n_layers * 4
    return total


# a sweep: its table holds every design, and its solves are estimated before any is run (jobs.sweep)
SWEEP_POINTS = Bound("designs in the study", 1_000_000, "a table of about 200 MB", "grid",
                     "use fewer values per --grid or a smaller --sample", "use fewer values or a smaller sample")
SWEEP_SECONDS = Bound("estimated seconds of solving on the cluster's cores", 3600, "an hour", "grid",
                      "use fewer designs, a lower --level or more workers (--scheduler)",
                      "use fewer designs or a lower level")
