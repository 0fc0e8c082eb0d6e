"""The ``rebo`` command line.  It only parses, calls and reports.

Each command module registers its commands on ``app`` and imports the heavy
computing modules inside the command functions, so ``rebo --help`` and
``rebo --version`` never load trimesh, manifold3d, scipy or matplotlib.
"""

from __future__ import annotations

import sys
from typing import Annotated, Optional

import typer
from typer.core import TyperGroup

from .. import __version__
from ..errors import SpecError


class UserError(Exception):
    """Bad input found by the CLI itself (paths, formats, conflicting flags)."""


class _ReboGroup(TyperGroup):
    """Turns every user error into one line on stderr and exit code 2."""

    def invoke(self, ctx):
        try:
            from typer._click import exceptions  # newer typer ships its own click
        except ImportError:  # pragma: no cover
            from click import exceptions  # type: ignore[no-redef]
        BadParameter, UsageError = exceptions.BadParameter, exceptions.UsageError

        from ..outputs.write import OutputError

        try:
            return super().invoke(ctx)
        except (SpecError, UserError, OutputError, FileExistsError) as exc:
            typer.echo(f"rebo: error: {exc}", err=True)
            raise typer.Exit(2) from None
        except BadParameter as exc:        # typer's parsing of one flag: name the flag first, as ours do
            typer.echo(f"rebo: error: {_bad_parameter(exc)}".replace("\n", " "), err=True)
            raise typer.Exit(2) from None
        except UsageError as exc:          # typer's own parsing: keep it to one line too
            typer.echo(f"rebo: error: {exc.format_message()}".replace("\n", " "), err=True)
            raise typer.Exit(2) from None


def _bad_parameter(exc) -> str:
    """``--kind: 'triple' is not one of 'single', 'double', 'both'`` (the flag, then what is wrong)."""
    param = exc.param
    names = getattr(param, "opts", None) or []
    hint = names[0] if names else (exc.param_hint if isinstance(exc.param_hint, str) else
                                   param.human_readable_name if param is not None else "value")
    message = str(exc.message).removeprefix("Value error, ").rstrip(".")
    return f"{hint}: {message}"


app = typer.Typer(
    cls=_ReboGroup,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    help="REBO origami springs: exact crease patterns, folded meshes, stiffness design and the juggler robot. "
         "Units: mm, N, s, degrees.",
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"rebo_fold {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[Optional[bool], typer.Option("--version", callback=_version, is_eager=True,
                                                    help="Print the version and exit.")] = None,
) -> None:
    """REBO origami springs from the command line."""


# Command modules register themselves on import (each keeps its imports lazy).
from . import (  # noqa: E402, F401
    build_cmds,
    fold_cmds,
    juggler_cmds,
    pattern_cmds,
    robot_cmds,
    serve_cmds,
    stiffness_cmds,
)


def main() -> None:
    app(prog_name="rebo")


if __name__ == "__main__":  # pragma: no cover
    main()
    sys.exit(0)
