"""Jobs of calibration from a lab's own tests: ``calibrate`` (curves in, a sheet file out) and
``calibration_plan`` (the cut files and job sheet of a kit whose tests identify the constants)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..outputs import JobResult, OutputSet
from ..validate import whole

KIT_BETAS = (25.0, 45.0)          # two cone angles ...
KIT_LAYERS = (2, 4, 8)            # ... and three layer counts: the ends are the intercept of 1/K against layers
KIT_SPEC: dict[str, Any] = dict(n_sides=6, layer_height=10.0, base_side=20.0, tuck=6.0)   # the paper's specimens


def _words(text: Any) -> list[Any]:
    """A comma list's words, stripped (a sequence's items likewise; one value as a list of it); the kernel
    checks them (``lab.check_fit``, ``lab.check_yields``, which name the option)."""
    items = text.split(",") if isinstance(text, str) else list(text) if isinstance(text, (list, tuple)) else [text]
    out = []
    for item in items:
        if isinstance(item, str):
            item = item.strip()
            if not item:                       # "10,,20": an empty word says nothing
                continue
        out.append(item)
    return out


def _fit_list(text: str | Sequence[str]) -> tuple[str, ...]:
    """``--fit``'s comma list, checked by the kernel (``lab.check_fit``)."""
    from ..stiffness.physics.lab.calibrate import check_fit

    return check_fit(tuple(_words(text)))


def calibrate(data: Sequence[Path], *, sheet: Any = None, fit: str | Sequence[str] = "modulus,ends",
              level: int = 1, name: str | None = None, plot: bool = False, progress=None, cycle: int = 1,
              yields: str | Sequence[float] | None = None) -> JobResult[Any]:
    """Fit the sheet's constants to force-stroke tests (``stiffness.physics.lab.calibrate``); the calibrated sheet is
    the file of role ``sheet`` (TOML, what ``--sheet FILE`` takes), with ``plot`` 1/K against layers (role
    ``plot``)."""
    from ..stiffness.physics.lab.calibrate import calibrate as fit_sheet
    from ..stiffness.physics.lab.calibrate import sheet_toml
    from ..stiffness.physics.lab.records import load_tests
    from ..units import STIFFNESS_UNITS

    if not data:
        raise SpecError("data", "no test files given", "rebo calibrate t1.csv t2.csv t3.csv, or --plan for a kit")
    fits = _fit_list(fit)
    level = whole(level, "path_level", 1, 6, example=1)
    tests = load_tests([(Path(p), spec_beside(Path(p))) for p in data])
    from ..stiffness.physics.lab.calibrate import check_yields
    from ..stiffness.physics.lab.protocol import MAX_CYCLE
    from ..stiffness.physics.lab.records import YIELDS

    cycle = whole(cycle, "cycle", 1, MAX_CYCLE, example=2)
    if yields is not None and "yield" not in fits:
        raise SpecError("yields", "is the grid of a fitted crease yield", "fit = modulus,yield")
    grid = check_yields(YIELDS if yields is None else _words(yields))
    cal = fit_sheet(tests, sheet, fit=fits, level=level, name=name or "lab-calibrated", progress=progress,
                    cycle=cycle, yields=grid)
    report = {"units": {**STIFFNESS_UNITS, "end_compliance": "mm/N", "E": "MPa"}, "calibration": cal.to_dict(),
              "formats": sorted({t.curve.format for t in tests})}
    out = OutputSet("calibrate")
    out.add("sheet.toml", sheet_toml(cal), role="sheet", bundle=False, format="toml", units="MPa, mm, mm/N")
    if plot:
        from ..formats.calibration_plot import calibration_png

        out.add("calibration.png", calibration_png(report), role="plot", bundle=False, format="png")
    return out.result(report, cal, cal.notes)


def spec_beside(path: Path):
    """The specimen's spec: the TOML file of the same name beside the data file."""
    from ..pattern.double import DoubleSpec
    from .inputs import load_spec_file

    toml = path.with_suffix(".toml")
    if not toml.is_file():
        raise SpecError("data", f"no spec beside {path}: write {toml.name} with the specimen's spec",
                        "cone_angle = 45 and n_layers = 8 in a [spring] table")
    spec = load_spec_file(toml)
    if isinstance(spec, DoubleSpec):
        raise SpecError("data", f"{toml} is a concentric pair: calibrate takes single springs (a pair's test "
                        "checks additivity, not the sheet)", "a [spring] table of one layer spec")
    return spec


