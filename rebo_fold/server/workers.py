"""Several server processes on one port, stopped as one: `rebo serve --workers N`.

uvicorn's own supervisor builds plain uvicorn servers in its workers, so a
stop there would neither refuse the queue nor keep to ``--grace``.  Here the
parent holds the port and forks the workers, each the same server as
``--workers 1`` (``stopping_server``).  On Linux each worker listens on a
socket of its own on that port (SO_REUSEPORT), once its app is built, so the
kernel spreads the connections over the workers that are ready; on one
shared socket the worker that woke first took them all (measured: 6.4 s of
CPU against 0.0 over 300 new designs).

A stop (Ctrl-C, SIGTERM or SIGHUP to the parent) is passed on as one
SIGTERM to each worker, and the parent returns once every worker has
exited; a second stop kills them.  Each worker is in a process group of its
own, so a terminal's Ctrl-C reaches the parent only and a worker gets one
signal, not a second that would cut its grace short; on Linux a worker is
also told to stop if the parent dies.  A worker that dies while the server
runs is replaced; one that dies within ``QUICK_DEATH_S`` of its start, or a
sixth replacement within ``REPLACE_WINDOW_S``, stops the whole server.
"""

from __future__ import annotations

import os
import signal
import socket
import sys
import time
import traceback
from collections.abc import Callable

QUICK_DEATH_S = 3.0      # s: a worker that cannot start (an import, its app) fails well within this
REPLACE_WINDOW_S, REPLACE_MAX = 60.0, 5     # more replacements than this in the window: it will not stay up
STOPS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
SPREAD = sys.platform.startswith("linux") and hasattr(socket, "SO_REUSEPORT")
PR_SET_PDEATHSIG = 1


def can_fork() -> bool:
    return hasattr(os, "fork")


def tcp_socket(family: int, reuse_port: bool = False) -> socket.socket:
    # IPPROTO_TCP spelled out: asyncio sets TCP_NODELAY only on sockets that say so, and without it every
    # reply (headers, then body) waits ~40 ms for the client's delayed ACK
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    if reuse_port:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    return sock


def hold_port(sock: socket.socket) -> socket.socket:
    """The socket the parent keeps for ``workers`` on ``sock``'s port: on Linux the same port bound again,
    letting the workers' own sockets join it (``sock`` was bound without, so a port in use was refused)."""
    if not SPREAD:
        sock.listen(2048)
        return sock
    family, address = sock.family, sock.getsockname()
    sock.close()
    held = tcp_socket(family, reuse_port=True)
    try:
        held.bind(address)
    except OSError:
        held.close()
        raise
    return held


def _die_with_parent() -> None:
    """Linux: SIGTERM this process when the parent dies (a killed parent must not leave workers serving)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM))
    except (OSError, AttributeError):
        pass


def serve_workers(held: socket.socket, workers: int, run_worker: Callable[[Callable[[], socket.socket]], None],
                  ) -> int:
    """Run ``workers`` forked processes, each calling ``run_worker(listen)``, where ``listen()`` gives its
    listening socket on ``held``'s port (``hold_port``); the exit code for the command (0 after a stop, 1
    when a worker could not start or kept dying)."""
    started: dict[int, float] = {}          # pid -> when it was forked
    replaced: list[float] = []
    stops = 0
    parent = os.getpid()
    family, address = held.family, held.getsockname()

    def listen() -> socket.socket:
        if not SPREAD:
            return held
        own = tcp_socket(family, reuse_port=True)
        own.bind(address)
        own.listen(2048)
        return own

    def spawn() -> None:
        # signals wait until the new pid is recorded: a stop then reaches it too
        signal.pthread_sigmask(signal.SIG_BLOCK, STOPS)
        try:
            pid = os.fork()
            if pid == 0:
                _worker(parent, listen, run_worker)
            started[pid] = time.monotonic()
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPS)

    def stop(signum: int, frame: object) -> None:
        nonlocal stops
        stops += 1
        for pid in started:
            try:
                os.kill(pid, signal.SIGTERM if stops == 1 else signal.SIGKILL)
            except ProcessLookupError:
                pass

    previous = {sig: signal.signal(sig, stop) for sig in STOPS}
    code = 0
    try:
        for _ in range(workers):
            spawn()
        while started:
            pid, status = os.wait()
            born = started.pop(pid, None)
            if born is None or stops:
                continue
            how = f"signal {-os.waitstatus_to_exitcode(status)}" if os.WIFSIGNALED(status) else \
                f"exit {os.waitstatus_to_exitcode(status)}"
            now = time.monotonic()
            replaced = [t for t in replaced if now - t < REPLACE_WINDOW_S] + [now]
            if now - born < QUICK_DEATH_S or len(replaced) > REPLACE_MAX:
                why = "as it started" if now - born < QUICK_DEATH_S else \
                    f"(the {len(replaced)}th in {REPLACE_WINDOW_S:g} s)"
                sys.stderr.write(f"rebo: a server worker ended {how} {why}; stopping the server\n")
                code = 1
                stop(signal.SIGTERM, None)
            else:
                sys.stderr.write(f"rebo: a server worker ended ({how}); starting another\n")
                spawn()
    except BaseException:
        stop(signal.SIGTERM, None)           # whatever went wrong here, no worker outlives the parent
        for pid in list(started):
            os.waitpid(pid, 0)
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code


def _worker(parent: int, listen: Callable[[], socket.socket],
            run_worker: Callable[[Callable[[], socket.socket]], None]) -> None:
    """The forked worker: its own process group and default signal handlers, then the server; never returns."""
    code = 1
    try:
        os.setpgid(0, 0)
        for sig in STOPS:                    # not the parent's handler
            signal.signal(sig, signal.SIG_DFL)
        _die_with_parent()
        signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPS)
        if os.getppid() != parent:           # the parent died before this could ask to be told
            return
        run_worker(listen)
        code = 0
    except BaseException:
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
