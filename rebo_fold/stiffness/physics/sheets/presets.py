"""The named sheets: the paper's calibrated synthetic paper and three lab sheets, a TOML file, or a Sheet.

Presets (moduli and their sources in docs/physics.md):

* ``synthetic-paper-8mil`` -- the paper's 8 mil (0.2 mm) polyester-coated
  synthetic paper; E and the crease constants are the least-squares fit of
  ``calibration_v1.json`` to the paper's law at the nominal E = 3 GPa
  (datasheets of polyester-based synthetic papers: 2-5 GPa);
* ``pet-film`` -- biaxially oriented PET (Mylar-type), 0.25 mm;
* ``card-300gsm`` -- 300 g/m^2 folding boxboard, 0.40 mm, machine-direction
  modulus (paperboard is orthotropic: a single E is a simplification);
* ``polyimide-film`` -- Kapton HN-type polyimide, 0.125 mm.

The three lab sheets take their crease constants from the paper's calibration
(crease width in thicknesses, crease factor): creases folded the same way.
"""

from __future__ import annotations

from pathlib import Path

from ....errors import SpecError
from .sheet import Sheet


def _calibrated_paper_sheet() -> Sheet:
    from .calibration import load_fit

    return load_fit().sheet


# Datasheet/handbook values (E MPa, nu, t mm, kg/m^3); see docs/physics.md for sources and uncertainty.
_MATERIALS = {
    "pet-film": (4500.0, 0.38, 0.25, 1390.0, "biaxially oriented PET film, tensile modulus 4-5 GPa (datasheets)"),
    "card-300gsm": (5000.0, 0.30, 0.40, 750.0, "folding boxboard, MD modulus 4-7 GPa (paper-physics handbooks)"),
    "polyimide-film": (2500.0, 0.34, 0.125, 1420.0, "Kapton HN-type polyimide, 2.5 GPa at 23 C (datasheet)"),
}
PRESETS = ("synthetic-paper-8mil", *_MATERIALS)
DEFAULT_SHEET = "synthetic-paper-8mil"


def sheet_preset(name: str) -> Sheet:
    """A preset sheet.  The paper's sheet carries the fitted crease constants; the others carry the
    same crease *description* -- crease width in sheet thicknesses and crease factor -- i.e. creases
    folded the same way, an assumption until that sheet is calibrated."""
    if name == "synthetic-paper-8mil":
        return _calibrated_paper_sheet()
    if name not in _MATERIALS:
        raise SpecError("sheet", f"= {name!r} is not a preset sheet", "one of " + ", ".join(PRESETS))
    E, nu, t, rho, source = _MATERIALS[name]
    paper = _calibrated_paper_sheet()
    return Sheet(E_MPa=E, nu=nu, thickness=t, crease_width=paper.crease_width / paper.thickness * t,
                 crease_factor=paper.crease_factor, density=rho, name=name,
                 source=source + "; crease constants transferred from the paper's calibration")


def load_sheet(path: str | Path) -> Sheet:
    """A sheet from a TOML file: ``E_MPa`` (or ``E_GPa``), ``nu``, ``thickness``, ``crease_width``,
    optional ``crease_factor``, ``density`` (kg/m^3) or ``grammage_gsm``, ``end_compliance_mm_per_N``,
    ``crease_relaxation``, ``crease_yield_deg``, ``crease_softening``, ``name``, and what ``rebo calibrate``
    writes of its fit (``calibration_cone_angles_deg``, ``calibration_relative_sigma``,
    ``calibration_loading``)."""
    from ....tomlfile import read_toml, table

    path = Path(path)
    data = read_toml(path, "--sheet", "a preset name or a .toml file")
    data = dict(table(data["sheet"], "sheet", "a [sheet] table with E_MPa, nu, thickness") if "sheet" in data
                else data)
    name = str(data.pop("name", path.stem))
    source = data.pop("source", str(path))
    sheet = Sheet.from_mapping(data, name=name)
    return sheet.replace(source=str(source))


def resolve_sheet(sheet: Sheet | str | Path | None) -> Sheet:
    """A Sheet from a Sheet, a preset name, a TOML path or None (the default preset)."""
    if sheet is None:
        return sheet_preset(DEFAULT_SHEET)
    if isinstance(sheet, Sheet):
        return sheet
    text = str(sheet)
    if text in PRESETS:
        return sheet_preset(text)
    if text.endswith(".toml") or Path(text).is_file():
        return load_sheet(text)
    raise SpecError("sheet", f"= {text!r} is neither a preset nor a TOML file", "one of " + ", ".join(PRESETS))
