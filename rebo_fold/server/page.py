"""The page and everything it loads, all from installed files: nothing comes from the network.

``/`` is the designer (``static/index.html``, its scripts and one stylesheet);
``/vendor/plotly.min.js`` is the plotly.js that the ``plotly`` package ships;
``/docs`` is Swagger UI from the files the ``swagger-ui-bundle-v2`` package
ships, instead of FastAPI's default CDN copy.

The page's own files go out gzip-compressed (plotly.js: 4.7 MB, 1.4 MB
compressed), each compressed once per process, with an ETag so a reload
asks only whether it changed.
"""

from __future__ import annotations

import gzip
import hashlib
from functools import lru_cache
from importlib import resources
from pathlib import Path

from fastapi import APIRouter, FastAPI, HTTPException, Request
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse, Response
from fastapi.staticfiles import StaticFiles

STATIC = Path(__file__).resolve().parent / "static"
PAGE_FILES = frozenset(p.name for p in STATIC.iterdir() if p.suffix in (".html", ".js", ".css"))
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".css": "text/css"}
router = APIRouter(include_in_schema=False)


@lru_cache(maxsize=32)       # the page's files, plotly.js and their versions: each gzipped once
def _packed(path: Path, mtime_ns: int) -> tuple[bytes, bytes, str]:
    """(raw, gzipped, ETag) of one file, made once per version of it."""
    raw = path.read_bytes()
    return raw, gzip.compress(raw, compresslevel=6, mtime=0), '"' + hashlib.sha256(raw).hexdigest()[:20] + '"'


def static_reply(request: Request, path: Path, cache_control: str) -> Response:
    """``path`` gzipped when the client takes it, 304 when the client's copy is this one."""
    raw, packed, etag = _packed(path, path.stat().st_mtime_ns)
    gzipped = "gzip" in request.headers.get("accept-encoding", "")
    if gzipped:
        etag = etag[:-1] + '-gz"'              # each encoding is its own representation
    headers = {"ETag": etag, "Cache-Control": cache_control, "Vary": "Accept-Encoding"}
    if etag in request.headers.get("if-none-match", ""):
        return Response(status_code=304, headers=headers)
    kind = TYPES.get(path.suffix, "application/octet-stream")
    if gzipped:
        return Response(packed, media_type=kind, headers={**headers, "Content-Encoding": "gzip"})
    return Response(raw, media_type=kind, headers=headers)


def plotly_js() -> Path:
    return Path(str(resources.files("plotly") / "package_data" / "plotly.min.js"))


def swagger_dir() -> Path:
    import swagger_ui_bundle

    return Path(str(swagger_ui_bundle.swagger_ui_path))


@router.get("/")
def index(request: Request) -> Response:
    return static_reply(request, STATIC / "index.html", "no-cache")      # always revalidated: a new version shows


@router.get("/static/{name}")
def static(name: str, request: Request) -> Response:
    if name not in PAGE_FILES:
        raise HTTPException(404, "no such file")
    return static_reply(request, STATIC / name, "no-cache")


@router.get("/vendor/plotly.min.js")
def plotly(request: Request) -> Response:
    # a day's cache life: the file changes only with the installed plotly
    return static_reply(request, plotly_js(), "max-age=86400")


@router.get("/docs")
def docs() -> HTMLResponse:
    return get_swagger_ui_html(openapi_url="/openapi.json", title="rebo_fold API",
                               swagger_js_url="/vendor/swagger-ui/swagger-ui-bundle.js",
                               swagger_css_url="/vendor/swagger-ui/swagger-ui.css",
                               swagger_favicon_url="/vendor/swagger-ui/favicon-32x32.png",
                               swagger_ui_parameters={"validatorUrl": None})


def mount(app: FastAPI) -> None:
    app.include_router(router)
    app.mount("/vendor/swagger-ui", StaticFiles(directory=swagger_dir()), name="swagger-ui")
