"""Several server processes on one socket, stopped as one: `rebo serve --workers N`.

uvicorn's own supervisor builds plain uvicorn servers in its workers, so a
stop there would neither refuse the queue nor keep to ``--grace``.  Here the
parent holds the port and forks the workers, each the same server as
``--workers 1`` (``stopping_server``).  On Linux each worker listens on a
socket of its own on that port (SO_REUSEPORT), so the kernel spreads the
connections over them; on one shared socket the worker that wakes first
took them all (measured: 6.4 s of CPU against 0.0 over 300 new designs).  A stop (Ctrl-C or SIGTERM to the
parent) is passed on as one SIGTERM to each worker, and the parent returns
once every worker has exited, so nothing outlives it.  A worker that dies
while the server runs is replaced; one that dies within ``QUICK_DEATH_S``
of its start (it cannot start) stops the whole server.  Each worker is in a
process group of its own: a terminal's Ctrl-C reaches the parent only, so a
worker gets one signal, not a second one that would cut its grace short.
"""

from __future__ import annotations

import os
import signal
import socket
import sys
import time
from collections.abc import Callable

QUICK_DEATH_S = 3.0     # s: a worker that cannot start (an import, its app) fails well within this


def can_fork() -> bool:
    return hasattr(os, "fork")


SPREAD = sys.platform.startswith("linux") and hasattr(socket, "SO_REUSEPORT")


def _port_socket(family: int, address: tuple) -> socket.socket:
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)   # IPPROTO_TCP: see serve_cmds
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    sock.bind(address)
    return sock


def serve_workers(sock: socket.socket, workers: int, run_worker: Callable[[socket.socket], None]) -> int:
    """Run ``workers`` forked processes, each calling ``run_worker`` with a socket on ``sock``'s port (bound
    by the caller, so a port in use was refused there); the exit code for the command (0 after a stop, 1
    when a worker could not start)."""
    started: dict[int, float] = {}          # pid -> when it was forked
    stopping = False
    family, address = sock.family, sock.getsockname()
    if SPREAD:                              # hold the port with a socket that lets the workers' join it
        sock.close()
        sock = _port_socket(family, address)
    else:
        sock.listen(2048)

    def listening() -> socket.socket:
        if not SPREAD:
            return sock
        own = _port_socket(family, address)
        own.listen(2048)
        return own

    def spawn() -> None:
        pid = os.fork()
        if pid == 0:                                          # the worker
            code = 1
            try:
                os.setpgid(0, 0)
                for sig in (signal.SIGINT, signal.SIGTERM):   # not the parent's handler below
                    signal.signal(sig, signal.SIG_DFL)
                run_worker(listening())
                code = 0
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        started[pid] = time.monotonic()

    def stop(signum: int, frame: object) -> None:
        nonlocal stopping
        if stopping:
            return
        stopping = True
        for pid in started:
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass

    previous = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    code = 0
    try:
        for _ in range(workers):
            spawn()
        while started:
            pid, status = os.wait()
            born = started.pop(pid, None)
            if born is None or stopping:
                continue
            how = f"signal {-os.waitstatus_to_exitcode(status)}" if os.WIFSIGNALED(status) else \
                f"exit {os.waitstatus_to_exitcode(status)}"
            if time.monotonic() - born < QUICK_DEATH_S:
                sys.stderr.write(f"rebo: a server worker ended {how} as it started; stopping the server\n")
                code = 1
                stop(signal.SIGTERM, None)
            else:
                sys.stderr.write(f"rebo: a server worker ended ({how}); starting another\n")
                spawn()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code
