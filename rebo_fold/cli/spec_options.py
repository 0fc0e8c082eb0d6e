"""Spec flags shared by every command that takes a REBO design.

A design comes from, in order: ``--spec FILE.toml`` or ``--preset NAME``
(default: the paper's juggler outer layer), then any spec flag overrides
it.  For a double-layer design only the flags both layers share may be
given; per-layer values go in a TOML file with [outer] and [inner] tables.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..errors import SpecError

PresetOpt = Annotated[Optional[str], typer.Option("--preset", help="Built-in design (see `rebo presets`).")]
SpecFileOpt = Annotated[Optional[Path], typer.Option("--spec", help="TOML spec file: a spring table, or outer and inner tables.",
                                                     exists=False, dir_okay=False)]
SidesOpt = Annotated[Optional[int], typer.Option("--sides", help="Polygon sides n_r (default 6).")]
LayersOpt = Annotated[Optional[int], typer.Option("--layers", help="Bellows layers n_l (default 8).")]
LayerHeightOpt = Annotated[Optional[float], typer.Option("--layer-height", help="Layer height dz, mm (default 10).")]
ConeAngleOpt = Annotated[Optional[float], typer.Option("--cone-angle", help="Cone angle beta, degrees (default 45).")]
BaseSideOpt = Annotated[Optional[float], typer.Option("--base-side", help="Larger polygon side, mm (default 20).")]
TuckOpt = Annotated[Optional[float], typer.Option("--tuck", help="Tuck width b, mm (default 5).")]
ThetaRuleOpt = Annotated[Optional[str], typer.Option("--theta-rule", help="exact (isometric) or paper (default exact).")]
ThicknessOpt = Annotated[Optional[float], typer.Option("--thickness", help="Sheet thickness, mm (default 0.2).")]
GlueTabOpt = Annotated[Optional[float], typer.Option("--glue-tab", help="Glue tab width, mm (default 6).")]

FLAG_NAMES = {
    "n_sides": "--sides", "n_layers": "--layers", "layer_height": "--layer-height",
    "cone_angle": "--cone-angle", "base_side": "--base-side", "tuck": "--tuck",
    "theta_rule": "--theta-rule", "thickness": "--thickness", "glue_tab": "--glue-tab",
}
PER_LAYER = ("cone_angle", "base_side", "tuck", "glue_tab")


def overrides(**flags: Any) -> dict[str, Any]:
    """The spec fields the user actually gave (flag value not None)."""
    return {k: v for k, v in flags.items() if v is not None}


def load_spec_file(path: Path):
    """A ReboSpec or DoubleSpec from TOML: top-level keys, a [spring] table, or [outer] + [inner]."""
    import tomllib

    from ..pattern.double import DoubleSpec
    from ..pattern.spec import ReboSpec

    if not path.is_file():
        raise SpecError("--spec", f"file {path} not found", "a path to a .toml file")
    try:
        data = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SpecError("--spec", f"{path} is not valid TOML ({exc})") from None
    if "outer" in data or "inner" in data:
        return DoubleSpec.from_dict(data)
    return ReboSpec.from_dict(data.get("spring", data))


def resolve(preset: str | None, spec_file: Path | None, changes: dict[str, Any]):
    """The design a command works on (ReboSpec or DoubleSpec), validated."""
    from ..pattern.double import DoubleSpec
    from ..pattern.presets import preset as get_preset
    from ..pattern.spec import ReboSpec

    if preset and spec_file:
        raise SpecError("--preset", "cannot be combined with --spec", "one of them")
    if spec_file:
        design = load_spec_file(spec_file)
    elif preset:
        design = get_preset(preset)
    else:
        design = ReboSpec(**changes)
        return design
    if isinstance(design, DoubleSpec):
        per_layer = [FLAG_NAMES[k] for k in changes if k in PER_LAYER]
        if per_layer:
            raise SpecError(per_layer[0], "sets one layer, but the design has two",
                            "a TOML spec file with [outer] and [inner] tables")
        return DoubleSpec(outer=design.outer.replace(**changes), inner=design.inner.replace(**changes))
    return design.replace(**changes)



def comma_list(text: str, known: tuple[str, ...], flag: str) -> list[str]:
    """The names of a comma list such as ``svg,dxf``, each checked against ``known``."""
    names = [f.strip().lower().lstrip(".") for f in text.split(",") if f.strip()]
    bad = [f for f in names if f not in known]
    if bad or not names:
        raise SpecError(flag, f"unknown value {bad[0] if bad else text!r}", "a comma list of " + ",".join(known))
    return list(dict.fromkeys(names))


def warn_specs(specs: dict[str, Any]) -> None:
    """Each part's spec warnings (e.g. buckling above 45 deg), one stderr line each."""
    for name, spec in specs.items():
        for w in spec.warnings():
            typer.echo(f"rebo: warning: {name}: {w}", err=True)


def check_output_file(path: Path, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """Refuse a single output file with the wrong suffix, a folder, or an existing file without --force."""
    from . import UserError

    if path.suffix.lower() not in suffixes:
        kinds = "/".join(x.lstrip(".").upper() for x in suffixes)
        raise UserError(f"{flag} {path}: the file is {kinds}; its name must end in {' or '.join(suffixes)}")
    if path.exists() and path.is_dir():
        raise UserError(f"{flag} {path} is a folder")
    if path.exists() and not force:
        raise FileExistsError(f"{path} exists; pass --force to overwrite")
