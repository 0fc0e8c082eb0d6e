"""How the CLI words a refusal: one line, naming the flag the user typed.

Jobs and kernels name the value they check by its field (``cone_angle``), the
way a TOML file or the server names it; here that becomes the command's flag
(``--cone-angle``), in the message and in the value it suggests.  Exit codes:
2 for anything the user can fix by changing the command, 1 for faults of the
environment (permission denied, disk full).
"""

from __future__ import annotations

import errno
import re
from typing import Any

from ..errors import SpecError

# field -> the option name, where the flag is not the field with dashes
ALIASES = {"n_sides": "sides", "n_layers": "layers", "spring_stiffness": "stiffness", "perforation": "perforate",
           "tolerance_percent": "tolerance", "target": "stiffness", "min_stroke": "stroke", "formats": "format"}
ENVIRONMENT_FAULTS = (errno.EACCES, errno.EPERM, errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EIO)


def flags_of(command: Any) -> dict[str, str]:
    """Field name -> flag, for every long option of a click command."""
    out: dict[str, str] = {}
    for param in getattr(command, "params", []):
        for opt in getattr(param, "opts", []):
            if opt.startswith("--"):
                out[opt[2:].replace("-", "_")] = opt
    for field, name in ALIASES.items():
        if name in out and field not in out:
            out[field] = out[name]
    return out


def in_flag_terms(exc: SpecError, command: Any) -> SpecError:
    """The same refusal, naming ``command``'s flag instead of the field (and the field, if it differs)."""
    flags = flags_of(command)
    flag = flags.get(exc.parameter)
    if flag is None:
        return exc
    text = str(exc)[len(exc.parameter) + 2:]
    if exc.feasible and text.endswith(f"; try {exc.feasible}"):
        text = text[: -len(f"; try {exc.feasible}")]
    shown = flag if flag[2:].replace("-", "_") == exc.parameter else f"{flag} ({exc.parameter})"
    feasible = exc.feasible
    if feasible:
        for field, f in sorted(flags.items(), key=lambda kv: -len(kv[0])):
            feasible = re.sub(rf"(?<![\w.-]){re.escape(field)}(\s*=\s*|\s+)(?=[-\d\[(])", f"{f} ", feasible)
            feasible = re.sub(rf"(?<![\w.-]){re.escape(field)}(?=\s*(>=|<=|<|>|≤|≥))", f, feasible)
            # a named choice: "level = fast" -> "--level fast"
            feasible = re.sub(rf"(?<![\w.-]){re.escape(field)}\s*=\s*(?=[A-Za-z])", f"{f} ", feasible)
    return SpecError(shown, text, feasible)


# what to type for a required option or argument a user left out
REQUIRED_EXAMPLES = {"--stiffness": "--stiffness 1000", "KIND": "rebo trajectory circle"}


def bad_parameter(exc: Any) -> str:
    """``--kind: 'triple' is not one of 'single', 'double', 'both'`` (the flag, then what is wrong)."""
    param = exc.param
    names = getattr(param, "opts", None) or []
    hint = names[0] if names else (exc.param_hint if isinstance(exc.param_hint, str) else
                                   param.human_readable_name if param is not None else "value")
    if getattr(param, "param_type_name", "") == "argument":
        hint = str(param.name).upper()                       # KIND, as the usage line shows it
    if not exc.message:                                      # a required option or argument left out
        example = REQUIRED_EXAMPLES.get(hint)
        return f"{hint}: is required" + (f"; try {example}" if example else " (see the command's --help)")
    message = str(exc.message).removeprefix("Value error, ").rstrip(".")
    return f"{hint}: {message}"


def one_line(text: str) -> str:
    """``text`` with every control character (a newline in a path, say) written as an escape."""
    return "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)


def os_error(exc: OSError) -> tuple[str, int]:
    """One line and the exit code for a file-system error (1: the environment's fault, 2: the command's)."""
    from ..tomlfile import InputFileError

    code = 1 if exc.errno in ENVIRONMENT_FAULTS else 2
    if isinstance(exc, InputFileError):          # a file we were asked to read: its own words
        return exc.strerror or str(exc), code
    where = f" {exc.filename}" if exc.filename else ""
    reason = exc.strerror or str(exc)
    return f"cannot write{where}: {reason}", code
