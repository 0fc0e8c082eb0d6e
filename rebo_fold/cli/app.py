"""The ``rebo`` application: the typer app every command registers on, its one-line refusals and exit codes."""

from __future__ import annotations

import os
import sys
from typing import Annotated, Any, Optional

import typer
from typer.core import TyperGroup

from ..errors import SpecError
from ..version import __version__


def _flags_show_no_type() -> None:
    """Typer's help lists a plain switch as ``--force <bool>``, as if it took a value; show no type
    for switches (options that take no value).  Only the help text changes."""
    option = getattr(typer.core, "TyperOption", None)
    original = getattr(option, "display_type_rich", None)
    if option is None or original is None or getattr(original, "_rebo", False):
        return

    def display_type_rich(self: Any, ctx: Any) -> Any:
        if getattr(self, "is_flag", False) and self.metavar is None:
            return None
        return original(self, ctx)

    display_type_rich._rebo = True  # type: ignore[attr-defined]
    option.display_type_rich = display_type_rich


_flags_show_no_type()

MAX_COLUMNS = 500        # a terminal wider than this is a typo or an attack: help once padded 500 MB of spaces


def _sane_columns() -> None:
    """Clamp ``COLUMNS`` (which rich pads every help line to) to a width a terminal has."""
    text = os.environ.get("COLUMNS", "")
    if text.strip():
        try:
            width = int(text)
        except ValueError:
            width = 0
        if not 20 <= width <= MAX_COLUMNS:
            os.environ["COLUMNS"] = str(MAX_COLUMNS if width > MAX_COLUMNS else 80)


DEBUG_ON = ("1", "true", "yes", "on")       # what REBO_DEBUG turns debugging on with ("0", "" and the rest: off)


class UserError(Exception):
    """Bad input found by the CLI itself (paths, formats, conflicting flags)."""


class _ReboGroup(TyperGroup):
    """Turns every user error into one line on stderr and exit code 2 (1 for environment faults)."""

    _command: Any = None

    def main(self, *args: Any, **kwargs: Any) -> Any:
        _sane_columns()                      # before help or any refusal is laid out at that width
        return super().main(*args, **kwargs)

    def resolve_command(self, ctx: Any, args: Any) -> Any:
        name, cmd, rest = super().resolve_command(ctx, args)
        self._command = cmd                 # the command being run: its flags name the refusals
        # typer turns an empty path into '.', so an empty --out is caught here, in the words typed
        for flag, value in zip(rest, rest[1:] + [None]):
            if (flag == "--out" and value is not None and not value.strip()) or \
                    (flag.startswith("--out=") and not flag[6:].strip()):
                raise UserError("--out is empty; name a folder for the files, such as --out out/")
        return name, cmd, rest

    def invoke(self, ctx):
        try:
            from typer._click import exceptions  # newer typer ships its own click
        except ImportError:  # pragma: no cover
            from click import exceptions  # type: ignore[no-redef]
        BadParameter, UsageError = exceptions.BadParameter, exceptions.UsageError
        ours = (exceptions.ClickException, typer.Exit, typer.Abort)   # how typer itself ends or refuses

        from ..outputs.write import OutputError
        from .errors import bad_parameter, in_flag_terms, one_line, os_error

        def refuse(text: str, code: int = 2) -> typer.Exit:
            typer.echo(one_line(f"rebo: error: {text}"), err=True)
            return typer.Exit(code)

        try:
            return super().invoke(ctx)
        except SpecError as exc:
            raise refuse(str(in_flag_terms(exc, self._command))) from None
        except (UserError, OutputError, FileExistsError) as exc:
            raise refuse(str(exc)) from None
        except BadParameter as exc:        # typer's parsing of one flag: name the flag first, as ours do
            raise refuse(bad_parameter(exc)) from None
        except UsageError as exc:          # typer's own parsing: keep it to one line too
            raise refuse(exc.format_message()) from None
        except OSError as exc:             # the file system said no: permission, disk full, a file in the way
            line, code = os_error(exc)
            raise refuse(line, code) from None
        except ours:
            raise
        except Exception as exc:           # a defect of ours or a dependency's: one line, details in a file
            from .crash import EXIT_INTERNAL, internal_error_line

            if ctx.meta.get("rebo_debug") or os.environ.get("REBO_DEBUG", "").strip().lower() in DEBUG_ON:
                import traceback

                traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
            else:
                typer.echo(one_line(internal_error_line(exc, sys.argv[1:])), err=True)
            raise typer.Exit(EXIT_INTERNAL) from None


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
    ctx: typer.Context,
    version: Annotated[Optional[bool], typer.Option("--version", callback=_version, is_eager=True,
                                                    help="Print the version and exit.")] = None,
    debug: Annotated[bool, typer.Option("--debug", help="On an internal error, print the traceback "
                                        "instead of one line (also REBO_DEBUG=1).")] = False,
) -> None:
    """REBO origami springs from the command line."""
    ctx.meta["rebo_debug"] = debug
