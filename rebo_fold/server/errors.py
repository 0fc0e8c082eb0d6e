"""Every refusal as one JSON shape (HTTP 422), whoever found it: the toolkit or the request parser.

    {"parameter": "cone_angle", "field": "cone_angle_deg", "message": "= 5 deg leaves ...",
     "feasible": "cone_angle >= 27.3, or ...", "text": "cone_angle: = 5 deg leaves ...; try ...",
     "errors": [...]}

``text`` is the toolkit's own line, naming what was wrong as a job names it
(``parameter``: a spec field such as ``cone_angle``); ``cli_text`` is exactly
what the matching CLI command prints after ``rebo: error:`` (it names the
flag, ``--cone-angle``), when the app was made with the CLI's words
(``create_app(cli_words=...)``, as ``rebo serve`` does; the server never
imports the CLI), else null; ``field`` is where it sits in the request body, so a page
can point at it.
A request the parser refuses (a string for a number, NaN, a missing or
unknown field) gets the same shape, with the request's field as parameter.
"""

from __future__ import annotations

import re
from typing import Any

from fastapi import Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from ..errors import SpecError
from ..jobs.inputs import FLAG_NAMES
from .fields import BY_SPEC

UNIT_SUFFIXES = ("_mm", "_deg", "_N_per_m", "_N_m", "_percent")
FLAG_TO_SPEC = {flag: spec for spec, flag in FLAG_NAMES.items()}
# CLI flags and toolkit names whose request field is not the name plus a unit
RENAMED = {"stroke": "stroke_mm", "layers": "n_layers", "sides": "n_sides", "perforate": "perforation_mm",
           "perforation": "perforation_mm",
           "format": "formats", "stiffness": "stiffness_N_per_m", "tolerance": "tolerance_percent",
           "grid_step": "grid_step_deg", "d": "d_mm", "l_max": "l_max_mm", "l_min": "l_min_mm",
           "pulley_radius": "pulley_radius_mm", "torque_limit": "torque_limit_N_m", "max_cone_angle":
           "max_cone_angle_deg", "max_diameter": "max_diameter_mm", "kerf": "kerf_mm", "margin": "margin_mm",
           "gap": "gap_mm", "overlap": "overlap_mm", "mount": "mount_N_per_m"}


def field_of(parameter: str) -> str:
    """The request field a toolkit parameter or CLI flag names (``--cone-angle`` -> ``cone_angle_deg``)."""
    prefix, _, name = parameter.rpartition(".")
    if name in FLAG_TO_SPEC:
        name = FLAG_TO_SPEC[name]
    name = name.removeprefix("--").replace("-", "_")
    if name in BY_SPEC:
        name = BY_SPEC[name].api
    else:
        name = RENAMED.get(name, name)
    return f"{prefix}.{name}" if prefix else name


def body(parameter: str, message: str, feasible: str | None, field: str | None = None) -> dict[str, Any]:
    text = f"{parameter}: {message}" + (f"; try {feasible}" if feasible else "")
    return {"parameter": parameter, "field": field or field_of(parameter), "message": message,
            "feasible": feasible, "text": text}


def spec_error_body(exc: SpecError, command: str | None = None, cli_words: Any = None) -> dict[str, Any]:
    """The refusal's JSON; ``cli_words(exc, command)`` gives its ``cli_text`` (the front end that serves the
    app says how its commands word a refusal: ``rebo serve`` passes the CLI's), null without it."""
    from ..jobs.bounds import WorkTooLarge

    message = exc.message
    text = str(exc)
    if isinstance(exc, WorkTooLarge):          # in field names, and nothing about --allow-large: never lifted here
        message = exc.field_message
        text = f"{exc.parameter}: {message}" + (f"; try {exc.feasible}" if exc.feasible else "")
    cli_text = None if cli_words is None else cli_words(exc, command) if command else str(exc)
    found = {**body(exc.parameter, message, exc.feasible), "text": text, "cli_text": cli_text}
    return {**found, "errors": [found]}


def command_of(request: Request) -> str | None:
    """The CLI command an API path stands for: ``/api/pattern/files/x.svg`` -> ``pattern``."""
    parts = request.url.path.strip("/").split("/")
    return parts[1] if len(parts) > 1 and parts[0] == "api" else None


def _location(loc: tuple[Any, ...]) -> str:
    """``("body", "outer", "cone_angle_deg")`` -> ``outer.cone_angle_deg``; list items as ``[i]``."""
    parts: list[str] = []
    for item in loc[1:] if loc and loc[0] in ("body", "query", "path") else loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif not re.fullmatch(r"function-\w+|[a-z]+\[.*\]", str(item)):   # pydantic's union branch tags
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "body"


def _why(error: dict[str, Any]) -> str:
    kind, given = error.get("type", ""), error.get("input")
    if kind == "missing":
        return "is required"
    if kind == "extra_forbidden":
        return "is not a field of this request"
    if kind == "finite_number":
        return f"must be a finite number, got {given!r}"
    if kind == "json_invalid":
        return f"is not valid JSON ({error.get('ctx', {}).get('error', 'parse error')})"
    shown = repr(given)
    shown = shown if len(shown) <= 40 else shown[:37] + "..."
    return f"{error.get('msg', 'is invalid').removeprefix('Input ').rstrip('.').lower()}, got {shown}"


def _hint(field: str, error: dict[str, Any]) -> str | None:
    kind = error.get("type", "")
    if kind == "extra_forbidden":
        return "the fields listed in /openapi.json"
    if kind.startswith(("float", "finite")):
        return f"{field} = a finite number"
    if kind.startswith("int"):
        return f"{field} = a whole number"
    if kind == "enum":
        return f"{field} = " + error.get("ctx", {}).get("expected", "one of the listed values")
    return None


def request_error_body(exc: RequestValidationError) -> dict[str, Any]:
    found = []
    for error in exc.errors():
        field = "body" if error.get("type") == "json_invalid" else _location(tuple(error.get("loc", ())))
        found.append(body(field, _why(error), _hint(field, error), field))
    first = found[0] if found else body("body", "is invalid", None)
    return {**first, "errors": found}


async def on_spec_error(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, SpecError)
    words = getattr(request.app.state, "cli_words", None)
    return JSONResponse(spec_error_body(exc, command_of(request), words), status_code=422)


async def on_request_error(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    return JSONResponse(request_error_body(exc), status_code=422)


async def on_http_error(request: Request, exc: Exception) -> JSONResponse:
    """FastAPI's own refusals in the same shape: a body it cannot parse (400, answered as 422 like every
    other bad body), an unknown path (404) or method (405)."""
    assert isinstance(exc, HTTPException)
    status = 422 if exc.status_code == 400 else exc.status_code
    where = "body" if exc.status_code == 400 else "path"
    detail = str(exc.detail).rstrip(".")
    message = f"is not JSON this API can read ({detail})" if where == "body" else f"{request.url.path}: {detail}"
    found = body(where, message, "a JSON object (see /openapi.json)" if where == "body" else "/docs", where)
    return JSONResponse({**found, "errors": [found]}, status_code=status, headers=getattr(exc, "headers", None))
