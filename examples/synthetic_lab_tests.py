"""Write a small synthetic lab data set for `rebo calibrate` (what its docs page runs).

    python examples/synthetic_lab_tests.py          # writes examples/lab_tests/n{1,2,4}.csv and .toml

Three 45 deg springs of the paper's specimen geometry (1, 2 and 4 layers), "measured" on a sheet 25 % stiffer
than the packaged one with ends of 0.5 mm/N: the model's virtual test with those constants, 0.3 mm of slack
before contact and 0.3 % force noise.  Synthetic, so `rebo calibrate` can be checked against known answers;
one file is laid out as a testing machine exports it (quoted names, a units row, kN, compression negative).
"""

from __future__ import annotations

from pathlib import Path

from rebo_fold.outputs import atomic_write
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.lab.calibrate import synthetic_record

FACTOR, ENDS = 1.25, 0.5
HERE = Path(__file__).resolve().parent / "lab_tests"


def main() -> None:
    for n in (1, 2, 4):
        spec = ReboSpec(cone_angle=45.0, tuck=6.0, n_layers=n)
        s, f = synthetic_record(spec, FACTOR, ENDS, seed=n)
        atomic_write(HERE / f"n{n}.toml", (f"# synthetic specimen: the paper's geometry at 45 deg, {n} layer(s)\n"
                                           f"[spring]\ncone_angle = 45.0\ntuck = 6.0\nn_layers = {n}\n").encode())
        if n == 2:
            rows = "".join(f'"{i * 0.1:.1f}","{-x:.4f}","{-y / 1000:.6f}"\n' for i, (x, y) in enumerate(zip(s, f)))
            text = '"Time","Extension","Load"\n"(s)","(mm)","(kN)"\n' + rows
        else:
            text = f"# synthetic test: factor {FACTOR}, ends {ENDS} mm/N\nstroke_mm,force_N\n" + "".join(
                f"{x:.4f},{y:.4f}\n" for x, y in zip(s, f))
        atomic_write(HERE / f"n{n}.csv", text.encode())
        print(HERE / f"n{n}.csv")


if __name__ == "__main__":
    main()
