"""Juggler benchmarks: prints a table; never asserts on time.

    python benchmarks/bench_juggler.py

Targets: workspace volume to 4 significant digits in < 0.5 s; 1,000 bounces
of the juggling simulation in < 2 s.
"""

from __future__ import annotations

from timing import timed


def main() -> None:
    from rebo_fold.assembly.juggling import JugglingModel, simulate
    from rebo_fold.assembly.juggling_map import basin, fixed_point
    from rebo_fold.assembly.params import JugglerParams
    from rebo_fold.assembly.workspace import boundary_mesh, volume_quadrature

    params = JugglerParams()
    model = JugglingModel()
    simulate(model, 100.0, 2)                       # import scipy outside the timings
    rows = [
        ("workspace volume, Gauss-Legendre order 6", "< 0.5 s",
         *timed(lambda: f"{volume_quadrature(params, 6):.4g} mm^3")),
        ("workspace volume, Gauss-Legendre order 16", "< 0.5 s",
         *timed(lambda: f"{volume_quadrature(params, 16):.4g} mm^3")),
        ("workspace mesh volume, 32x32 per face", "-",
         *timed(lambda: f"{boundary_mesh(params, 32).volume:.4g} mm^3")),
        ("1,000 bounces (shot-1kg, p_com 12.5 mm)", "< 2 s",
         *timed(lambda: f"apex {simulate(model, 100.0, 1000).apexes[-1]:.4g} mm", repeat=1)),
        ("fixed point + slope", "-", *timed(lambda: f"apex {fixed_point(model).apex:.4g} mm")),
        ("basin sweep, 31 starts", "-",
         *timed(lambda: f"{basin(model).converged.mean():.0%} converge", repeat=1)),
    ]
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'target':>8}  {'time_s':>8}  result")
    for name, target, seconds, result in rows:
        print(f"{name:<{width}}  {target:>8}  {seconds:>8.4f}  {result}")


if __name__ == "__main__":
    main()
