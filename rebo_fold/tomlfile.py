"""Reading a user's TOML file: one reader for specs, projects, sheets and calibrations.

A file is checked before any field is read: it must be a readable regular
file of at most ``MAX_BYTES``, valid UTF-8 TOML, and nested at most
``MAX_DEPTH`` tables or arrays deep (the deepest file this toolkit reads, a
project's ``[parts.options.outer]``, is 3).  Deeper input is refused with one
line instead of Python's RecursionError, whatever builds the depth: nested
arrays, inline tables or dotted keys.
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path
from typing import Any

from .errors import SpecError

MAX_DEPTH = 16
MAX_BYTES = 1 << 20            # 1 MiB: a spec is a few hundred bytes, a large project a few kB
DEPTH_EXAMPLE = f"at most {MAX_DEPTH} nested tables or arrays"


class InputFileError(OSError):
    """A named input file the file system will not give us (exit 1 where the environment is at fault)."""


def read_toml(path: str | Path, parameter: str, example: str = "a path to a .toml file") -> dict[str, Any]:
    """The parsed table of a TOML file, refused with a SpecError (or InputFileError) in one line."""
    import tomllib

    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise SpecError(parameter, f"file {path} not found", example) from None
    except OSError as exc:
        raise InputFileError(exc.errno, f"cannot read {path}: {exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise SpecError(parameter, f"{path} is not a regular file", example)
    if info.st_size > MAX_BYTES:
        raise SpecError(parameter, f"{path} is {info.st_size} bytes, more than the {MAX_BYTES} a TOML input may be",
                        example)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise InputFileError(exc.errno, f"cannot read {path}: {exc.strerror}") from None
    if len(raw) > MAX_BYTES:          # a file that lies about its size (/proc, a pipe)
        raise SpecError(parameter, f"{path} holds more than the {MAX_BYTES} bytes a TOML input may be", example)
    try:
        text = raw.decode("utf-8")
        if _deepest_key(text) > MAX_DEPTH:    # before the parser, which spends gigabytes on a long dotted key
            raise SpecError(parameter, f"{path} is nested deeper than {MAX_DEPTH} levels", DEPTH_EXAMPLE)
        data = tomllib.loads(text)
    except UnicodeDecodeError:
        raise SpecError(parameter, f"{path} is not UTF-8 text", example) from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(parameter, f"{path} is not valid TOML ({exc})", example) from None
    except RecursionError:
        raise SpecError(parameter, f"{path} is nested deeper than {MAX_DEPTH} levels", DEPTH_EXAMPLE) from None
    check_depth(data, parameter, str(path))
    return data


_STRING = re.compile(r'"(?:[^"\\\n]|\\.)*"|\'[^\'\n]*\'')
_DOTTED = re.compile(r"[A-Za-z0-9_-]+(?:[ \t]*\.[ \t]*[A-Za-z0-9_-]+)+")


def _deepest_key(text: str) -> int:
    """The most parts of a dotted key in ``text`` (strings read as one part): a bound checked on the text."""
    bare = _STRING.sub("s", text)
    return max((m.group(0).count(".") + 1 for m in _DOTTED.finditer(bare)), default=1)


def check_depth(data: Any, parameter: str, where: str = "the input") -> None:
    """Refuse tables and arrays nested deeper than MAX_DEPTH (walked without recursion)."""
    stack = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, dict):
            children = list(value.values())
        elif isinstance(value, list):
            children = value
        else:
            continue
        if depth >= MAX_DEPTH:
            raise SpecError(parameter, f"{where} is nested deeper than {MAX_DEPTH} levels", DEPTH_EXAMPLE)
        stack.extend((child, depth + 1) for child in children)


def table(value: Any, name: str, example: str) -> dict[str, Any]:
    """``value`` if it is a table, else a refusal naming it (``spring = 5`` is not a [spring] table)."""
    if not isinstance(value, dict):
        raise SpecError(name, f"must be a table, not {type_name(value)}", example)
    return value


def type_name(value: Any) -> str:
    """How a TOML (or JSON) value is called in a refusal."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return f"the number {value!r}"
    if isinstance(value, str):
        return f"the string {value[:40]!r}"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return type(value).__name__


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string: quotes, backslashes and control characters escaped, every other
    character as it is (TOML has no surrogate-pair escapes, so an emoji is written, not escaped)."""
    short = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}
    return '"' + "".join(short.get(c) or (f"\\u{ord(c):04X}" if ord(c) < 0x20 or ord(c) == 0x7F else c)
                         for c in text) + '"'

