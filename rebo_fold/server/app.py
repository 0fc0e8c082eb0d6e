"""The application: the API, the page, one error shape and a cap on request size."""

from __future__ import annotations

import json
from typing import Any

from fastapi import FastAPI
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from starlette.exceptions import HTTPException

from ..errors import SpecError
from ..version import __version__
from . import api, page
from .cache import ResultCache
from .errors import body, on_http_error, on_request_error, on_spec_error, spec_error_body
from .lanes import Busy, ClientGone, lanes
from .replies import NoSuchFile

MAX_BODY_BYTES = 1 << 20        # a design is a few hundred bytes; calibration tables a few kB
CACHE_ENV, DEFAULT_CACHE_MB = "REBO_CACHE_MB", 256     # `rebo serve --cache-mb` sets it for its workers


class BodyLimit:
    """Refuses a request body over ``limit`` bytes (HTTP 413) before it is read into memory.

    A declared length is refused at once; a streamed body when it passes the
    limit: the 413 is sent, the app is told the client left, and whatever the
    app still sends is dropped.
    """

    def __init__(self, app: Any, limit: int = MAX_BODY_BYTES) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length", b"")
        if declared.isdigit() and int(declared) > self.limit:
            await self._refuse(send)
            return
        seen, refused = 0, False

        async def counted() -> Any:
            nonlocal seen, refused
            message = await receive()
            seen += len(message.get("body", b""))
            if seen > self.limit and not refused:
                refused = True
                await self._refuse(send)
            return {"type": "http.disconnect"} if refused else message

        async def unless_refused(message: Any) -> None:
            if not refused:
                await send(message)

        await self.app(scope, counted, unless_refused)

    async def _refuse(self, send: Any) -> None:
        found = body("body", f"is larger than {self.limit:,} bytes", "a smaller request")
        data = json.dumps({**found, "errors": [found]}).encode()
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(data)).encode())]})
        await send({"type": "http.response.body", "body": data})


async def _on_missing_file(request: Any, exc: Exception) -> JSONResponse:
    assert isinstance(exc, SpecError)
    return JSONResponse(spec_error_body(exc), status_code=404)


async def _on_client_gone(request: Any, exc: Exception) -> Response:
    return Response(status_code=499)          # nginx's "client closed request": nobody reads it


async def _on_busy(request: Any, exc: Exception) -> JSONResponse:
    assert isinstance(exc, Busy)
    found = body("server", f"the {exc.lane} queue {exc.reason}", f"again in {exc.retry_after_s} s")
    return JSONResponse({**found, "errors": [found]}, status_code=503,
                        headers={"Retry-After": str(exc.retry_after_s)})


def create_app(cache_bytes: int | None = None, lane_slots: dict[str, tuple[int, int]] | None = None,
               allowed_hosts: tuple[str, ...] = (), cli_words: Any = None) -> FastAPI:
    """The rebo_fold web app: the designer page at ``/``, the API under ``/api``, its schema at
    ``/openapi.json`` and an offline Swagger UI at ``/docs``.  It answers requests addressed to the loopback
    names, ``allowed_hosts`` and ``REBO_ALLOWED_HOSTS`` only (``hosts.HostCheck``).  ``lane_slots``
    overrides a lane's (slots, queue) (``lanes.LANES``); the cache holds ``cache_bytes`` (default
    ``REBO_CACHE_MB`` megabytes, else 256).  ``cli_words(exc, command)`` words a refusal as that CLI command
    would (every refusal's ``cli_text``; ``rebo serve`` passes the CLI's)."""
    import os

    from .hosts import HostCheck
    from .hosts import allowed_hosts as served

    app = FastAPI(title="rebo_fold", version=__version__, docs_url=None, redoc_url=None,
                  description="REBO origami springs over HTTP: the toolkit's jobs with the CLI's validation, "
                              "words and bytes. Units: mm, N, s, degrees (in every field name).")
    if cache_bytes is None:
        cache_bytes = int(float(os.environ.get(CACHE_ENV, DEFAULT_CACHE_MB)) * 2**20)
    app.state.cache = ResultCache(cache_bytes)
    app.state.lanes = lanes(lane_slots)
    app.state.cli_words = cli_words
    app.add_exception_handler(NoSuchFile, _on_missing_file)
    app.add_exception_handler(Busy, _on_busy)
    app.add_exception_handler(ClientGone, _on_client_gone)
    app.add_exception_handler(SpecError, on_spec_error)
    app.add_exception_handler(RequestValidationError, on_request_error)
    app.add_exception_handler(HTTPException, on_http_error)
    app.include_router(api.router)
    page.mount(app)
    app.add_middleware(BodyLimit)
    app.add_middleware(HostCheck, allowed=served(allowed_hosts))      # outermost: refused before anything
    return app
