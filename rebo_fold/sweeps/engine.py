"""Running a study's points on Dask: a local cluster on this machine's cores by default (worker processes,
loopback only), or a user's cluster by its scheduler address.  Tasks are (study, point) and results are
rows; nothing of ours stands in for the scheduler.

Each local worker is one process with one thread, and its BLAS/OpenMP pools are set to
``threads`` (default 1) before it starts, so workers do not fight over cores.  On a user's cluster
the workers keep the environment their owner gave them.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ..errors import SpecError

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS",
                    "NUMEXPR_NUM_THREADS")


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise SpecError("scheduler", "needs Dask's distributed scheduler, which is not installed",
                        'pip install "rebo_fold[sweep]"') from None
    return distributed


SCHEDULER = re.compile(r"\Atcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]{0,252}))(?::(\d{1,5}))\Z")
SCHEDULER_EXAMPLE = "the address `dask scheduler` prints, such as tcp://127.0.0.1:8786"


def check_scheduler(scheduler: Any) -> str:
    """``scheduler`` if it is a Dask scheduler's address, ``tcp://HOST:PORT``; a SpecError otherwise (what
    distributed makes of a malformed one is an exception of its own, not an answer)."""
    m = SCHEDULER.match(scheduler) if isinstance(scheduler, str) else None
    if m is None or not 1 <= int(m.group(2)) <= 65535:
        shown = repr(scheduler).replace("\n", "\\n")
        raise SpecError("scheduler", f"= {shown} is not a Dask scheduler's address tcp://HOST:PORT (port 1-65535)",
                        SCHEDULER_EXAMPLE)
    return scheduler


@contextmanager
def client(scheduler: str | None = None, workers: int | None = None, threads: int = 1) -> Iterator[Any]:
    """A Dask client: on a new local cluster, or connected to ``scheduler`` (``tcp://HOST:PORT``)."""
    import logging

    if scheduler is not None:
        check_scheduler(scheduler)
    distributed = _distributed()
    import dask

    if scheduler is not None:
        try:
            c = distributed.Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise SpecError("scheduler", f"= {scheduler!r}: no Dask scheduler answers there ({exc})",
                            SCHEDULER_EXAMPLE) from None
        try:
            yield c
        finally:
            c.close()
        return
    n = workers or os.cpu_count() or 1
    environ = {v: str(threads) for v in THREAD_VARIABLES}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}):
        cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                                           dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
        try:
            with distributed.Client(cluster) as c:
                yield c
        finally:
            cluster.close()


def cores(c: Any) -> int:
    """Threads the cluster behind ``c`` offers (the tasks it runs at once)."""
    return max(1, sum(c.nthreads().values()))


def solve_chunk(task: Callable[..., dict[str, Any]], study: Any,
                items: list[tuple[int, dict[str, Any]]]) -> list[dict[str, Any]]:
    """One Dask task: the rows of a few points (a chunk, so that cheap designs do not drown in the
    scheduler's few milliseconds per task)."""
    return [task(study, i, p) for i, p in items]


def run(c: Any, task: Callable[..., dict[str, Any]], study: Any, todo: list[tuple[int, dict[str, Any]]],
        on_row: Callable[[dict[str, Any]], None], chunk: int = 1) -> None:
    """Submit every (index, point) of ``todo``, ``chunk`` points a task, and hand each row to ``on_row``
    as its task finishes."""
    distributed = _distributed()
    if not todo:
        return
    remote = c.scatter(study, broadcast=True)
    chunks = [todo[k:k + chunk] for k in range(0, len(todo), chunk)]
    tag = os.urandom(4).hex()
    futures = c.map(solve_chunk, [task] * len(chunks), [remote] * len(chunks), chunks,
                    key=[f"rebo-sweep-{tag}-{items[0][0]}" for items in chunks], pure=False)
    # results come back in batches (one round trip for all that finished meanwhile), each row kept at once
    for batch in distributed.as_completed(futures, with_results=True).batches():
        for future, rows in batch:
            for row in rows:
                on_row(row)
            future.release()


@contextmanager
def parallel_map(scheduler: str | None = None, workers: int | None = None,
                 threads: int = 1) -> Iterator[tuple[Callable[..., Any] | None, str]]:
    """A ``map(fn, items)`` that runs on Dask, and where it runs; without Dask installed (and no
    ``scheduler`` asked for) ``(None, ...)``: the caller's plain map, in turn."""
    if scheduler is None:
        try:
            import distributed  # noqa: F401
        except ImportError:
            yield None, 'in turn (pip install "rebo_fold[sweep]" to run them on Dask)'
            return
    with client(scheduler, workers, threads) as c:
        def dask_map(fn: Callable[..., Any], items: Any) -> list[Any]:
            return c.gather(c.map(fn, list(items), pure=False))

        where = f"on Dask scheduler {scheduler}" if scheduler else f"on a local Dask cluster of {cores(c)} workers"
        yield dask_map, where
