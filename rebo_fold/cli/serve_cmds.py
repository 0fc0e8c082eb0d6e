"""`rebo serve`: the designer page and the HTTP API on this machine (loopback unless told otherwise)."""

from __future__ import annotations

from typing import Annotated, Any, Optional

import typer

from .app import UserError, app

GRACE_S = 10.0      # how long a stop waits for running jobs before it abandons them


class _Stopped(Exception):
    """SIGTERM, raised again by uvicorn once it has shut down."""


def _stopped(signum: int, frame: Any) -> None:
    raise _Stopped


def stopping_server(config: Any, lanes: list[Any], grace_s: float) -> Any:
    """A uvicorn server that, told to stop, answers queued requests with 503 at once, lets running jobs
    finish for ``grace_s`` and then exits anyway (a job's thread cannot be interrupted, only abandoned)."""
    import os
    import sys
    import threading

    import uvicorn

    def abandon() -> None:
        busy = sum(lane.running for lane in lanes)
        sys.stderr.write(f"rebo: server stopped, abandoning {busy} running job(s) after {grace_s:g} s\n")
        sys.stderr.flush()
        os._exit(0)

    class Server(uvicorn.Server):
        def handle_exit(self, sig: int, frame: Any) -> None:
            if not self.should_exit:
                for lane in lanes:
                    lane.close()
                timer = threading.Timer(grace_s, abandon)
                timer.daemon = True
                timer.start()
            super().handle_exit(sig, frame)

    return Server(config)


def page_url(host: str, port: int) -> str:
    shown = {"0.0.0.0": "127.0.0.1", "::": "[::1]"}.get(host, f"[{host}]" if ":" in host else host)
    return f"http://{shown}:{port}/"


@app.command()
def serve(
    host: Annotated[str, typer.Option("--host", help="Address to listen on; 0.0.0.0 opens it to the network.")]
        = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="TCP port (0: any free port).")] = 8000,
    open_page: Annotated[bool, typer.Option("--open", help="Open the page in the default web browser.")] = False,
    workers: Annotated[int, typer.Option("--workers", help="Server processes on one port (each with its own "
                                         "cache; a stop waits for them all).")] = 1,
    allow_host: Annotated[Optional[list[str]], typer.Option(
        "--allow-host", help="Another name this server answers to (repeatable); loopback names and --host "
                             "always.")] = None,
    grace: Annotated[float, typer.Option(
        "--grace", help="Seconds a stop (Ctrl-C, SIGTERM) lets running jobs finish before it exits "
                        "anyway.")] = GRACE_S,
    cache_mb: Annotated[float, typer.Option(
        "--cache-mb", help="Memory the result cache may hold per process (MB, as measured by the cache).")]
        = 256.0,
) -> None:
    """Serve the web designer and the HTTP API (JSON; docs at /docs, schema at /openapi.json) until Ctrl-C."""
    if not 0 <= port <= 65535:
        raise UserError(f"--port: = {port} must be in [0, 65535]; try --port 8000")
    if not 1 <= workers <= 32:
        raise UserError(f"--workers: = {workers} must be in [1, 32]; try --workers 2")
    if not 0 <= grace <= 3600:
        raise UserError(f"--grace: = {grace:g} s must be in [0, 3600]; try --grace {GRACE_S:g}")
    if not 0 <= cache_mb <= 65536:
        raise UserError(f"--cache-mb: = {cache_mb:g} must be in [0, 65536]; try --cache-mb 256")
    import os
    import socket

    from ..server.app import CACHE_ENV
    from ..server.hosts import ENV, host_name

    names = [host, *(allow_host or [])]
    bad = next((n for n in allow_host or [] if host_name(n) is None), None)
    if bad is not None:
        raise UserError(f"--allow-host: = {bad!r} is not a host name; try --allow-host my-laptop.local")
    os.environ[ENV] = ",".join(names)        # the worker processes build their app from these
    os.environ[CACHE_ENV] = repr(cache_mb)

    from ..server.workers import can_fork, hold_port, serve_workers, tcp_socket

    if workers > 1 and not can_fork():
        raise UserError(f"--workers: = {workers} needs a system that can fork (Linux, macOS); try --workers 1")

    # bind here, so a port in use is one clear line and --port 0 can print the port it got
    sock = tcp_socket(socket.AF_INET6 if ":" in host else socket.AF_INET)
    try:
        sock.bind((host, port))
        if workers > 1:
            sock = hold_port(sock)
    except OSError as exc:
        sock.close()
        raise UserError(f"--port: cannot listen on {host}:{port} ({exc.strerror}); try another --port") from None
    url = page_url(host, sock.getsockname()[1])
    typer.echo(f"rebo: serving the designer at {url} (API docs {url}docs); Ctrl-C stops it", err=True)
    if open_page:
        import webbrowser

        webbrowser.open(url)
    code = 0
    if workers > 1:
        code = serve_workers(sock, workers, lambda listen: _serve_one(listen, grace))
    else:
        _serve_one(lambda: sock, grace)
    typer.echo("rebo: server stopped", err=True)
    if code:
        raise typer.Exit(code)


def cli_words(exc: Any, command: str) -> str:
    """The line ``rebo COMMAND`` prints for this refusal (after ``rebo: error:``): what the server's
    refusals carry as ``cli_text``."""
    from typer.main import get_command

    from .errors import in_flag_terms

    click_command = getattr(get_command(app), "commands", {}).get(command)
    return str(in_flag_terms(exc, click_command)) if click_command is not None else str(exc)


def _serve_one(listen: Any, grace: float) -> None:
    """One server process on the socket ``listen()`` gives once the app is built, until a stop: Ctrl-C or
    SIGTERM (uvicorn shuts down, then raises the signal again for its caller: both end here)."""
    import math
    import signal

    import uvicorn

    from ..server.app import create_app

    signal.signal(signal.SIGTERM, _stopped)
    try:
        served = create_app(cli_words=cli_words)
        # uvicorn's own timeout only backs up the grace timer (a job's thread cannot be cancelled anyway)
        config = uvicorn.Config(served, log_level="warning", timeout_graceful_shutdown=math.ceil(grace) + 5)
        stopping_server(config, list(served.state.lanes.values()), grace).run(sockets=[listen()])
    except (KeyboardInterrupt, _Stopped):
        pass
