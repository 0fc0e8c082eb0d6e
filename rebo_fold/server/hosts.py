"""Host and Origin checks: the server answers only requests addressed to it, from its own pages.

A web page the user visits elsewhere can point a name it controls at
127.0.0.1 (DNS rebinding) or post to the server from its own origin.  Both
are refused before any work:

* a missing or malformed ``Host`` header: 400;
* a ``Host`` that is not a name this server serves: 421 (Misdirected Request);
* an ``Origin`` header (sent by browsers with cross-origin and POST requests)
  whose host is not one of those names: 400.

The names served are the loopback names, the address ``rebo serve --host``
listens on (unless it is a wildcard) and every ``--allow-host``; ``rebo serve``
passes them to its worker processes in ``REBO_ALLOWED_HOSTS``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from typing import Any
from urllib.parse import urlsplit

from .errors import body

LOOPBACK = ("127.0.0.1", "localhost", "::1")
WILDCARDS = ("0.0.0.0", "::", "")
ENV = "REBO_ALLOWED_HOSTS"


def host_name(value: str) -> str | None:
    """The host of a ``Host`` header value (``name``, ``name:port``, ``[v6]:port``), lower case; None if it is
    not one."""
    value = value.strip().lower()
    if not value or any(c in value for c in " /\\@?#"):
        return None
    if value.startswith("["):
        end = value.find("]")
        rest = value[end + 1:]
        if end < 0 or (rest and not (rest.startswith(":") and rest[1:].isdigit())):
            return None
        return value[1:end]
    name, _, port = value.partition(":")
    if (port and not port.isdigit()) or not name:
        return None
    return name


def allowed_hosts(extra: Iterable[str] = ()) -> frozenset[str]:
    """The loopback names, ``extra`` and ``REBO_ALLOWED_HOSTS`` (comma-separated), wildcards left out."""
    names = [*extra, *os.environ.get(ENV, "").split(",")]
    given = (host_name(n if ":" not in n or n.startswith("[") or n.count(":") == 1 else f"[{n}]") for n in names)
    return frozenset(LOOPBACK) | frozenset(n for n in given if n and n not in WILDCARDS)


class HostCheck:
    """Pure ASGI middleware refusing foreign Host and Origin headers (see module doc)."""

    def __init__(self, app: Any, allowed: Iterable[str]) -> None:
        self.app, self.allowed = app, frozenset(allowed)

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        raw = headers.get(b"host", b"").decode("latin-1")
        name = host_name(raw)
        if name is None:
            await _refuse(send, 400, body("host", f"header {raw!r} is missing or not a host name",
                                          "a request to http://127.0.0.1:PORT/"))
            return
        if name not in self.allowed:
            await _refuse(send, 421, body("host", f"= {name!r} is not a name this server serves (it serves "
                                          f"{', '.join(sorted(self.allowed))})", f"rebo serve --allow-host {name}"))
            return
        origin = headers.get(b"origin")
        if origin is not None:
            text = origin.decode("latin-1")
            source = urlsplit(text).hostname if text != "null" else None
            if source is None or source.lower() not in self.allowed:
                await _refuse(send, 400, body("origin", f"= {text!r}: requests from another site's pages are "
                                              "refused", "the designer page this server serves"))
                return
        await self.app(scope, receive, send)


async def _refuse(send: Any, status: int, found: dict[str, Any]) -> None:
    data = json.dumps({**found, "errors": [found]}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(data)).encode())]})
    await send({"type": "http.response.body", "body": data})


__all__ = ["ENV", "LOOPBACK", "HostCheck", "allowed_hosts", "host_name"]
