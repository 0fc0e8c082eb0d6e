"""Does the Hookean share depend on how unevenly hand-folded layers give way?

    python examples/strength_spread.py       # table on stdout, about 5 minutes

The paper's virtual test (``protocol.virtual_test``) of the law's 25 and 45 deg 8-layer specimens, with the
units' strengths spread evenly over +-spread/2 (the default is 0.04): v1 (elastic creases, the packaged
calibration) on the first loading and v2 (worked creases, ``examples/sheets/synthetic-paper-worked-v2.toml``)
on the second.  Each specimen's unit path is solved once and chained at every spread.
"""

from __future__ import annotations

from pathlib import Path

SHEET = Path(__file__).resolve().parent / "sheets" / "synthetic-paper-worked-v2.toml"
SPREADS = (0.0, 0.04, 0.2, 0.5)


def main() -> None:
    from rebo_fold.stiffness.physics.lab.protocol import virtual_test
    from rebo_fold.stiffness.physics.model import PhysicsModel
    from rebo_fold.stiffness.physics.sheets.calibration import specimen
    from rebo_fold.stiffness.physics.sheets.presets import load_sheet

    models = {"v1 elastic, first loading": (PhysicsModel(), 1),
              "v2 worked, second loading": (PhysicsModel(sheet=load_sheet(SHEET)), 2)}
    print("| model | beta (deg) | spread | K (N/m) | Hookean share | units that gave way |")
    print("| --- | ---: | ---: | ---: | ---: | --- |")
    for label, (model, cycle) in models.items():
        for beta in (25.0, 45.0):
            for spread in SPREADS:
                vt = virtual_test(specimen(beta), model, spread=spread, cycle=cycle)
                print(f"| {label} | {beta:g} | +-{spread / 2:.0%} | {vt.fit.slope:.1f} | {vt.fit.fraction:.1%} | "
                      f"{vt.stopped} |", flush=True)


if __name__ == "__main__":
    main()
