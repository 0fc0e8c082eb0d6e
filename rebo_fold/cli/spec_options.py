"""The flags every command that takes a REBO design shares, said once.

A design comes from ``--spec FILE.toml`` or ``--preset NAME`` (default: the
paper's juggler outer layer), then any spec flag overrides it; see
``jobs.inputs.resolve_design``.  A command gets all of those flags, said once
here, by taking a ``design: DesignFlags`` parameter and the ``@takes_design``
decorator: a new spec field is one line of ``SPEC_FLAGS``.
"""

from __future__ import annotations

import functools
import inspect
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..pattern.spec import ThetaRule

PresetOpt = Annotated[Optional[str], typer.Option("--preset", help="Built-in design (see `rebo presets`).")]
SpecFileOpt = Annotated[Optional[Path], typer.Option(
    "--spec", help="TOML spec file: a spring table, or outer and inner tables.", exists=False, dir_okay=False)]
SidesOpt = Annotated[Optional[int], typer.Option("--sides", help="Polygon sides n_r (default 6).")]
LayersOpt = Annotated[Optional[int], typer.Option("--layers", help="Bellows layers n_l (default 8).")]
LayerHeightOpt = Annotated[Optional[float], typer.Option("--layer-height", help="Layer height dz, mm (default 10).")]
ConeAngleOpt = Annotated[Optional[float], typer.Option("--cone-angle", help="Cone angle beta, degrees (default 45).")]
BaseSideOpt = Annotated[Optional[float], typer.Option("--base-side", help="Larger polygon side, mm (default 20).")]
TuckOpt = Annotated[Optional[float], typer.Option("--tuck", help="Tuck width b, mm (default 5).")]
ThetaRuleOpt = Annotated[Optional[ThetaRule], typer.Option(
    "--theta-rule", help="Trapezoid rule: exact (isometric) or paper (default exact).")]
ThicknessOpt = Annotated[Optional[float], typer.Option("--thickness", help="Sheet thickness, mm (default 0.2).")]
GlueTabOpt = Annotated[Optional[float], typer.Option("--glue-tab", help="Glue tab width, mm (default 6).")]
ForceOpt = Annotated[bool, typer.Option("--force", help="Overwrite existing files.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar (none is shown when piped).")]
AllowLargeOpt = Annotated[bool, typer.Option("--allow-large", help="Run work beyond the size bounds (slow).")]


# (parameter, spec field, option): the spec flags of every command that takes a design, in --help's order
SPEC_FLAGS: tuple[tuple[str, str, Any], ...] = (
    ("sides", "n_sides", SidesOpt), ("layers", "n_layers", LayersOpt), ("layer_height", "layer_height", LayerHeightOpt),
    ("cone_angle", "cone_angle", ConeAngleOpt), ("base_side", "base_side", BaseSideOpt), ("tuck", "tuck", TuckOpt),
    ("theta_rule", "theta_rule", ThetaRuleOpt), ("thickness", "thickness", ThicknessOpt),
    ("glue_tab", "glue_tab", GlueTabOpt),
)


@dataclass(frozen=True)
class DesignFlags:
    """What a command was given of its design: ``--preset``, ``--spec`` and the spec fields set by a flag."""

    preset: str | None = None
    spec: Path | None = None
    fields: Mapping[str, Any] = field(default_factory=dict)     # spec field -> value, only the flags given

    def resolve(self) -> Any:
        """The design (a ReboSpec or DoubleSpec), validated; a SpecError naming the flag otherwise."""
        from ..jobs.inputs import resolve_design

        return resolve_design(self.preset, self.spec, dict(self.fields))


def takes_design(command: Callable[..., Any]) -> Callable[..., Any]:
    """Give ``command`` the design flags (``--preset``, ``--spec`` and ``SPEC_FLAGS``) where its ``design``
    parameter stands; it is called with ``design=DesignFlags(...)`` of what was typed."""
    signature = inspect.signature(command)
    hints = typing.get_type_hints(command, include_extras=True)     # resolved: every typer reads them so
    flags = [inspect.Parameter("preset", inspect.Parameter.KEYWORD_ONLY, default=None, annotation=PresetOpt),
             inspect.Parameter("spec", inspect.Parameter.KEYWORD_ONLY, default=None, annotation=SpecFileOpt)]
    flags += [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None, annotation=option)
              for name, _, option in SPEC_FLAGS]
    params: list[inspect.Parameter] = []
    for p in signature.parameters.values():
        params += flags if p.name == "design" else [
            p.replace(kind=inspect.Parameter.KEYWORD_ONLY, annotation=hints.get(p.name, p.annotation))]

    @functools.wraps(command)
    def run(**typed: Any) -> Any:
        given = {f: typed.pop(name) for name, f, _ in SPEC_FLAGS}
        flags_ = DesignFlags(typed.pop("preset"), typed.pop("spec"), {k: v for k, v in given.items() if v is not None})
        return command(design=flags_, **typed)

    run.__signature__ = signature.replace(parameters=params, return_annotation=hints.get("return", None))  # type: ignore[attr-defined]
    run.__annotations__ = {p.name: p.annotation for p in params} | {"return": hints.get("return", None)}
    return run
