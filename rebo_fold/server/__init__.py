"""``rebo serve``: the designer page and the HTTP API, over the same jobs as the CLI.

* ``app``     -- ``create_app()``: the FastAPI application
* ``api``     -- the routes: one per command, each calling that command's job
* ``schemas`` -- request bodies (pydantic, units in every field name)
* ``fields``  -- the spec fields under their API names, and how the page offers them
* ``errors``  -- one JSON shape for every refusal, with the CLI's words
* ``replies`` -- a job's report and files as JSON, or one file as bytes
* ``cache``   -- results of deterministic jobs kept by their validated inputs
* ``page``    -- the page, plotly.js and Swagger UI from installed files (no CDN)

FastAPI and uvicorn load only here, never from ``rebo --help``.
"""

from __future__ import annotations

from typing import Any


def create_app(*args: Any, **kwargs: Any) -> Any:
    from .app import create_app as make

    return make(*args, **kwargs)


__all__ = ["create_app"]
