"""The application: the API, the page, one error shape and a cap on request size."""

from __future__ import annotations

import json
from typing import Any

import anyio
from fastapi import FastAPI
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from .. import __version__
from ..errors import SpecError
from . import api, page
from .cache import ResultCache
from .errors import body, on_http_error, on_request_error, on_spec_error, spec_error_body
from .replies import NoSuchFile

MAX_BODY_BYTES = 1 << 20        # a design is a few hundred bytes; calibration tables a few kB
JOB_SLOTS = 4                   # jobs computed at once per process (each holds its memory while it runs)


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


def create_app(cache_bytes: int = 256 * 2**20, job_slots: int = JOB_SLOTS,
               allowed_hosts: tuple[str, ...] = ()) -> FastAPI:
    """The rebo_fold web app: the designer page at ``/``, the API under ``/api``, its schema at
    ``/openapi.json`` and an offline Swagger UI at ``/docs``.  It answers requests addressed to the loopback
    names, ``allowed_hosts`` and ``REBO_ALLOWED_HOSTS`` only (``hosts.HostCheck``)."""
    from .hosts import HostCheck
    from .hosts import allowed_hosts as served

    app = FastAPI(title="rebo_fold", version=__version__, docs_url=None, redoc_url=None,
                  description="REBO origami springs over HTTP: the toolkit's jobs with the CLI's validation, "
                              "words and bytes. Units: mm, N, s, degrees (in every field name).")
    app.state.cache = ResultCache(cache_bytes)
    # jobs are CPU-bound and share one interpreter lock: a few at a time finish sooner than twenty interleaved,
    # and more than one lets a quick pattern pass a slow build
    app.state.job_slots = anyio.Semaphore(job_slots)
    app.add_exception_handler(NoSuchFile, _on_missing_file)
    app.add_exception_handler(SpecError, on_spec_error)
    app.add_exception_handler(RequestValidationError, on_request_error)
    app.add_exception_handler(HTTPException, on_http_error)
    app.include_router(api.router)
    page.mount(app)
    app.add_middleware(BodyLimit)
    app.add_middleware(HostCheck, allowed=served(allowed_hosts))      # outermost: refused before anything
    return app