def kit_specs(thickness: float = 0.2) -> dict[str, Any]:
    """The calibration kit: name -> ReboSpec (``KIT_BETAS`` x ``KIT_LAYERS`` of the paper's specimen)."""
    from ..pattern.spec import ReboSpec

    return {f"b{beta:g}-n{n}": ReboSpec(cone_angle=beta, n_layers=n, thickness=thickness, **KIT_SPEC)
            for beta in KIT_BETAS for n in KIT_LAYERS}


def calibration_plan(thickness: float = 0.2, progress=None, allow_large: bool = False) -> JobResult[Any]:
    """The kit's build bundle (nested cut files, job sheet), each specimen's spec TOML and a test plan."""
    from ..fabrication.project import project_from_dict
    from .fabricate import build

    specs = kit_specs(thickness)
    project = project_from_dict({
        "project": {"name": "calibration-kit"},
        "materials": {"paper": {"thickness": thickness}},
        "parts": [{"name": name, "count": 1, "material": "paper", "rotate": True,
                   "spec": {k: v for k, v in spec.to_dict().items() if k in (*KIT_SPEC, "cone_angle", "n_layers",
                                                                              "thickness")}}
                  for name, spec in specs.items()]})
    built = build(project, progress=progress, allow_large=allow_large)
    out = OutputSet("calibrate --plan")
    for f in built.files:
        out.add(f.path, f.data, role=f.role, bundle=f.bundle, **f.meta)
    for name, spec in specs.items():
        out.add(f"specimens/{name}.toml", _spec_toml(name, spec), format="toml", units="mm, deg")
    out.add("calibration-plan.md", _plan_text(specs), format="markdown", units="mm, N")
    report = {**built.report, "specimens": {n: s.to_dict() for n, s in specs.items()},
              "next": "fold each specimen, test it, save specimens/NAME.csv, then rebo calibrate specimens/*.csv"}
    return out.result(report, specs)


def _spec_toml(name: str, spec: Any) -> str:
    fields = {k: v for k, v in spec.to_dict().items() if isinstance(v, (int, float, str)) and not isinstance(v, bool)}
    from ..tomlfile import toml_string

    body = "\n".join(f"{k} = {v!r}" if not isinstance(v, str) else f"{k} = {toml_string(v)}" for k, v in fields.items())
    return (f"# calibration kit specimen {name}: its test goes beside this file as {name}.csv "
            "(stroke mm, force N)\n[spring]\n" + body + "\n")


def _plan_text(specs: dict[str, Any]) -> str:
    from ..stiffness.physics.lab.protocol import FORCE_LIMIT_N

    rows = "\n".join(f"| {n} | {s.cone_angle:g} | {s.n_layers} | {s.geometry.rest_length:.1f} |"
                     for n, s in specs.items())
    return f"""# Calibration kit: what to cut, test and record

Six springs of the paper's specimen geometry (a = 20 mm, b = 6 mm, dz = 10 mm, six sides) at two cone angles
and three layer counts. Two cone angles and three layer counts let `rebo calibrate` tell the sheet's modulus
from what your ends and mounting add: the ends are the intercept of 1/K against the number of layers.

| specimen | cone angle (deg) | layers | designed rest length (mm) |
| --- | ---: | ---: | ---: |
{rows}

1. Cut and fold every specimen from the same sheet as the springs you will design (the job sheet says how).
2. Measure and note each folded spring's rest length between flat plates before the test.
3. Compress it between flat platens at a steady 10 mm/min until the layers are stacked or the force passes
   {FORCE_LIMIT_N:g} N, recording stroke and force from first contact. Use the first compression of a fresh
   spring and, if you can, a second one: say which in the file name.
4. Export the record as CSV, either two columns `stroke_mm,force_N` or your machine's export with its
   Extension and Load columns and their units, and save it as `specimens/NAME.csv` beside `NAME.toml`.
5. Run `rebo calibrate specimens/*.csv --out my-sheet.toml`, then use `--sheet my-sheet.toml` with
   `rebo stiffness --model physics` and `rebo design --model physics`.
"""


__all__ = ["calibrate", "calibration_plan", "kit_specs"]
