"""`rebo serve`: the designer page and the HTTP API on this machine (loopback unless told otherwise)."""

from __future__ import annotations

from typing import Annotated, Optional

import typer

from . import UserError, app


def page_url(host: str, port: int) -> str:
    shown = {"0.0.0.0": "127.0.0.1", "::": "[::1]"}.get(host, f"[{host}]" if ":" in host else host)
    return f"http://{shown}:{port}/"


@app.command()
def serve(
    host: Annotated[str, typer.Option("--host", help="Address to listen on; 0.0.0.0 opens it to the network.")]
        = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="TCP port (0: any free port).")] = 8000,
    open_page: Annotated[bool, typer.Option("--open", help="Open the page in the default web browser.")] = False,
    workers: Annotated[int, typer.Option("--workers", help="Server processes (each with its own cache).")] = 1,
    allow_host: Annotated[Optional[list[str]], typer.Option(
        "--allow-host", help="Another name this server answers to (repeatable); loopback names and --host "
                             "always.")] = None,
) -> None:
    """Serve the web designer and the HTTP API (JSON; docs at /docs, schema at /openapi.json) until Ctrl-C."""
    if not 0 <= port <= 65535:
        raise UserError(f"--port: = {port} must be in [0, 65535]; try --port 8000")
    if not 1 <= workers <= 32:
        raise UserError(f"--workers: = {workers} must be in [1, 32]; try --workers 2")
    import os
    import socket

    import uvicorn

    from ..server.hosts import ENV, host_name

    names = [host, *(allow_host or [])]
    bad = next((n for n in allow_host or [] if host_name(n) is None), None)
    if bad is not None:
        raise UserError(f"--allow-host: = {bad!r} is not a host name; try --allow-host my-laptop.local")
    os.environ[ENV] = ",".join(names)        # the worker processes build their app from it

    if workers > 1 and port == 0:
        raise UserError("--port: = 0 (any free port) needs --workers 1; try --port 8000")
    # bind here, so a port in use is one clear line and --port 0 can print the port it got
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    # IPPROTO_TCP spelled out: asyncio sets TCP_NODELAY only on sockets that say so, and without it every
    # reply (headers, then body) waits ~40 ms for the client's delayed ACK
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise UserError(f"--port: cannot listen on {host}:{port} ({exc.strerror}); try another --port") from None
    url = page_url(host, sock.getsockname()[1])
    typer.echo(f"rebo: serving the designer at {url} (API docs {url}docs); Ctrl-C stops it", err=True)
    if open_page:
        import webbrowser

        webbrowser.open(url)
    try:
        if workers > 1:
            sock.close()            # uvicorn's own supervisor binds the port for its worker processes
            uvicorn.run("rebo_fold.server.app:create_app", factory=True, host=host, port=port, workers=workers,
                        log_level="warning")
        else:
            config = uvicorn.Config("rebo_fold.server.app:create_app", factory=True, log_level="warning")
            uvicorn.Server(config).run(sockets=[sock])
    except KeyboardInterrupt:       # uvicorn shuts down on Ctrl-C, then raises it again for the caller
        pass
    typer.echo("rebo: server stopped", err=True)
